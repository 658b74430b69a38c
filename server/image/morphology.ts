/**
 * Binary morphology with a (2r+1)^2 square (Chebyshev radius r) on row-major 0/1 masks, shared by
 * every measure that trims or grows a region.
 */

function checkRadius(r: number): void {
  if (!Number.isInteger(r) || r < 0) throw new RangeError(`radius must be a non-negative integer, got ${r}`);
}

/**
 * One axis of a (2r+1)-wide window filter: a texel is set when its window along rows (or columns)
 * holds every texel set (`all`) or any (`!all`), texels beyond the image counting as `outside`.
 * A square window is a row window of a column window, so two passes of prefix sums cost O(n)
 * whatever r is (van Herk / Gil-Werman in spirit; here by running counts).
 */
function axisPass(
  bits: Uint8Array,
  width: number,
  height: number,
  r: number,
  outside: 0 | 1,
  all: boolean,
  alongRows: boolean,
): Uint8Array {
  const out = new Uint8Array(bits.length);
  const [length, lines] = alongRows ? [width, height] : [height, width];
  const [step, lineStep] = alongRows ? [1, width] : [width, 1];
  const prefix = new Int32Array(length + 1);
  for (let line = 0; line < lines; line++) {
    const base = line * lineStep;
    for (let i = 0; i < length; i++) prefix[i + 1] = prefix[i]! + (bits[base + i * step] ? 1 : 0);
    for (let i = 0; i < length; i++) {
      const beyond = Math.max(0, r - i) + Math.max(0, i + r + 1 - length);
      const set = prefix[Math.min(length, i + r + 1)]! - prefix[Math.max(0, i - r)]! + outside * beyond;
      out[base + i * step] = (all ? set === 2 * r + 1 : set > 0) ? 1 : 0;
    }
  }
  return out;
}

/**
 * Keep a pixel only if every pixel within radius r is set. With `borderInside` pixels outside the
 * image count as set (the image edge is not a region boundary); without it they count as unset.
 */
export function erodeBits(bits: Uint8Array, width: number, height: number, r: number, borderInside: boolean): Uint8Array {
  checkRadius(r);
  const outside = borderInside ? 1 : 0;
  return axisPass(axisPass(bits, width, height, r, outside, true, true), width, height, r, outside, true, false);
}

/** Set every pixel within radius r of a set pixel. */
export function dilateBits(bits: Uint8Array, width: number, height: number, r: number): Uint8Array {
  checkRadius(r);
  return axisPass(axisPass(bits, width, height, r, 0, false, true), width, height, r, 0, false, false);
}
