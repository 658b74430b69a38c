/**
 * The reversible filter of stored readbacks, run by the page before it compresses a readback and
 * by the server's codec: the bytes of each texel are split into planes (byte k of every texel
 * together, the shuffle filter of HDF5/Blosc), and each plane row is delta-coded against its left
 * neighbour (PNG's Sub filter, RFC 2083 §6.3). Sign, exponent and high mantissa bytes of smooth
 * float images become long runs of zeros, which deflate (RFC 1951) then stores in a few bytes.
 */

export function checkTexels(length: number, width: number, height: number, bytesPerTexel: number): void {
  for (const [name, v] of [
    ['width', width],
    ['height', height],
    ['bytesPerTexel', bytesPerTexel],
  ] as const) {
    if (!Number.isInteger(v) || v < 1) throw new RangeError(`${name} must be a positive integer, got ${v}`);
  }
  if (length !== width * height * bytesPerTexel)
    throw new RangeError(`${length} bytes are not ${width}x${height} texels of ${bytesPerTexel} bytes`);
}

/** Tightly packed texels to delta-coded byte planes. */
export function toPlanes(packed: Uint8Array, width: number, height: number, bytesPerTexel: number): Uint8Array {
  checkTexels(packed.byteLength, width, height, bytesPerTexel);
  const texels = width * height;
  const planes = new Uint8Array(packed.byteLength);
  for (let k = 0; k < bytesPerTexel; k++) {
    const base = k * texels;
    for (let y = 0; y < height; y++) {
      let prev = 0;
      for (let x = 0; x < width; x++) {
        const t = y * width + x;
        const v = packed[t * bytesPerTexel + k]!;
        planes[base + t] = (v - prev) & 0xff;
        prev = v;
      }
    }
  }
  return planes;
}

/** The inverse of toPlanes, exactly. */
export function fromPlanes(planes: Uint8Array, width: number, height: number, bytesPerTexel: number): Uint8Array {
  checkTexels(planes.byteLength, width, height, bytesPerTexel);
  const texels = width * height;
  const packed = new Uint8Array(planes.byteLength);
  for (let k = 0; k < bytesPerTexel; k++) {
    const base = k * texels;
    for (let y = 0; y < height; y++) {
      let prev = 0;
      for (let x = 0; x < width; x++) {
        const t = y * width + x;
        prev = (prev + planes[base + t]!) & 0xff;
        packed[t * bytesPerTexel + k] = prev;
      }
    }
  }
  return packed;
}
