import { and, channelPlane, count, erode, type Mask, maskWhere, not, type Plane, regionMask } from '../../server/image/ao-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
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

/** Probes already split out of a visibility readback: several metric families read the same arm's. */
const split = new WeakMap<DecodedTarget, { geo: DecodedTarget; probes: AoProbes }>();

/** The probes of one arm, or the name of the readback that is missing. */
export function probesOf(inputs: MetricInputs, arm: string): AoProbes | string {
  const vis = inputs.targets.get(`${arm}.${AO_VIEW.visibility}`);
  const geo = inputs.targets.get(`${arm}.${AO_VIEW.geometry}`);
  if (!vis) return `${arm}.${AO_VIEW.visibility}`;
  if (!geo) return `${arm}.${AO_VIEW.geometry}`;
  const done = split.get(vis);
  if (done?.geo === geo && done.probes.arm === arm) return done.probes;
  const probes = splitProbes(arm, vis, geo);
  split.set(vis, { geo, probes });
  return probes;
}

type GeometryPlanes = Omit<AoProbes, 'arm' | 'visibility'>;

/** A geometry view's planes: arms that share the view (an extreme reads its primary's) share them. */
const geometrySplit = new WeakMap<DecodedTarget, GeometryPlanes>();

function geometryPlanes(geo: DecodedTarget): GeometryPlanes {
  const done = geometrySplit.get(geo);
  if (done) return done;
  const region = channelPlane(geo, 0);
  const planes = {
    region,
    distance: channelPlane(geo, 1),
    worldX: channelPlane(geo, 2),
    worldZ: channelPlane(geo, 3),
    surface: not(regionMask(region, AO_REGION.sky)),
  };
  geometrySplit.set(geo, planes);
  return planes;
}

function splitProbes(arm: string, vis: DecodedTarget, geo: DecodedTarget): AoProbes {
  return { arm, visibility: channelPlane(vis, 0), ...geometryPlanes(geo) };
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
