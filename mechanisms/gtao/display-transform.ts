/**
 * The display output of a GTAO display graph, channel by channel: Reinhard tone mapping
 * (c * e / (1 + c * e), clamped to [0, 1], as three's reinhardToneMapping) then the sRGB transfer
 * function (IEC 61966-2-1: 12.92 c below 0.0031308, else 1.055 c^(1/2.4) - 0.055).
 */
export function reinhard(c: number, exposure = 1): number {
  const x = Math.max(0, c * exposure);
  return Math.min(1, x / (1 + x));
}

export function srgbEncode(c: number): number {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055;
}

export const displayOf = (c: number, exposure = 1) => srgbEncode(reinhard(c, exposure));
