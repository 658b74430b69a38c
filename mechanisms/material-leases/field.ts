/** The producer's field of generation g at horizontal map coordinate u in [0, 1]. */
export function causeField(p: { base: number; step: number; amplitude: number; frequency: number }, u: number, g: number): number {
  return p.base + p.step * g + p.amplitude * Math.sin(2 * Math.PI * p.frequency * u);
}
