import type { z } from 'zod';
import type { GtaoGraph } from './params.js';
import { AO_VIEW } from './probe-views.js';

type Gtao = z.infer<typeof GtaoGraph>;

/**
 * GTAONode's own parameters and how its output is composed: two arms that differ only in these
 * draw the same scene from the same camera, so their geometry views (region, occluder distance,
 * world x/z, written by the geometry materials, not by AO) are the same texels.
 */
const AO_ONLY = new Set<string>([
  'samples',
  'resolutionScale',
  'radius',
  'radiusPixels',
  'thickness',
  'sigmaZ',
  'upsampling',
  'denoisePlacement',
  'aoComposition',
  'aoSampling',
  'drawUntil',
  'output',
  'outputTransform',
]);

/** A scene that does not change from frame to frame: no temporal jitter, history events or moving box. */
const still = (g: Gtao) => g.temporal === 'off' && g.cameraCut === 'none' && g.boxSpeed === 0;

/**
 * The views an arm of `graph` would draw as `other`'s arm at the same size and features already
 * does: the geometry view, when both scenes stand still and only AO parameters differ.
 */
export function gtaoViewsSharedWith(graph: Gtao, other: Gtao): string[] {
  const keys = new Set([...Object.keys(graph), ...Object.keys(other)]) as Set<keyof Gtao & string>;
  const sameScene = [...keys].every((k) => AO_ONLY.has(k) || JSON.stringify(graph[k]) === JSON.stringify(other[k]));
  return sameScene && still(graph) && still(other) ? [AO_VIEW.geometry] : [];
}
