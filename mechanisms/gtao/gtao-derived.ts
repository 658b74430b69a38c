import { devicePixelSize } from '../../schemas/manifest.js';
import { extraHalfFloatMrtBytes, gtaoTapsPerPixel, textureBytes } from '../shared/formulas.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { GTAO_FACTS } from './facts.js';
import { AO_TIERS, tierViolations } from './tiers.js';

const SEED = 'ambient-contact-shading seed';

/**
 * Derived quantities checked against what the page built: taps from the GTAONode's samples
 * uniform, AO-target and normal-attachment bytes from the render targets that exist, the tier's
 * authored values, and the structural mistakes (inline denoise, rotation without TRAA).
 */
export function gtaoDerivedMetrics(inputs: MetricInputs, out: MetricSet): void {
  const facts = primaryFacts(inputs);
  const arm = inputs.build.arms.find((a) => a.name === inputs.primary);
  const samples = facts[GTAO_FACTS.gtaoSamples];
  if (samples === undefined) out.missing('derived.gtao-taps-per-pixel', `arm ${inputs.primary} built no GTAONode`);
  else
    out.put(
      'derived.gtao-taps-per-pixel',
      gtaoTapsPerPixel(samples),
      'depth taps / AO pixel',
      'Derived',
      `2 * D * S, D = samples < 30 ? 3 : 5, S = floor((samples + D - 1) / D), with the built GTAONode's samples uniform ${samples}`,
    );

  const defaultScale = facts[GTAO_FACTS.gtaoDefaultResolutionScale];
  if (defaultScale !== undefined)
    out.put(
      'derived.gtao-default-resolution-scale',
      defaultScale,
      'scale',
      'Derived',
      `GTAONode.resolutionScale of the node ao() constructed in arm ${inputs.primary}, read before the graph assigned its own (${facts[GTAO_FACTS.gtaoResolutionScale]})`,
    );

  const { width: W, height: H } = devicePixelSize(inputs.manifest);
  const attachment = (pass: string, name?: string) =>
    arm?.passes.find((p) => p.name === pass)?.attachments.find((a) => name === undefined || a.name === name);

  // AO target: scale^2 * W * H bytes for R8, against the GTAONode target that exists.
  const scale = facts[GTAO_FACTS.gtaoResolutionScale];
  const aoTarget = attachment('gtao');
  if (scale === undefined || !aoTarget) out.missing('derived.gtao-target-bytes-ratio', `arm ${inputs.primary} has no GTAO target`);
  else {
    const formula = scale * scale * W * H;
    const built = textureBytes(aoTarget.width, aoTarget.height, aoTarget.format, aoTarget.type);
    out.put(
      'derived.gtao-target-bytes',
      formula,
      'bytes',
      'Derived',
      `${SEED}: scale^2 * width * height bytes for R8 = ${scale}^2 * ${W} * ${H}`,
    );
    out.put(
      'built.gtao-target-bytes',
      built,
      'bytes',
      'Derived',
      `bytesPerTexel(${aoTarget.format}, ${aoTarget.type}) * ${aoTarget.width} * ${aoTarget.height} of the GTAONode target ${aoTarget.name} as built, arm ${inputs.primary}`,
    );
    out.put(
      'derived.gtao-target-bytes-ratio',
      built / formula,
      'ratio',
      'Derived',
      `built GTAO target bytes ${built} / seed formula ${formula} (three rounds each side of scale * size)`,
    );
  }

  // Each extra half-float MRT attachment: 8 * W * H, against the prepass normal attachment that exists.
  const normal = attachment('ao-prepass', 'normal');
  if (!normal) out.missing('derived.normal-mrt-bytes-ratio', `arm ${inputs.primary} built no normal MRT attachment`);
  else {
    const formula = extraHalfFloatMrtBytes(W, H);
    const built = textureBytes(normal.width, normal.height, normal.format, normal.type);
    out.put(
      'derived.normal-mrt-bytes',
      formula,
      'bytes',
      'Derived',
      `${SEED}: each extra half-float MRT attachment is 8 * width * height = 8 * ${W} * ${H}`,
    );
    out.put(
      'built.normal-mrt-bytes',
      built,
      'bytes',
      'Derived',
      `bytesPerTexel(${normal.format}, ${normal.type}) * ${normal.width} * ${normal.height} of the prepass normal attachment as built, arm ${inputs.primary}`,
    );
    out.put(
      'derived.normal-mrt-bytes-ratio',
      built / formula,
      'ratio',
      'Derived',
      `built normal attachment bytes ${built} / seed formula ${formula}`,
    );
  }

  if (!arm) return;
  const nodes = arm.nodeCounts;
  const count = (k: string) => nodes[k] ?? 0;
  out.put(
    'graph.inline-denoise-nodes',
    count('InlineDenoiseNode'),
    'nodes',
    'Measured',
    `DenoiseNode instances reachable from arm ${arm.name}'s output graph without an RTTNode between (${count('DenoiseNode')} DenoiseNode, ${count('RTTNode')} RTTNode in all): inline, their 17 taps run per shaded fragment`,
  );
  const rotating = facts[GTAO_FACTS.gtaoTemporalFiltering] === 1;
  out.put(
    'ao.temporal-rotation-without-traa',
    rotating && count('TRAANode') === 0 ? 1 : 0,
    'graphs',
    'Measured',
    `built GTAONode.useTemporalFiltering = ${rotating} with ${count('TRAANode')} TRAANode in arm ${arm.name}'s output graph (1 = rotating the pattern with no TRAA resolve)`,
  );
  const transparent = facts[GTAO_FACTS.transparentMaterials];
  if (transparent !== undefined) {
    out.put(
      'ao.transparent-materials-outside-context',
      transparent,
      'materials',
      'Derived',
      `materials with transparent = true in arm ${arm.name}'s scene: r185 builtinAOContext() returns their own AO unchanged (ContextNode.js), so screen AO does not reach them`,
    );
  }

  const tier = inputs.manifest.graph.kind === 'gtao' ? inputs.manifest.graph.tier : 'none';
  if (tier !== 'none') {
    if (samples === undefined || scale === undefined)
      out.missing('tier.violations', `arm ${arm.name} built no GTAONode to compare with tier ${tier}`);
    else {
      const v = tierViolations(tier, {
        samples,
        resolutionScale: scale,
        normalFromMrt: facts[GTAO_FACTS.gtaoNormalFromMrt] === 1,
        denoiseNodes: count('DenoiseNode'),
        inlineDenoiseNodes: count('InlineDenoiseNode'),
        temporalFiltering: rotating,
        traaNodes: count('TRAANode'),
      });
      out.put(
        'tier.violations',
        v.length,
        'constraints',
        'Derived',
        `built arm ${arm.name} against the ${SEED}'s Authored ${tier} tier (${AO_TIERS[tier].seedText}): ${v.length ? v.join('; ') : 'conforms'}`,
      );
    }
  }
}
