/** CPU twins of shader built-ins, for references and metrics that recompute what a graph's shader does. */

/** Hermite smoothstep of the clamped ramp, as WGSL's and GLSL's smoothstep(e0, e1, x). */
export function smoothstep(e0: number, e1: number, x: number): number {
  const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0)));
  return t * t * (3 - 2 * t);
}
