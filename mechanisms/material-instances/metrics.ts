import { maskedMax, maskIoU, thresholdMask } from '../../server/image/material-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { fact, interior, views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { MATERIAL_INSTANCES_FACTS } from './facts.js';

/**
 * Instanced dissolve: one material and one pipeline for every instance, and the dissolve mask of
 * the visible pass equal to the shadow's: IoU of the casters' coverage seen through the shadow
 * camera and the receiver's shadowed pixels through the same projection.
 */
export function materialInstancesMetrics(inputs: MetricInputs, out: MetricSet): void {
  const from = (key: string, metric: string, unit: string, source: string) => {
    const v = fact(inputs, key);
    if (v === undefined) out.missing(metric, `the page did not report ${key}`);
    else out.put(metric, v, unit, 'Measured', `${source}, ${inputs.adapter}`);
  };
  const n = fact(inputs, MATERIAL_INSTANCES_FACTS.instances);
  from(
    MATERIAL_INSTANCES_FACTS.casterMaterials,
    'materials.instancing.materials',
    'materials',
    `distinct materials over the ${n ?? '?'} instances' scene objects as built`,
  );
  from(
    MATERIAL_INSTANCES_FACTS.casterPipelines,
    'materials.instancing.pipelines',
    'render pipelines',
    `distinct render pipelines of the casters' render objects after a real render (renderer internals, as renderer.debug reads them)`,
  );
  from(
    MATERIAL_INSTANCES_FACTS.casterDrawCalls,
    'materials.instancing.draw-calls',
    'draw calls',
    'renderer.info.render.drawCalls issued by one render of the casters',
  );
  from(MATERIAL_INSTANCES_FACTS.casterObjects, 'materials.instancing.objects', 'objects', 'scene objects carrying the instances');

  const v = views(inputs, ['visible-mask', 'shadow-mask']);
  const keys = ['materials.dissolve-mask-iou', 'materials.dissolve-visible-fraction'];
  if (typeof v === 'string') return keys.forEach((k) => out.missing(k, v));
  const [visible, shadow] = v as [DecodedTarget, DecodedTarget];
  const seen = interior(visible);
  const lit = interior(shadow);
  // The receiver is uniformly lit where unshadowed: shadowed = below half its brightest pixel.
  const brightest = maskedMax(shadow, lit).maxChannel;
  const shadowed = thresholdMask(shadow, brightest / 2, true, lit);
  const r = maskIoU(seen, shadowed);
  out.put(
    keys[0]!,
    r.iou,
    'IoU',
    'Measured',
    `IoU of the casters' visible coverage (alpha > 0.5 through the shadow camera's projection) and the lit receiver's shadowed pixels (radiance below half its maximum, BasicShadowMap, same projection): ${r.intersection} / ${r.union} pixels, ${inputs.adapter}`,
  );
  const pixels = visible.width * visible.height;
  out.put(
    keys[1]!,
    seen.reduce((s, x) => s + x, 0) / pixels,
    'fraction of pixels',
    'Measured',
    `visible caster coverage after per-instance dissolve, ${inputs.adapter}`,
  );
}
