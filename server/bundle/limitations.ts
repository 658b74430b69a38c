import type { AdapterClass, RuntimeKind } from '../../schemas/bundle-files.js';
import type { Limitation } from '../../schemas/evidence-manifest.js';
import type { WorkerRequirement } from '../../schemas/manifest.js';
import type { Measurement, TimingAnalysis } from '../measurement.js';

/** What this run could not establish, stated in the bundle rather than hidden. */
export function limitationsOf(
  m: Measurement,
  adapterClass: AdapterClass,
  timing: TimingAnalysis,
  runtime: RuntimeKind,
  requires?: WorkerRequirement,
): Limitation[] {
  const out: Limitation[] = [
    {
      id: 'software-adapter-timings',
      status: adapterClass === 'hardware' ? 'NOT_APPLICABLE' : 'ACTIVE',
      statement:
        adapterClass === 'hardware'
          ? 'Timings come from a hardware adapter.'
          : `The adapter is ${adapterClass} (${m.info.adapter.architecture || m.info.adapter.vendor}): GPU timestamps measure CPU emulation. Timings are Measured and shown; every timing gate is INSUFFICIENT_EVIDENCE and performance is not claimed.`,
      affectedClaims: ['performanceCompliance', 'gpuAttribution'],
    },
    {
      id: 'timestamp-query',
      status: m.info.timestampQuerySupported ? 'NOT_APPLICABLE' : 'ACTIVE',
      statement: m.info.timestampQuerySupported
        ? 'timestamp-query is supported.'
        : 'The device has no timestamp-query feature: no GPU time was measured.',
      affectedClaims: ['gpuAttribution', 'performanceCompliance'],
    },
  ];
  // The service routes a manifest only to workers that meet its `requires`; the CLI runs what it is given on the local adapter.
  if (requires?.adapterClass && requires.adapterClass !== adapterClass) {
    out.push({
      id: 'requirement-not-met',
      status: 'ACTIVE',
      statement: `The manifest requires a ${requires.adapterClass} adapter and ran on a ${adapterClass} one (a local run runs every manifest it is given): what needs that adapter is INSUFFICIENT_EVIDENCE here.`,
      affectedClaims: ['gpuAttribution', 'performanceCompliance'],
    });
  }
  if (timing.missingTimestamps > 0) {
    out.push({
      id: 'missing-timestamps',
      status: 'ACTIVE',
      statement: `${timing.missingTimestamps} sampled frames produced no fresh timestamp and were left out, not filled in.`,
      affectedClaims: ['gpuAttribution', 'performanceCompliance'],
    });
  }
  if (m.stop.reason !== 'precision-reached') {
    out.push({
      id: 'target-precision-not-reached',
      status: 'ACTIVE',
      statement: `Sampling stopped at the ${m.stop.reason} before the target CI half-width was reached.`,
      affectedClaims: ['gpuAttribution', 'performanceCompliance'],
    });
  }
  if (runtime === 'dawn-node') {
    out.push({
      id: 'dawn-node-runtime',
      status: 'ACTIVE',
      statement:
        "The page ran in Node on Dawn's own binding (dawn.node), not in a browser: the same graph code, readbacks, timestamps and generated WGSL, on that package's Dawn build rather than Chromium's. No browser sandbox, page CSP or request interception applied (the page's only reachable origin was the driver's readback ingest), and browser overhead is not in any wall time.",
      affectedClaims: [],
    });
  }
  return out;
}
