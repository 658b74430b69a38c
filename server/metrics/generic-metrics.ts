import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';
import type { MetricInputs, MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { normalPath } from '../../schemas/workload-files.js';
import { lumaOf } from '../image/bands.js';
import { boxDownsample } from '../image/downsample.js';
import { rmse, ssim } from '../image/error-metrics.js';
import { hdrFlip, ldrFlip } from '../image/flip.js';
import type { FloatImage } from '../image/image.js';
import { decodePngLinear } from '../image/png-decode.js';
import { halfOverflowOf, nonFiniteOf, type ScanResult } from '../image/readback.js';
import { type ViewChannel, type ViewRegion, type ViewStatistic, viewStatistic } from '../image/view-statistics.js';
import { bloomLegibility } from './bloom-legibility.js';

/**
 * Metrics any graph can be gated on without mechanism code of its own, computed only for the keys
 * a manifest's gates and configuration checks name:
 *
 * - `view.<arm>.<view>[.<region>].<channel>.<stat>`: channel r, g, b, a or luminance; stat mean,
 *   min, max or p<0-100>; region `mask-<view>` (the arm's mask view, red > 0.5) or `rect-<x>-<y>-<w>-<h>` in pixels.
 * - `view.<arm>.<view>.non-finite` and `view.<arm>.<view>.half-overflow`: counts of values.
 * - `compare.<arm>.<view>.<reference-arm>.<rmse|ssim|flip-ldr|flip-hdr>`: against another arm's same
 *   view, box-filtered down in linear light when the reference was rendered at an integer multiple.
 * - `golden.<name>.<rmse|ssim|flip-ldr|flip-hdr>`: against the manifest's golden image `<name>`.
 * - `facts.<arm>.<key>`: a value the page read from the arm's built objects (a module's own facts,
 *   and the counts read from its generated WGSL: `wgsl.sample-ops`, `wgsl.derivative-ops`, ...).
 * - `legibility.<arm>.<raw>.<bloomed>.<base>.<structure|peak-ratio>`: an effect without and with its
 *   bloom against the view without the effect (bloom-legibility.ts).
 */

export interface GenericInputs extends MetricInputs {
  scans: Map<string, ScanResult>;
  /** The metric keys gates and configuration checks name. */
  requested: string[];
}

const PREFIXES = ['view', 'compare', 'golden', 'facts', 'legibility'] as const;
const COMPARISONS = {
  rmse: { unit: 'linear RGB', describe: 'RMSE in linear light', of: (test: FloatImage, ref: FloatImage) => rmse(test, ref).value },
  ssim: {
    unit: 'SSIM',
    describe: 'mean SSIM (Wang et al. 2004) of display luma',
    of: (test: FloatImage, ref: FloatImage) => ssim(test, ref).value,
  },
  'flip-ldr': {
    unit: 'FLIP',
    describe: 'mean LDR-FLIP (Andersson et al. 2020)',
    of: (test: FloatImage, ref: FloatImage) => ldrFlip(ref, test).meanFlip,
  },
  'flip-hdr': {
    unit: 'FLIP',
    describe: 'mean HDR-FLIP (Andersson et al. 2021)',
    of: (test: FloatImage, ref: FloatImage) => hdrFlip(ref, test).meanFlip,
  },
} as const;
type Comparison = keyof typeof COMPARISONS;
const isComparison = (s: string | undefined): s is Comparison => s !== undefined && s in COMPARISONS;

export function isGenericMetric(key: string): boolean {
  return (PREFIXES as readonly string[]).includes(key.split('.')[0]!);
}

/** A generic metric key split into what it reads, or why it is not one this module computes. */
type GenericKey =
  | { prefix: 'facts'; arm: string; fact: string }
  | { prefix: 'view'; arm: string; view: string; what: string[] }
  | { prefix: 'compare'; arm: string; view: string; referenceArm: string; metric: Comparison }
  | { prefix: 'legibility'; arm: string; views: [string, string, string]; measure: 'structure' | 'peak-ratio' }
  | { prefix: 'golden'; name: string; metric: Comparison };

function parseGenericKey(key: string): GenericKey | string {
  const [prefix, ...rest] = key.split('.');
  switch (prefix) {
    case 'facts': {
      const [arm, ...fact] = rest;
      return { prefix, arm: arm ?? '', fact: fact.join('.') };
    }
    case 'view': {
      const [arm, view, ...what] = rest;
      return { prefix, arm: arm ?? '', view: view ?? '', what };
    }
    case 'compare': {
      const [arm, view, referenceArm, metric] = rest;
      if (rest.length !== 4 || !isComparison(metric))
        return `${key}: expected compare.<arm>.<view>.<reference-arm>.<${Object.keys(COMPARISONS).join('|')}>`;
      return { prefix, arm: arm!, view: view!, referenceArm: referenceArm!, metric };
    }
    case 'legibility': {
      const [arm, raw, bloomed, base, measure] = rest;
      if (rest.length !== 5 || (measure !== 'structure' && measure !== 'peak-ratio'))
        return `${key}: expected legibility.<arm>.<raw>.<bloomed>.<base>.<structure|peak-ratio>`;
      return { prefix, arm: arm!, views: [raw!, bloomed!, base!], measure };
    }
    case 'golden': {
      const [name, metric] = rest;
      if (rest.length !== 2 || !isComparison(metric)) return `${key}: expected golden.<name>.<${Object.keys(COMPARISONS).join('|')}>`;
      return { prefix, name: name!, metric };
    }
  }
  return `unknown metric ${key}`;
}

/**
 * The arms whose views the manifest's generic metrics read by name (`view.<arm>`, `compare.<arm>`
 * and its reference arm, `legibility.<arm>`, a golden image's arm): the run reads back every view
 * of these arms, whatever their role.
 */
export function armsReadByName(manifest: WorkloadManifest): Set<string> {
  const arms = new Set<string>();
  for (const { metric } of [...manifest.gates, ...(manifest.configuration ?? [])]) {
    const k = parseGenericKey(metric);
    if (typeof k === 'string') continue;
    if (k.prefix === 'view' || k.prefix === 'legibility') arms.add(k.arm);
    if (k.prefix === 'compare') arms.add(k.arm).add(k.referenceArm);
    if (k.prefix === 'golden') {
      const golden = manifest.goldens?.[k.name];
      if (golden) arms.add(golden.arm);
    }
  }
  return arms;
}

export function genericMetrics(inputs: GenericInputs, out: MetricSet): void {
  for (const key of new Set(inputs.requested.filter(isGenericMetric))) {
    try {
      const problem = genericMetric(key, inputs, out);
      if (problem) out.missing(key, problem);
    } catch (err) {
      out.missing(key, `${key}: ${(err as Error).message}`);
    }
  }
}

/** Put the metric, or return why it cannot be computed. */
function genericMetric(key: string, inputs: GenericInputs, out: MetricSet): string | undefined {
  const k = parseGenericKey(key);
  if (typeof k === 'string') return k;
  const view = (arm: string, name: string) => inputs.targets.get(`${arm}.${name}`);
  const noView = (arm: string, name: string) =>
    `no readback ${arm}.${name}: the arm's views are ${
      [...inputs.targets.values()]
        .filter((t) => t.arm === arm)
        .map((t) => t.name)
        .join(', ') || 'none'
    }`;
  switch (k.prefix) {
    case 'facts': {
      const { arm, fact } = k;
      const facts = inputs.build.arms.find((a) => a.name === arm)?.facts;
      if (!facts) return `no arm ${arm} was built`;
      const value = facts[fact];
      if (value === undefined) return `arm ${arm} reported no fact ${fact}`;
      out.put(key, value, 'value', 'Measured', `fact ${fact} the page read from arm ${arm}'s built objects, ${inputs.adapter}`);
      return;
    }
    case 'view': {
      const { arm, what } = k;
      const t = arm && k.view ? view(arm, k.view) : undefined;
      if (!t) return noView(arm, k.view);
      if (what.length === 1 && (what[0] === 'non-finite' || what[0] === 'half-overflow')) {
        const s = inputs.scans.get(t.name)!;
        const value = what[0] === 'non-finite' ? nonFiniteOf(s) : halfOverflowOf(s);
        out.put(
          key,
          value,
          'values',
          'Measured',
          `${what[0] === 'non-finite' ? 'NaN and Inf values' : 'values beyond half-float range (Inf in float16, |x| > 65504 in float32)'} in readback ${t.name}, ${inputs.adapter}`,
        );
        return;
      }
      if (what.length !== 2 && what.length !== 3) return `${key}: expected view.<arm>.<view>[.<region>].<channel>.<stat>`;
      const region = what.length === 3 ? regionOf(what[0]!, (mask) => view(arm, mask)) : ({ kind: 'image' } as const);
      if (typeof region === 'string') return region;
      const channel = what.at(-2) as ViewChannel;
      if (!['r', 'g', 'b', 'a', 'luminance'].includes(channel)) return `unknown channel ${channel} (r, g, b, a or luminance)`;
      const statistic = statisticOf(what.at(-1)!);
      if (statistic === undefined) return `unknown statistic ${what.at(-1)} (mean, min, max or p<0-100>)`;
      const r = viewStatistic(t, channel, statistic, region);
      const where =
        region.kind === 'image'
          ? 'the whole view'
          : region.kind === 'mask'
            ? `mask ${what[0]!.slice(5)}`
            : `rectangle ${what[0]!.slice(5)}`;
      out.put(
        key,
        r.value,
        'linear',
        'Measured',
        `${what.at(-1)} of ${channel} of readback ${t.name} over ${where} (${r.pixels} pixels, ${r.excludedNonFinite} non-finite left out), ${inputs.adapter}`,
      );
      return;
    }
    case 'compare': {
      const { arm, referenceArm, metric } = k;
      const test = view(arm, k.view);
      const ref = view(referenceArm, k.view);
      if (!test) return noView(arm, k.view);
      if (!ref) return noView(referenceArm, k.view);
      const reference = toSizeOf(ref, test);
      if (typeof reference === 'string') return reference;
      const how = COMPARISONS[metric];
      const scale = ref.width === test.width ? '' : ` (rendered at ${ref.width / test.width}x and box-filtered in linear light)`;
      out.put(
        key,
        how.of(test, reference),
        how.unit,
        'Measured',
        `${how.describe} of ${test.name} against ${ref.name}${scale}, ${inputs.adapter}`,
      );
      return;
    }
    case 'legibility': {
      const { arm, views, measure } = k;
      const missing = views.find((n) => !view(arm, n));
      if (missing) return noView(arm, missing);
      const [raw, bloomed, base] = views.map((n) => view(arm, n)!);
      const l = bloomLegibility(lumaOf(raw!), lumaOf(bloomed!), lumaOf(base!), raw!.width);
      const effect = `the effect read as log contrast ln(L / L(${base!.name})) per pixel`;
      if (measure === 'structure')
        out.put(
          key,
          l.structure,
          'correlation',
          'Measured',
          `SSIM structure term (Wang et al. 2004) of ${raw!.name} against ${bloomed!.name} over 7 x 7 windows every 3 px, weighted by the bloomed window's variance; ${effect}, ${inputs.adapter}`,
        );
      else
        out.put(
          key,
          l.peakRatio,
          'ratio',
          'Measured',
          `peak log contrast of ${raw!.name} / peak log contrast of ${bloomed!.name}; ${effect}, ${inputs.adapter}`,
        );
      return;
    }
    case 'golden': {
      const { name, metric } = k;
      const golden = inputs.manifest.goldens?.[name];
      if (!golden) return `the manifest declares no golden image ${name}`;
      if (!('file' in golden))
        return `no baseline image of ${inputs.manifest.id} was taken: the server had no approved baseline when the job was submitted, or run had no --baseline`;
      const test = view(golden.arm, golden.view);
      if (!test) return noView(golden.arm, golden.view);
      const image = goldenImage(inputs.manifest, golden.file, test);
      if (typeof image === 'string') return image;
      const how = COMPARISONS[metric];
      out.put(
        key,
        how.of(test, image),
        how.unit,
        'Measured',
        `${how.describe} of ${test.name} against the golden image ${golden.file}, ${inputs.adapter}`,
      );
      return;
    }
  }
}

function statisticOf(s: string): ViewStatistic | undefined {
  if (s === 'mean' || s === 'min' || s === 'max') return s;
  const p = /^p(\d{1,3})$/.exec(s);
  return p && Number(p[1]) <= 100 ? { quantile: Number(p[1]) / 100 } : undefined;
}

function regionOf(s: string, maskView: (name: string) => DecodedTarget | undefined): ViewRegion | string {
  if (s.startsWith('mask-')) {
    const mask = maskView(s.slice(5));
    return mask ? { kind: 'mask', mask } : `no mask view ${s.slice(5)}`;
  }
  const rect = /^rect-(\d+)-(\d+)-(\d+)-(\d+)$/.exec(s);
  if (rect) return { kind: 'rect', x: Number(rect[1]), y: Number(rect[2]), width: Number(rect[3]), height: Number(rect[4]) };
  return `unknown region ${s} (mask-<view> or rect-<x>-<y>-<w>-<h>)`;
}

/** The reference at the test's size: as is, or box-filtered down from an integer multiple. */
function toSizeOf(ref: FloatImage, test: FloatImage): FloatImage | string {
  if (ref.width === test.width && ref.height === test.height) return ref;
  const k = ref.width / test.width;
  if (Number.isInteger(k) && ref.height === test.height * k) return boxDownsample(ref, k);
  return `the reference is ${ref.width}x${ref.height}, the view ${test.width}x${test.height}: neither the same size nor an integer multiple`;
}

function goldenImage(manifest: WorkloadManifest, file: string, test: FloatImage): FloatImage | string {
  const entry = Object.entries(manifest.files ?? {}).find(([p]) => normalPath(p) === normalPath(file));
  if (!entry) return `the golden image ${file} did not travel with the workload`;
  const bytes = Buffer.from(entry[1], 'base64');
  let image: FloatImage;
  if (file.endsWith('.png')) image = decodePngLinear(bytes);
  else {
    const expected = test.width * test.height * 4 * 4;
    if (bytes.byteLength !== expected)
      return `${file} holds ${bytes.byteLength} bytes; a ${test.width}x${test.height} RGBA float32 image needs ${expected}`;
    // Little-endian, as every host the service runs on stores float32.
    image = {
      width: test.width,
      height: test.height,
      channels: 4,
      data: new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength)),
    };
  }
  if (image.width !== test.width || image.height !== test.height)
    return `the golden image ${file} is ${image.width}x${image.height}, the view ${test.width}x${test.height}`;
  return image;
}
