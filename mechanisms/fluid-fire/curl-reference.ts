/**
 * The curl field's noise on the CPU: MaterialX's 3D Perlin vector noise as three's mx_noise_vec3
 * evaluates it (Jenkins lookup3 hash of the lattice corner, 12-direction gradients, quintic fade,
 * trilinear blend, scale 0.982), and the seed's curl of it: central differences at offset e in
 * noise space, unnormalised, times the curl multiplier, on the aspect-corrected periodic grid.
 */

const rotl = (x: number, k: number) => ((x << k) | (x >>> (32 - k))) >>> 0;

/** lookup3's final mix of (a, b, c), uint32. */
function bjfinal(a: number, b: number, c: number): number {
  c = ((c ^ b) - rotl(b, 14)) >>> 0;
  a = ((a ^ c) - rotl(c, 11)) >>> 0;
  b = ((b ^ a) - rotl(a, 25)) >>> 0;
  c = ((c ^ b) - rotl(b, 16)) >>> 0;
  a = ((a ^ c) - rotl(c, 4)) >>> 0;
  b = ((b ^ a) - rotl(a, 14)) >>> 0;
  return ((c ^ b) - rotl(b, 24)) >>> 0;
}

/** mx_hash_int(x, y, z): lookup3 seeded with 0xdeadbeef + (3 << 2) + 13. */
function hash3(x: number, y: number, z: number): number {
  const seed = (0xdeadbeef + (3 << 2) + 13) >>> 0;
  return bjfinal((seed + (x >>> 0)) >>> 0, (seed + (y >>> 0)) >>> 0, (seed + (z >>> 0)) >>> 0);
}

function gradient(hash: number, x: number, y: number, z: number): number {
  const h = hash & 15;
  const u = h < 8 ? x : y;
  const v = h < 4 ? y : h === 12 || h === 14 ? x : z;
  return (h & 1 ? -u : u) + (h & 2 ? -v : v);
}

const fade = (t: number) => t * t * t * (t * (t * 6 - 15) + 10);

/** mx_perlin_noise_vec3 at p. */
export function perlinVec3(p: readonly [number, number, number]): [number, number, number] {
  const I = p.map(Math.floor);
  const f = p.map((v, a) => v - I[a]!);
  const [u, v, w] = f.map(fade) as [number, number, number];
  const corner = (dx: number, dy: number, dz: number) => {
    const h = hash3(I[0]! + dx, I[1]! + dy, I[2]! + dz);
    const hs = [h & 0xff, (h >>> 8) & 0xff, (h >>> 16) & 0xff];
    return hs.map((hc) => gradient(hc, f[0]! - dx, f[1]! - dy, f[2]! - dz));
  };
  const c = [0, 1, 2, 3, 4, 5, 6, 7].map((i) => corner(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  return [0, 1, 2].map((a) => {
    const lerp = (p0: number, p1: number, t: number) => p0 * (1 - t) + p1 * t;
    const z0 = lerp(lerp(c[0]![a]!, c[1]![a]!, u), lerp(c[2]![a]!, c[3]![a]!, u), v);
    const z1 = lerp(lerp(c[4]![a]!, c[5]![a]!, u), lerp(c[6]![a]!, c[7]![a]!, u), v);
    return 0.982 * lerp(z0, z1, w);
  }) as [number, number, number];
}

/**
 * The curl texture: texel (i, j, k) of a size^3 grid at p = (id / size) * aspect * frequency; curl
 * by central differences of the noise at p +- offset per axis, not divided by 2 * offset, x multiplier.
 */
export function curlField(
  size: number,
  aspect: readonly [number, number, number],
  frequency: number,
  offset: number,
  multiplier: number,
): Float64Array {
  const out = new Float64Array(size ** 3 * 4);
  for (let k = 0; k < size; k++)
    for (let j = 0; j < size; j++)
      for (let i = 0; i < size; i++) {
        const p = [i, j, k].map((c, a) => (c / size) * aspect[a]! * frequency) as [number, number, number];
        const at = (a: number, s: number) => perlinVec3(p.map((v, b) => (b === a ? v + s * offset : v)) as [number, number, number]);
        const d = [0, 1, 2].map((a) => {
          const [hi, lo] = [at(a, 1), at(a, -1)];
          return hi.map((h, c) => h - lo[c]!);
        });
        const curl = [d[1]![2]! - d[2]![1]!, d[2]![0]! - d[0]![2]!, d[0]![1]! - d[1]![0]!];
        out.set([...curl.map((c) => c * multiplier), 0], (i + size * (j + size * k)) * 4);
      }
  return out;
}
