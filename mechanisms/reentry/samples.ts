/**
 * Which wake vertices the page reports and the profile gate compares with the seed's formula:
 * five around the ring, at the front, middle and tail ring, as (i, j) of an R x L tube whose
 * vertex (i, j) is at index j * (R + 1) + i.
 */
export function sampledVertices(radialSegments: number, longitudinalSegments: number): [number, number][] {
  const R = radialSegments;
  const L = longitudinalSegments;
  const around = [...new Set([0, 3, Math.floor(R / 3), Math.floor(R / 2) + 1, R - 1])].filter((i) => i >= 0 && i <= R);
  const along = [...new Set([0, Math.floor(L / 2), L])];
  return along.flatMap((j) => around.map((i) => [i, j] as [number, number]));
}

/** The layers of the seed's composition, as the page names the meshes it draws. */
export const WAKE_LAYERS = ['core', 'haze', 'lobe-left', 'lobe-right'] as const;
export type WakeLayer = (typeof WAKE_LAYERS)[number];
