import { extremeArmName } from '../../schemas/arm-plan.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { BUILT_FACTS } from '../shared/facts.js';
import { fact, interior, views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { materialSamples } from '../shared/wgsl-ledger.js';
import { MATERIAL_LEDGER_FACTS } from './facts.js';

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
  if (projections === undefined || lookups === undefined || taps === undefined)
    out.missing('derived.material-texture-samples', 'the page did not report the declared ledger');
  else {
    derived = materialSamples([{ projections, lookups, taps }]);
    out.put(
      'derived.material-texture-samples',
      derived,
      'samples per fragment',
      'Derived',
      `seed S_material = projectionCount x textureLookups x manualTaps = ${projections} x ${lookups} x ${taps} (declared: colour + data${lookups > 2 ? ' + normal' : ''} textures, triplanar)`,
    );
  }
  const wgsl =
    'counted (each call site once) in the fragment WGSL three generated for the material, read from its render object after a real render';
  if (counted === undefined || total === undefined)
    out.missing('materials.wgsl.fragment-texture-samples', 'the page did not count the generated WGSL (no render happened)');
  else {
    out.put(
      'materials.wgsl.fragment-texture-samples',
      counted,
      'sample operations',
      'Measured',
      `textureSample*/textureGather*/textureLoad on the material's own texture bindings, ${wgsl}, ${inputs.adapter}`,
    );
    out.put(
      'materials.wgsl.fragment-renderer-texture-samples',
      total - counted,
      'sample operations',
      'Measured',
      `sample operations on textures the renderer binds into the same pipeline (r185 lighting's DFG LUT), ${wgsl}, ${inputs.adapter}`,
    );
  }
  if (derived === undefined || counted === undefined)
    out.missing('materials.wgsl.sample-ledger-mismatch', 'declared or counted samples missing');
  else
    out.put(
      'materials.wgsl.sample-ledger-mismatch',
      counted - derived,
      'sample operations',
      'Measured',
      `WGSL sample operations ${counted} minus the declared ledger ${derived}`,
    );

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
    out.put(
      `materials.wgsl.fragment-${what}`,
      used,
      'bindings',
      'Measured',
      `${what} bindings declared in the material's fragment WGSL (renderer and scene bindings included), ${inputs.adapter}`,
    );
    out.put(
      key,
      limit - used,
      'bindings',
      'Measured',
      `device.limits ${limitKey.replace('built.limit.', '')} ${limit} minus the ${used} declared in the fragment stage, ${inputs.adapter}`,
    );
  }
  materialAllowance(inputs, out);
  sampleCeilingMetric(inputs, out, counted);
  vertexStageStorage(inputs, out);
  arrayLayoutMetrics(inputs, out);
  const live = fact(inputs, MATERIAL_LEDGER_FACTS.peakLiveBytes);
  if (live === undefined) out.missing('materials.memory.peak-live-bytes', 'the page did not report live bytes (no draw happened)');
  else
    out.put(
      'materials.memory.peak-live-bytes',
      live,
      'bytes',
      'Measured',
      `three's renderer.info.memory.total (textures, attributes, uniform buffers) grown from before the arm was built to the most after any of its draws and views, ${inputs.adapter}`,
    );
  triplanarMetrics(inputs, out);
  tapLedgerMetrics(inputs, out);
  frameRecordMetrics(inputs, out);
  postPassLedger(inputs, out);

  const uv = fact(inputs, MATERIAL_LEDGER_FACTS.geometryHasUv);
  if (uv === undefined) out.missing('materials.triplanar-geometry-has-uv', 'not reported');
  else
    out.put(
      'materials.triplanar-geometry-has-uv',
      uv,
      'boolean',
      'Measured',
      'whether the triplanar body as built carries a uv attribute (triplanar only where a workload is UV-less)',
    );
}

/**
 * The seed's allowance B_material = B_device - B_renderer - B_scene_shared for sampled textures of
 * the fragment stage: B_device from device.limits, the bindings that are not the material's own
 * (renderer and scene, e.g. r185's DFG LUT) counted in the generated WGSL, and the material's own.
 */
