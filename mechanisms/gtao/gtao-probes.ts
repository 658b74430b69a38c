import { and, channelPlane, count, erode, type Mask, maskWhere, not, type Plane, regionMask } from '../../server/image/ao-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { memoized } from '../shared/memo.js';
import type { MetricInputs } from '../shared/metric-set.js';
import { AO_REGION, AO_VIEW } from './probe-views.js';

/** An AO arm's probe readbacks as planes: visibility, and the geometry view's channels. */
export interface AoProbes {
  arm: string;
  visibility: Plane;
  region: Plane;
  distance: Plane;
  worldX: Plane;
  worldZ: Plane;
  /** Everything that is not sky. */
  surface: Mask;
}

type GeometryPlanes = Omit<AoProbes, 'arm' | 'visibility'>;

function geometryPlanes(geo: DecodedTarget): GeometryPlanes {
  const region = channelPlane(geo, 0);
  return {
    region,
    distance: channelPlane(geo, 1),
    worldX: channelPlane(geo, 2),
    worldZ: channelPlane(geo, 3),
    surface: not(regionMask(region, AO_REGION.sky)),
  };
}

/**
 * Planes split out of a readback once: several metric families read the same arm's, and an extreme
 * that takes its primary's geometry view (viewsFrom) reads the primary's planes.
 */
const visibilityPlane = memoized((vis: DecodedTarget) => channelPlane(vis, 0));
const geometryPlanesOnce = memoized(geometryPlanes);

/** The probes of one arm, or the name of the readback that is missing. */
export function probesOf(inputs: MetricInputs, arm: string): AoProbes | string {
  const vis = inputs.targets.get(`${arm}.${AO_VIEW.visibility}`);
  const geo = inputs.targets.get(`${arm}.${AO_VIEW.geometry}`);
  if (!vis) return `${arm}.${AO_VIEW.visibility}`;
  if (!geo) return `${arm}.${AO_VIEW.geometry}`;
  return { arm, visibility: visibilityPlane(vis), ...geometryPlanesOnce(geo) };
}

/** Receiver pixels in a distance band from the nearest occluder, eroded so region edges stay out. */
export function receiverBand(p: AoProbes, minDistance: number, maxDistance: number, erodePx = 1): Mask {
  const receivers = erode(regionMask(p.region, AO_REGION.receiver), erodePx);
  return and(
    receivers,
    maskWhere(p.distance, (d) => d >= minDistance && d <= maxDistance),
  );
}

export const describeMask = (m: Mask, what: string) => `${count(m)} ${what} pixels`;
