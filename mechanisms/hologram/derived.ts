/**
 * Hologram handover and rim references (procedural-vfx seed, procedural-vfx-system reference):
 * the absolute-time cycle, the shared sweep range, and the Fresnel incidence of an ellipsoid
 * instance traced analytically from the camera the page built.
 */

export type V3 = [number, number, number];

/** The glitch audit writes world y and the offsets plus this, so they stay positive. */
export const GLITCH_AUDIT_OFFSET = 8;

export interface HandoverState {
  cycle: number;
  current: number;
  next: number;
  progress: number;
}

/**
 * index = floor(elapsed * cycleSpeed) % count, next = (index + 1) % count,
 * progress = min((elapsed - cycle / cycleSpeed) / sweepSeconds, 1).
 */
export function handoverState(elapsed: number, count: number, cycleSpeed = 0.25, sweepSeconds = 1.5): HandoverState {
  if (!(elapsed >= 0) || !Number.isInteger(count) || count < 1 || !(cycleSpeed > 0) || !(sweepSeconds > 0))
    throw new RangeError('elapsed >= 0, integer count >= 1, positive speed and sweep needed');
  const cycle = Math.floor(elapsed * cycleSpeed);
  const current = cycle % count;
  return { cycle, current, next: (current + 1) % count, progress: Math.min((elapsed - cycle / cycleSpeed) / sweepSeconds, 1) };
}

/**
 * The absolute times of the frames the page's driver draws before its views, ending at `elapsed`:
 * three gaps are dropped frames, and the run crosses the handover before `elapsed` (one every 4 s).
 */
export const handoverSequenceTimes = (elapsed: number) =>
  [-4.5, -4.4833, -4.4667, -3, -2.9833, -1.2, -0.3, -0.2833, 0].map((dt) => Math.max(0, elapsed + dt));

/** smoothstep(e0, e1, (sin(gt) sin(k1 gt) + sin(k2 gt)) / 3) with c = [k1, k2, e0, e1]: the seed's glitch gate. */
export function glitchGate(gt: number, c: number[]): number {
  const x = (Math.sin(gt) * Math.sin(c[0]! * gt) + Math.sin(c[1]! * gt)) / 3;
  const u = Math.min(Math.max((x - c[2]!) / (c[3]! - c[2]!), 0), 1);
  return u * u * (3 - 2 * u);
}

/** three's Euler(x, y, 0) in 'XYZ' order as a row-major 3x3 rotation. */
export function eulerXY(x: number, y: number): number[][] {
  const [a, b, c, d] = [Math.cos(x), Math.sin(x), Math.cos(y), Math.sin(y)];
  return [
    [c, 0, d],
    [b * d, a, -b * c],
    [-a * d, b, a * c],
  ];
}

/** minY = min(box.min.y) + positionY - margin, maxY = max(box.max.y) + positionY + margin over every shape. */
export function sharedSweepRange(boxes: { minY: number; maxY: number }[], positionY: number, margin = 0.1): { min: number; max: number } {
  if (boxes.length === 0) throw new RangeError('a sweep range needs at least one shape');
  return {
    min: Math.min(...boxes.map((b) => b.minY)) + positionY - margin,
    max: Math.max(...boxes.map((b) => b.maxY)) + positionY + margin,
  };
}

/** Column-major 4x4 (three's Matrix4.elements) applied to a point or a direction. */
const apply = (m: number[], v: V3, w: number): V3 =>
  [0, 1, 2].map((r) => m[r]! * v[0] + m[4 + r]! * v[1] + m[8 + r]! * v[2] + m[12 + r]! * w) as V3;

/** Inverse of the upper 3x3 of a column-major 4x4, as row-major rows. */
function inverse3(m: number[]): number[][] {
  const a = [0, 1, 2].map((r) => [m[r]!, m[4 + r]!, m[8 + r]!]);
  const [a0, a1, a2] = a as [number[], number[], number[]];
  const det =
    a0[0]! * (a1[1]! * a2[2]! - a1[2]! * a2[1]!) -
    a0[1]! * (a1[0]! * a2[2]! - a1[2]! * a2[0]!) +
    a0[2]! * (a1[0]! * a2[1]! - a1[1]! * a2[0]!);
  if (det === 0 || !Number.isFinite(det)) throw new RangeError('singular instance matrix');
  const c = (r: number, col: number) => {
    const rows = [0, 1, 2].filter((i) => i !== col);
    const cols = [0, 1, 2].filter((i) => i !== r);
    const minor = a[rows[0]!]![cols[0]!]! * a[rows[1]!]![cols[1]!]! - a[rows[0]!]![cols[1]!]! * a[rows[1]!]![cols[0]!]!;
    return ((r + col) % 2 ? -minor : minor) / det;
  };
  return [0, 1, 2].map((r) => [0, 1, 2].map((col) => c(r, col)));
}

const norm = (v: V3): V3 => {
  const l = Math.hypot(...v);
  return [v[0] / l, v[1] / l, v[2] / l];
};

/** World ray through pixel (px, py) (row 0 at the top, pixel centres) of a perspective camera. */
export function perspectiveRay(
  cameraMatrix: number[],
  fovRad: number,
  aspect: number,
  width: number,
  height: number,
  px: number,
  py: number,
): { origin: V3; dir: V3 } {
  const t = Math.tan(fovRad / 2);
  const x = (((px + 0.5) / width) * 2 - 1) * aspect * t;
  const y = (1 - ((py + 0.5) / height) * 2) * t;
  return { origin: [cameraMatrix[12]!, cameraMatrix[13]!, cameraMatrix[14]!], dir: norm(apply(cameraMatrix, [x, y, -1], 0)) };
}

/**
 * The nearest hit of a ray with the unit sphere transformed by `instance` (column-major 4x4),
 * and its incidence F = (1 - |N.V|)^2 with N = normalize(M3^-T * p_local), V = -dir.
 */
export function ellipsoidFresnel(instance: number[], origin: V3, dir: V3): { hit: boolean; fresnel: number } {
  const inv = inverse3(instance);
  const local = (v: V3): V3 => [0, 1, 2].map((r) => inv[r]![0]! * v[0] + inv[r]![1]! * v[1] + inv[r]![2]! * v[2]) as V3;
  const o = local([origin[0] - instance[12]!, origin[1] - instance[13]!, origin[2] - instance[14]!]);
  const d = local(dir);
  const a = d[0] ** 2 + d[1] ** 2 + d[2] ** 2;
  const b = 2 * (o[0] * d[0] + o[1] * d[1] + o[2] * d[2]);
  const c = o[0] ** 2 + o[1] ** 2 + o[2] ** 2 - 1;
  const disc = b * b - 4 * a * c;
  if (disc < 0) return { hit: false, fresnel: NaN };
  const s = (-b - Math.sqrt(disc)) / (2 * a);
  if (s <= 0) return { hit: false, fresnel: NaN };
  const p: V3 = [o[0] + d[0] * s, o[1] + d[1] * s, o[2] + d[2] * s];
  // Inverse transpose: row r of M^-T is column r of M^-1.
  const n = norm([0, 1, 2].map((r) => inv[0]![r]! * p[0] + inv[1]![r]! * p[1] + inv[2]![r]! * p[2]) as V3);
  const ndv = Math.abs(n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2]);
  return { hit: true, fresnel: (1 - ndv) ** 2 };
}