function materialAllowance(inputs: MetricInputs, out: MetricSet): void {
  const keys = ['derived.b-material.sampled-textures', 'materials.wgsl.material-sampled-textures-over-allowance'];
  const device = fact(inputs, BUILT_FACTS.limitMaxSampledTexturesPerShaderStage);
  const all = fact(inputs, 'built.wgsl.fragment-sampled-textures');
  const own = fact(inputs, 'built.wgsl.fragment-material-sampled-textures');
  if (device === undefined || all === undefined || own === undefined)
    return keys.forEach((k) => out.missing(k, 'the device limit or the fragment WGSL binding counts were not reported'));
  const allowance = device - (all - own);
  out.put(
    keys[0]!,
    allowance,
    'bindings',
    'Derived',
    `B_material = B_device ${device} - (B_renderer + B_scene_shared) ${all - own}: sampled-texture bindings of the fragment WGSL that are not the material's own, ${inputs.adapter}`,
  );
  out.put(
    keys[1]!,
    own - allowance,
    'bindings',
    'Measured',
    `the material's own ${own} sampled-texture bindings in its fragment WGSL minus B_material ${allowance}, ${inputs.adapter}`,
  );
}

/** The counted fragment samples against the manifest's Authored trial ceiling (no portable acceptance status). */
function sampleCeilingMetric(inputs: MetricInputs, out: MetricSet, counted: number | undefined): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-ledger' || g.sampleCeiling === undefined) return;
  const key = 'materials.wgsl.samples-over-authored-ceiling';
  if (counted === undefined) return out.missing(key, 'the page did not count the generated WGSL (no render happened)');
  out.put(
    key,
    counted - g.sampleCeiling,
    'sample operations',
    'Measured',
    `the material's ${counted} fragment sample operations in the generated WGSL minus the manifest's Authored trial ceiling graph.sampleCeiling ${g.sampleCeiling}; a ceiling is a planning value for this adapter, not a portable acceptance, ${inputs.adapter}`,
  );
}

/**
 * Storage resources the vertex stage declares against the vertex stage's own limits (not the
 * per-stage aggregate): a compatibility-mode device may allow none there. The smaller headroom of
 * storage buffers and storage textures.
 */
function vertexStageStorage(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.wgsl.vertex-storage-headroom';
  const buffers = fact(inputs, 'built.wgsl.vertex-storage-buffers');
  const textures = fact(inputs, 'built.wgsl.vertex-storage-textures');
  const bufferLimit = fact(inputs, MATERIAL_LEDGER_FACTS.limitVertexStorageBuffers);
  const textureLimit = fact(inputs, MATERIAL_LEDGER_FACTS.limitVertexStorageTextures);
  if (buffers === undefined || textures === undefined)
    return out.missing(key, 'the page did not count the generated vertex WGSL (no render happened)');
  if (bufferLimit === undefined || textureLimit === undefined)
    return out.missing(key, 'the device exposes no maxStorageBuffersInVertexStage / maxStorageTexturesInVertexStage limits');
  out.put(
    key,
    Math.min(bufferLimit - buffers, textureLimit - textures),
    'bindings',
    'Measured',
    `min(maxStorageBuffersInVertexStage ${bufferLimit} - ${buffers} var<storage> buffers, maxStorageTexturesInVertexStage ${textureLimit} - ${textures} storage textures) of the material's vertex WGSL, ${inputs.adapter}`,
  );
}

/**
 * The same material with its data and normal maps as layers of one array texture (the manifest's
 * extreme of `textureLayout: array`) against the separate maps of the primary arm, both counted in
 * their generated fragment WGSL: the material's own sampled-texture bindings saved, and the change
 * in its sample operations (the seed: arrays/atlases reduce bindings, not sample operations).
 */
function arrayLayoutMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  const extreme = inputs.manifest.extremes?.find((e) => e.params.textureLayout === 'array');
  if (g.kind !== 'material-ledger' || g.textureLayout !== 'separate' || !extreme) return;
  const keys = ['materials.array.bindings-saved', 'materials.array.sample-ops-change'];
  const arm = extremeArmName(extreme.id);
  const arrayed = inputs.build.arms.find((a) => a.name === arm)?.facts ?? {};
  const [ownBefore, ownAfter, opsBefore, opsAfter] = [
    fact(inputs, 'built.wgsl.fragment-material-sampled-textures'),
    arrayed['built.wgsl.fragment-material-sampled-textures'],
    fact(inputs, 'built.wgsl.fragment-material-sample-ops'),
    arrayed['built.wgsl.fragment-material-sample-ops'],
  ];
  if (ownBefore === undefined || ownAfter === undefined || opsBefore === undefined || opsAfter === undefined)
    return keys.forEach((k) => out.missing(k, `the primary arm or ${arm} reported no fragment WGSL counts`));
  out.put(
    keys[0]!,
    ownBefore - ownAfter,
    'bindings',
    'Measured',
    `the material's own sampled-texture bindings in the fragment WGSL with separate maps (${ownBefore}) minus with the data and normal maps as array layers (${ownAfter}, arm ${arm}), ${inputs.adapter}`,
  );
  arrayImageDifference(inputs, out, arm);
  out.put(
    keys[1]!,
    opsAfter - opsBefore,
    'sample operations',
    'Measured',
    `the material's own fragment sample operations with array layers (${opsAfter}, arm x-${extreme.id}) minus with separate maps (${opsBefore}), ${inputs.adapter}`,
  );
}

/**
 * The lit image with array layers against the one with separate maps: packing lanes that agree in
 * colour space, coordinates and filter changes nothing a pixel shows.
 */
function arrayImageDifference(inputs: MetricInputs, out: MetricSet, arm: string): void {
  const key = 'materials.array.hdr-max-difference';
  const separate = inputs.targets.get(`${inputs.primary}.hdr`);
  const arrayed = inputs.targets.get(`${arm}.hdr`);
  if (!separate || !arrayed || separate.width !== arrayed.width || separate.height !== arrayed.height)
    return out.missing(key, `the hdr readbacks of ${inputs.primary} and ${arm} are missing or differ in size`);
  const covered = interior(separate);
  let max = 0;
  for (let i = 0; i < covered.length; i++) {
    if (!covered[i]) continue;
    for (let c = 0; c < 3; c++)
      max = Math.max(max, Math.abs(arrayed.data[i * arrayed.channels + c]! - separate.data[i * separate.channels + c]!));
  }
  out.put(
    key,
    max,
    'linear radiance',
    'Measured',
    `max channel |hdr with array layers (${arm}) - hdr with separate maps| over the covered pixels, ${inputs.adapter}`,
  );
}

/**
 * Triplanar blend weights against the seed's w_i = |n_i|^k / sum |n_j|^k from the object-normal
 * readback (k the manifest's sharpness), and the project's projection at k = 1 against r185's
 * triplanarTexture() (weights |n| / sum |n|) on the same texture and coordinates.
 */
function triplanarMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-ledger') return;
  const keys = ['materials.triplanar-weight-max-error', 'materials.triplanar-r185-max-difference'];
  const v = views(inputs, ['triplanar-weights', 'normal-local', 'own-triplanar-k1', 'r185-triplanar']);
  if (typeof v === 'string') return keys.forEach((k) => out.missing(k, v));
  const [weights, normal, own, r185] = v as DecodedTarget[];
  const mask = interior(weights!, 1);
  let weightError = 0;
  let difference = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const n = [0, 1, 2].map((c) => Math.abs(normal!.data[i * normal!.channels + c]!) ** g.sharpness);
    const sum = n[0]! + n[1]! + n[2]!;
    for (let c = 0; c < 3; c++) {
      weightError = Math.max(weightError, Math.abs(weights!.data[i * weights!.channels + c]! - n[c]! / sum));
      difference = Math.max(difference, Math.abs(own!.data[i * own!.channels + c]! - r185!.data[i * r185!.channels + c]!));
    }
    pixels++;
  }
  out.put(
    keys[0]!,
    pixels ? weightError : NaN,
    'weight',
    'Measured',
    `max |blend-weight readback - Derived |n_i|^${g.sharpness} / sum_j |n_j|^${g.sharpness}| from the object-normal readback, over ${pixels} covered pixels, ${inputs.adapter}`,
  );
  out.put(
    keys[1]!,
    pixels ? difference : NaN,
    'linear colour',
    'Measured',
    `max channel |own triplanar colour at k = 1 - r185 triplanarTexture() colour| on the same texture, coordinates and scale, over ${pixels} covered pixels, ${inputs.adapter}`,
  );
}

/** Hex tiling blends three lattice cells (Mikkelsen 2022): three filtered samples per lookup. */
const HEX_CELLS = 3;

