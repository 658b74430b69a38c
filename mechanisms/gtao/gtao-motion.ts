import { and, channelPlane, count, erode, type Mask, maskWhere, regionMask } from '../../server/image/ao-measures.js';
import { median } from '../../server/stats/statistics.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { AO_REGION, AO_SCENE, AO_VIEW } from './probe-views.js';

/** The box's pixels in a geometry readback: occluder pixels in front of the wall. */
function boxMask(geometry: DecodedTarget): Mask {
  return and(
    regionMask(channelPlane(geometry, 0), AO_REGION.occluder),
    maskWhere(channelPlane(geometry, 3), (z) => z > AO_SCENE.wallFrontZ + 0.02),
  );
}

/**
 * Presented motion, by reprojection: each moving box pixel of the velocity frame is followed back
 * by its velocity (NDC offset, rows down) into the geometry at the previous presented pose, and
 * the world x there is subtracted from the world x at the current pose. Velocity from adjacent
 * presented poses lands on the same surface point, so the median difference is the box's motion
 * between the two presented frames, boxSpeed / presentHz (bilinear world x, only where all four
 * taps lie on the box).
 */
export function gtaoMotionMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || graph.boxSpeed === 0) return;
  const arm = inputs.primary;
  const key = 'ao.velocity-presented-ratio';
  const names = [AO_VIEW.velocity, AO_VIEW.geometry, AO_VIEW.geometryPrevious];
  const [velocity, current, previous] = names.map((v) => inputs.targets.get(`${arm}.${v}`));
  if (!velocity || !current || !previous) return out.missing(key, `readback ${arm}.${names.join(`/${arm}.`)} missing`);
  const { width: w, height: h } = velocity;
  const vx = channelPlane(velocity, 0).values;
  const vy = channelPlane(velocity, 1).values;
  const xNow = channelPlane(current, 2).values;
  const xBefore = channelPlane(previous, 2).values;
  const onBoxBefore = boxMask(previous).bits;
  const probe = erode(boxMask(current), 2);
  const moved: number[] = [];
  probe.bits.forEach((on, i) => {
    if (!on || (vx[i] === 0 && vy[i] === 0)) return;
    const px = (i % w) - (vx[i]! * w) / 2;
    const py = Math.floor(i / w) + (vy[i]! * h) / 2;
    const [x0, y0] = [Math.floor(px), Math.floor(py)];
    if (x0 < 0 || y0 < 0 || x0 + 1 >= w || y0 + 1 >= h) return;
    const taps = [y0 * w + x0, y0 * w + x0 + 1, (y0 + 1) * w + x0, (y0 + 1) * w + x0 + 1];
    if (taps.some((t) => !onBoxBefore[t])) return;
    const [fx, fy] = [px - x0, py - y0];
    const [a, b, c, d] = taps.map((t) => xBefore[t]!);
    const before = (a! * (1 - fx) + b! * fx) * (1 - fy) + (c! * (1 - fx) + d! * fx) * fy;
    moved.push(xNow[i]! - before);
  });
  if (moved.length === 0) return out.missing(key, `no moving box pixel of arm ${arm} reprojects onto the box`);
  const expected = graph.boxSpeed / graph.presentHz / graph.metersPerWorldUnit;
  const shift = median(moved);
  out.put(
    'ao.reprojected-motion',
    shift,
    'world units',
    'Measured',
    `median world x (current presented pose) - world x at the pixel its velocity leads back to (previous presented pose) over ${moved.length} of ${count(probe)} box pixels, arm ${arm}, ${inputs.adapter}`,
  );
  out.put(
    key,
    shift / expected,
    'ratio',
    'Measured',
    `reprojected motion ${shift.toFixed(4)} / boxSpeed ${graph.boxSpeed} / presentHz ${graph.presentHz} (${expected.toFixed(4)} world units between presented frames), arm ${arm}, ${inputs.adapter}`,
  );
}
