/**
 * Binary morphology with a (2r+1)^2 square (Chebyshev radius r) on row-major 0/1 masks, shared by
 * every measure that trims or grows a region.
 */

function checkRadius(r: number): void {
  if (!Number.isInteger(r) || r < 0) throw new RangeError(`radius must be a non-negative integer, got ${r}`);
}

/**
 * Keep a pixel only if every pixel within radius r is set. With `borderInside` pixels outside the
 * image count as set (the image edge is not a region boundary); without it they count as unset.
 */
export function erodeBits(bits: Uint8Array, width: number, height: number, r: number, borderInside: boolean): Uint8Array {
  checkRadius(r);
  const out = new Uint8Array(bits.length);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      let keep = bits[y * width + x] ? 1 : 0;
      for (let dy = -r; dy <= r && keep; dy++) {
        for (let dx = -r; dx <= r; dx++) {
          const nx = x + dx;
          const ny = y + dy;
          const inside = nx >= 0 && ny >= 0 && nx < width && ny < height;
          if (inside ? !bits[ny * width + nx] : !borderInside) {
            keep = 0;
            break;
          }
        }
      }
      out[y * width + x] = keep;
    }
  }
  return out;
}

/** Set every pixel within radius r of a set pixel. */
export function dilateBits(bits: Uint8Array, width: number, height: number, r: number): Uint8Array {
  checkRadius(r);
  const out = new Uint8Array(bits.length);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      if (!bits[y * width + x]) continue;
      for (let ny = Math.max(0, y - r); ny <= Math.min(height - 1, y + r); ny++) {
        for (let nx = Math.max(0, x - r); nx <= Math.min(width - 1, x + r); nx++) out[ny * width + nx] = 1;
      }
    }
  }
  return out;
}