/**
 * The extremes that add taps to every lookup of the plain primary arm (`tiling: hex`, `anisoTaps`
 * above 1): each one's fragment sample operations in its generated WGSL against the ledger Derived
 * from the manifest (projections x lookups x taps, taps = anisoTaps x 3 when hex-tiled), and for
 * manual anisotropic taps the close-inspection value they buy: the mean change of the lit image
 * over the covered pixels, against the primary arm's hardware-filtered one.
 */
function tapLedgerMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-ledger' || g.tiling !== 'plain' || g.anisoTaps !== 1) return;
  for (const e of inputs.manifest.extremes ?? []) {
    const tiling = e.params.tiling === 'hex' ? 'hex' : g.tiling;
    const anisoTaps = typeof e.params.anisoTaps === 'number' ? e.params.anisoTaps : g.anisoTaps;
    const mode = tiling === 'hex' ? 'hex' : anisoTaps > 1 ? 'aniso' : undefined;
    if (mode === undefined) continue;
    const arm = extremeArmName(e.id);
    const normal = typeof e.params.normalTexture === 'boolean' ? e.params.normalTexture : g.normalTexture;
    const path = { projections: 3, lookups: 2 + (normal ? 1 : 0), taps: anisoTaps * (tiling === 'hex' ? HEX_CELLS : 1) };
    const derived = materialSamples([path]);
    const key = `materials.${mode}.sample-ledger-mismatch`;
    out.put(
      `derived.${mode}.material-texture-samples`,
      derived,
      'samples per fragment',
      'Derived',
      `seed S_material = projections x lookups x taps = ${path.projections} x ${path.lookups} x ${path.taps} (${anisoTaps} manual anisotropic tap(s)${tiling === 'hex' ? ` x ${HEX_CELLS} hex cells` : ''} per lookup), from the manifest's extreme ${e.id}`,
    );
    const counted = inputs.build.arms.find((a) => a.name === arm)?.facts['built.wgsl.fragment-material-sample-ops'];
    const plain = fact(inputs, 'built.wgsl.fragment-material-sample-ops');
    if (counted === undefined) out.missing(key, `arm ${arm} reported no fragment WGSL counts (no render happened)`);
    else {
      out.put(
        key,
        counted - derived,
        'sample operations',
        'Measured',
        `the material's own fragment sample operations in the WGSL generated for arm ${arm} (${counted}) minus the Derived ledger ${derived}, ${inputs.adapter}`,
      );
      if (plain !== undefined)
        out.put(
          `materials.${mode}.sample-ops-added`,
          counted - plain,
          'sample operations',
          'Measured',
          `fragment sample operations of arm ${arm} (${counted}) minus the plain primary arm's (${plain}), both counted in their generated WGSL, ${inputs.adapter}`,
        );
    }
    if (mode === 'aniso') closeInspection(inputs, out, arm);
  }
}

/** Mean over covered pixels and channels of |hdr with manual taps - hdr of the primary arm|. */
function closeInspection(inputs: MetricInputs, out: MetricSet, arm: string): void {
  const key = 'materials.aniso.close-inspection-difference';
  const plain = inputs.targets.get(`${inputs.primary}.hdr`);
  const tapped = inputs.targets.get(`${arm}.hdr`);
  if (!plain || !tapped || plain.width !== tapped.width || plain.height !== tapped.height)
    return out.missing(key, `the hdr readbacks of ${inputs.primary} and ${arm} are missing or differ in size`);
  const covered = interior(plain);
  let sum = 0;
  let n = 0;
  for (let i = 0; i < covered.length; i++) {
    if (!covered[i]) continue;
    for (let c = 0; c < 3; c++) sum += Math.abs(tapped.data[i * tapped.channels + c]! - plain.data[i * plain.channels + c]!);
    n += 3;
  }
  out.put(
    key,
    n ? sum / n : NaN,
    'linear radiance',
    'Measured',
    `mean channel |hdr with manual anisotropic taps (${arm}) - hdr with the hardware trilinear sample| over ${n / 3} covered pixels, ${inputs.adapter}`,
  );
}

/**
 * The frame record's covered fragments and overdraw: covered pixels of the lit body's readback
 * against the Derived disc area pi r^2 (W / 2)(H / 2) of the manifest's body radius under the plate
 * camera's [-1, 1]^2 view, and fragments rasterized per covered pixel from the fragment-count view.
 */
function frameRecordMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-ledger') return;
  const keys = [
    'materials.record.covered-fragments-relative-error',
    'materials.record.overdraw',
    'materials.record.max-fragments-per-pixel',
  ];
  const v = views(inputs, ['hdr', 'fragment-count']);
  if (typeof v === 'string') return keys.forEach((k) => out.missing(k, v));
  const [hdr, count] = v as DecodedTarget[];
  const covered = interior(hdr!);
  let pixels = 0;
  let fragments = 0;
  let most = 0;
  for (let i = 0; i < covered.length; i++) {
    const f = count!.data[i * count!.channels]!;
    fragments += f;
    most = Math.max(most, f);
    pixels += covered[i]!;
  }
  const disc = Math.PI * g.bodyRadius ** 2 * (hdr!.width / 2) * (hdr!.height / 2);
  out.put(
    'materials.record.covered-fragments',
    pixels,
    'fragments',
    'Measured',
    `covered pixels of the lit body's hdr readback, ${inputs.adapter}`,
  );
  out.put(
    'derived.covered-fragments',
    disc,
    'fragments',
    'Derived',
    `pi r^2 (W / 2)(H / 2): the body of the manifest's radius ${g.bodyRadius} seen by the plate camera's [-1, 1]^2 view at ${hdr!.width} x ${hdr!.height}`,
  );
  out.put(
    keys[0]!,
    Math.abs(pixels - disc) / disc,
    'ratio',
    'Measured',
    `|covered fragments ${pixels} - Derived disc area ${disc.toFixed(1)}| / disc area, ${inputs.adapter}`,
  );
  out.put(
    keys[1]!,
    pixels ? fragments / pixels : NaN,
    'fragments per pixel',
    'Measured',
    `fragments rasterized (the fragment-count view: the body's geometry with its material's culling, no depth test, +1 per fragment) per covered pixel, ${inputs.adapter}`,
  );
  out.put(
    keys[2]!,
    most,
    'fragments',
    'Measured',
    `the most fragments rasterized on one pixel of the fragment-count view, ${inputs.adapter}`,
  );
}

/** The grading post pass samples the scene colour and its curve, one tap each. */
const POST_SAMPLES = 2;

/**
 * The grading post pass's own ledger, counted in its own pipeline's fragment WGSL: its sample
 * operations against the Derived 2 and its sampled-texture bindings against the stage limit; and
 * the post pass's textures found among the material pipeline's bindings (sibling ownership: a post
 * pass spends from its own pipeline layout, never the material's).
 */
function postPassLedger(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-ledger' || g.grading === 'none') return;
  const inMaterial = fact(inputs, 'built.wgsl.fragment-post-textures');
  const key = 'materials.post.textures-in-material-pipeline';
  if (inMaterial === undefined) out.missing(key, 'the page did not count the material pipeline (no render happened)');
  else
    out.put(
      key,
      inMaterial,
      'bindings',
      'Measured',
      `bindings of the grading pass's curve texture in the material pipeline's layout, read from its render object after a real render, ${inputs.adapter}`,
    );
  if (g.grading !== 'post-pass') return;
  const keys = ['materials.post.sample-ledger-mismatch', 'materials.post.sampled-textures-headroom'];
  const ops = fact(inputs, 'built.wgsl.post-sample-ops');
  const bound = fact(inputs, 'built.wgsl.post-sampled-textures');
  const limit = fact(inputs, BUILT_FACTS.limitMaxSampledTexturesPerShaderStage);
  if (ops === undefined || bound === undefined || limit === undefined)
    return keys.forEach((k) => out.missing(k, 'the page did not count the post pass WGSL or report the device limit'));
  out.put(
    keys[0]!,
    ops - POST_SAMPLES,
    'sample operations',
    'Measured',
    `the grading pass's sample operations on the scene colour and its curve in its own fragment WGSL (${ops}) minus the Derived ${POST_SAMPLES} (one tap each), ${inputs.adapter}`,
  );
  out.put(
    keys[1]!,
    limit - bound,
    'bindings',
    'Measured',
    `device.limits maxSampledTexturesPerShaderStage ${limit} minus the ${bound} sampled textures of the grading pass's own fragment WGSL, ${inputs.adapter}`,
  );
}
