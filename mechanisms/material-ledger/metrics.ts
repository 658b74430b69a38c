import { materialSamples } from '../shared/wgsl-ledger.js';
import { fact } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { MATERIAL_LEDGER_FACTS } from './facts.js';
import { BUILT_FACTS } from '../shared/facts.js';

/**
 * The sample and binding ledger: the declared material samples (projections x lookups x taps,
 * Derived) against the texture sample operations counted in the fragment WGSL three generated
 * for the material (Measured on the page after a real render), and the stage's bindings against
 * this device's per-stage limits.
 */
export function materialLedgerMetrics(inputs: MetricInputs, out: MetricSet): void {
  const projections = fact(inputs, MATERIAL_LEDGER_FACTS.projectionCount);
  const lookups = fact(inputs, MATERIAL_LEDGER_FACTS.declaredTextureLookups);
  const taps = fact(inputs, MATERIAL_LEDGER_FACTS.manualTaps);
  const counted = fact(inputs, 'built.wgsl.fragment-material-sample-ops');
  const total = fact(inputs, MATERIAL_LEDGER_FACTS.wgslFragmentSampleOps);
  let derived: number | undefined;
  if (projections === undefined || lookups === undefined || taps === undefined) out.missing('derived.material-texture-samples', 'the page did not report the declared ledger');
  else {
    derived = materialSamples([{ projections, lookups, taps }]);
    out.put('derived.material-texture-samples', derived, 'samples per fragment', 'Derived', `seed S_material = projectionCount x textureLookups x manualTaps = ${projections} x ${lookups} x ${taps} (declared: colour + data${lookups > 2 ? ' + normal' : ''} textures, triplanar)`);
  }
  const wgsl = 'counted (each call site once) in the fragment WGSL three generated for the material, read from its render object after a real render';
  if (counted === undefined || total === undefined) out.missing('materials.wgsl.fragment-texture-samples', 'the page did not count the generated WGSL (no render happened)');
  else {
    out.put('materials.wgsl.fragment-texture-samples', counted, 'sample operations', 'Measured', `textureSample*/textureGather*/textureLoad on the material's own texture bindings, ${wgsl}, ${inputs.adapter}`);
    out.put('materials.wgsl.fragment-renderer-texture-samples', total - counted, 'sample operations', 'Measured', `sample operations on textures the renderer binds into the same pipeline (r185 lighting's DFG LUT), ${wgsl}, ${inputs.adapter}`);
  }
  if (derived === undefined || counted === undefined) out.missing('materials.wgsl.sample-ledger-mismatch', 'declared or counted samples missing');
  else out.put('materials.wgsl.sample-ledger-mismatch', counted - derived, 'sample operations', 'Measured', `WGSL sample operations ${counted} minus the declared ledger ${derived}`);

  for (const [what, limitKey] of [
    ['sampled-textures', BUILT_FACTS.limitMaxSampledTexturesPerShaderStage],
    ['samplers', BUILT_FACTS.limitMaxSamplersPerShaderStage],
    ['storage-textures', BUILT_FACTS.limitMaxStorageTexturesPerShaderStage],
  ] as const) {
    const used = fact(inputs, `built.wgsl.fragment-${what}`);
    const limit = fact(inputs, limitKey);
    const key = `materials.wgsl.fragment-${what}-headroom`;
    if (used === undefined || limit === undefined) {
      out.missing(key, `fragment ${what} or the device limit not reported`);
      continue;
    }
    out.put(`materials.wgsl.fragment-${what}`, used, 'bindings', 'Measured', `${what} bindings declared in the material's fragment WGSL (renderer and scene bindings included), ${inputs.adapter}`);
    out.put(key, limit - used, 'bindings', 'Measured', `device.limits ${limitKey.replace('built.limit.', '')} ${limit} minus the ${used} declared in the fragment stage, ${inputs.adapter}`);
  }
  const uv = fact(inputs, MATERIAL_LEDGER_FACTS.geometryHasUv);
  if (uv === undefined) out.missing('materials.triplanar-geometry-has-uv', 'not reported');
  else out.put('materials.triplanar-geometry-has-uv', uv, 'boolean', 'Measured', 'whether the triplanar body as built carries a uv attribute (triplanar only where a workload is UV-less)');
}
