import { maskedMeanRgb, rectMask } from '../../server/image/material-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { attachmentMetrics, fact, views } from '../shared/material-common.js';
import { srgbDecode, transformCount } from '../shared/material-formulas.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { MATERIAL_COLOR_FACTS } from './facts.js';

/** Mean RGB of the inner half of cell i of `cells` (the page lays cells out left to right, middle 80% high). */
function cellMean(t: DecodedTarget, i: number, cells: number): [number, number, number] {
  return maskedMeanRgb(t, rectMask(t.width, t.height, (i + 0.25) / cells, (i + 0.75) / cells, 0.3, 0.7));
}

/** Transforms needed to reach the observed cells from the authored linear patches: must agree across patches. */
function countTransforms(patches: number[], target: DecodedTarget, cells: number): { n: number | null; detail: string } {
  const votes = patches
    .map((linear, i) => ({ linear, observed: cellMean(target, i, cells)[1], i }))
    // Patches at 0, 1 or in HDR cannot tell encodings apart (or are not display values).
    .filter((p) => p.linear > 0.005 && p.linear < 0.95)
    .map((p) => ({ ...p, ...transformCount(p.linear, p.observed) }))
    .filter((p) => p.margin > 0.01);
  if (votes.length === 0) return { n: null, detail: 'no authored patch in (0.005, 0.95) separates 0..3 encodings' };
  const counts = new Set(votes.map((v) => v.n));
  const detail = votes.map((v) => `${v.linear} -> ${v.observed.toFixed(4)}: ${v.n}`).join('; ');
  return counts.size === 1 ? { n: votes[0]!.n, detail } : { n: null, detail: `patches disagree (${detail})` };
}

/**
 * Colour ownership: a NoColorSpace data texture reads back unchanged, an sRGB colour texture reads
 * back decoded, the linear (no-post) frame has no encoding, the output frame exactly one, and HDR
 * patches survive the scene pass unclipped.
 */
export function materialColorMetrics(inputs: MetricInputs, out: MetricSet): void {
  const patches: number[] = [];
  for (let i = 0; fact(inputs, `built.patch-${i}-linear`) !== undefined; i++) patches.push(fact(inputs, `built.patch-${i}-linear`)!);
  const cells = patches.length + 2;
  const v = views(inputs, ['output', 'no-post']);
  const keys = [
    'materials.output-transforms',
    'materials.no-post-transforms',
    'materials.data-texture-error',
    'materials.color-texture-error',
    'materials.hdr-patch-relative-error',
  ];
  if (typeof v === 'string' || patches.length === 0) {
    keys.forEach((k) => out.missing(k, typeof v === 'string' ? v : 'the page reported no patches'));
    attachmentMetrics(inputs, out);
    return;
  }
  const [output, noPost] = v as [DecodedTarget, DecodedTarget];
  for (const [key, target, what] of [
    [keys[0]!, output, 'output (RenderPipeline with outputColorTransform)'],
    [keys[1]!, noPost, 'no-post (linear HDR, outputColorTransform off)'],
  ] as const) {
    const c = countTransforms(patches, target, cells);
    if (c.n === null) out.missing(key, c.detail);
    else
      out.put(
        key,
        c.n,
        'sRGB encodings',
        'Measured',
        `encodings n in 0..3 with encode^n(authored linear) closest to the ${what} readback of each patch (${c.detail}), ${inputs.adapter}`,
      );
  }

  const byte = (k: string) => fact(inputs, k);
  const dataByte = byte(MATERIAL_COLOR_FACTS.dataTextureByte);
  const colourByte = byte(MATERIAL_COLOR_FACTS.colorTextureByte);
  const texError = (key: string, cell: number, expected: number | undefined, what: string) => {
    if (expected === undefined) return out.missing(key, 'the page did not report the texture byte');
    const m = cellMean(noPost, cell, cells);
    out.put(
      key,
      Math.max(...m.map((x) => Math.abs(x - expected))),
      'linear value',
      'Measured',
      `max over RGB of |no-post readback - ${expected.toFixed(5)}| for ${what}, ${inputs.adapter}`,
    );
  };
  texError(
    keys[2]!,
    patches.length,
    dataByte === undefined ? undefined : dataByte / 255,
    `a NoColorSpace data texture of byte ${dataByte} (expected byte/255)`,
  );
  texError(
    keys[3]!,
    patches.length + 1,
    colourByte === undefined ? undefined : srgbDecode(colourByte / 255),
    `an sRGB colour texture of byte ${colourByte} (expected the sRGB EOTF of byte/255)`,
  );

  const hdr = patches.map((linear, i) => ({ linear, i })).filter((p) => p.linear > 1);
  if (hdr.length === 0) out.missing(keys[4]!, 'no authored patch above 1');
  else {
    const errors = hdr.map((p) => Math.abs(cellMean(noPost, p.i, cells)[1] - p.linear) / p.linear);
    out.put(
      keys[4]!,
      Math.max(...errors),
      'relative',
      'Measured',
      `max |no-post readback - authored| / authored over HDR patches ${hdr.map((p) => p.linear).join(', ')}: values above 1 kept until output, ${inputs.adapter}`,
    );
  }
  attachmentMetrics(inputs, out);
}
