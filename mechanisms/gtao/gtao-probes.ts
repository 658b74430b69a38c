import { and, channelPlane, count, erode, type Mask, maskInRange, not, type Plane, regionMask } from '../../server/image/ao-measures.js';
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
    surface: not(regionPixels({ region }, AO_REGION.sky)),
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

/** A region's masks by region code and erosion radius, per region plane: most metric families ask for the same few. */
const regionMasks = memoized((_region: Plane) => new Map<string, Mask>());

/** The pixels of one region code, eroded by `erodePx` so its edges stay out; shared, so never written to. */
export function regionPixels(p: Pick<AoProbes, 'region'>, region: number, erodePx = 0): Mask {
  const known = regionMasks(p.region);
  const key = `${region} ${erodePx}`;
  let m = known.get(key);
  if (!m) {
    m = erodePx === 0 ? regionMask(p.region, region) : erode(regionPixels(p, region), erodePx);
    known.set(key, m);
  }
  return m;
}

/** Receiver pixels in a distance band from the nearest occluder, eroded so region edges stay out. */
export function receiverBand(p: AoProbes, minDistance: number, maxDistance: number, erodePx = 1): Mask {
  return and(regionPixels(p, AO_REGION.receiver, erodePx), maskInRange(p.distance, minDistance, maxDistance));
}

export const describeMask = (m: Mask, what: string) => `${count(m)} ${what} pixels`;
