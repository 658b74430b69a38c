import type { BundleSummary } from '../../schemas/api.js';
import type { FrameTrace, GatesFile, PerformanceEnvelope, Producer, RendererInfo, SweepResults } from '../../schemas/bundle-files.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import type { LabelledNumber } from '../../schemas/labelled.js';
import { histogramSvg } from './histogram-svg.js';
import { html, page, verdictBadge } from './html.js';
import { type PageLinks, SERVICE_LINKS } from './links.js';

export interface BundleView {
  summary: BundleSummary;
  envelope: EvidenceManifest;
  gates: GatesFile;
  performance: PerformanceEnvelope;
  sweep: SweepResults | null;
  integrity: { ok: boolean; problems: string[] };
  /** The workload's approved baseline, when there is one. */
  baseline: BundleSummary | undefined;
  renderer: RendererInfo;
  trace: FrameTrace;
  /** Which worker measured it, in which lane, and why its arms stayed on that worker. */
  producer: Producer;
}

const fmt = (n: LabelledNumber | undefined) => (n ? `${Number(n.value.toPrecision(5))} ${n.unit}` : '—');

/** One bundle: its gates table, images and timing summary. */
export function bundlePage(v: BundleView, links: PageLinks = SERVICE_LINKS): string {
  const gateRows = v.gates.gates.map(
    (g) => html`<tr>
      <td>${g.id}<br><small>${g.claim}</small></td><td><code>${g.metric}</code></td>
      <td>${g.value ? fmt(g.value) : '—'}${g.value?.ci ? html`<br><small>CI [${fmt(g.value.ci.low)}, ${fmt(g.value.ci.high)}]</small>` : ''}</td>
      <td>${g.value?.label ?? '—'}</td>
      <td>${g.comparison} ${fmt(g.threshold)}${g.tolerance ? html` ± ${g.tolerance.value}` : ''}<br><small>${g.threshold.label}: ${g.threshold.source}</small></td>
      <td>${verdictBadge(g.verdict)}<br><small>${g.reason}</small></td>
    </tr>`,
  );
  // Images grouped by arm (the part of the file name before the view), each group a toggle.
  const byArm = new Map<string, typeof v.envelope.images>();
  for (const img of v.envelope.images.filter((i) => i.role !== 'sweep.pareto')) {
    const arm = img.path.replace(/^images\//, '').split('.')[0]!;
    byArm.set(arm, [...(byArm.get(arm) ?? []), img]);
  }
  const images = [...byArm].map(
    ([arm, imgs], i) =>
      html`<details ${i === 0 ? 'open' : ''}><summary>${arm} <small>(${imgs.length} view(s): ${[...new Set(imgs.map((x) => x.role.split('.')[0]))].join(', ')})</small></summary><div class="images">${imgs.map(
        (img) =>
          html`<figure><img src="${links.file(v.summary.id, img.path)}" alt="${img.role} readback preview"><figcaption>${img.path.replace(/^images\/|\.png$/g, '')} <small>(${img.role})</small></figcaption></figure>`,
      )}</div></details>`,
  );
  const configRows = v.gates.configuration.map(
    (c) =>
      html`<tr><td>${c.id}</td><td><code>${c.metric}</code></td><td>${c.value ? fmt(c.value) : '—'}</td><td>${c.comparison} ${fmt(c.threshold)}</td><td>${verdictBadge(c.verdict)}</td></tr>`,
  );
  const extremeRows = v.gates.gates
    .filter((g) => g.id.startsWith('extreme-'))
    .map(
      (g) =>
        html`<tr><td>${g.id.replace(/^extreme-/, '').replace(/-(finite|no-overflow)$/, '')}</td><td><code>${g.metric}</code></td><td>${g.value ? fmt(g.value) : '—'}</td><td>${verdictBadge(g.verdict)}</td></tr>`,
    );
  const frames = new Map<string, number[]>();
  for (const s of v.trace.samples) if (s.gpuMs) frames.set(s.arm, [...(frames.get(s.arm) ?? []), s.gpuMs.value]);
  const r = v.renderer;
  const envRows: [string, string][] = [
    ['Browser', `${r.browser.version} (${r.browser.userAgent})`],
    ['Chromium flags', r.browser.flags.join(' ')],
    [
      'Adapter',
      `${r.adapter.vendor} ${r.adapter.architecture} ${r.adapter.device}: ${r.adapter.description}${r.adapter.isFallbackAdapter ? ' (fallback adapter)' : ''}; class ${r.adapterClass}`,
    ],
    [
      'three',
      `${r.threeRevision}, WebGPU backend ${r.isWebGPUBackend}, timestamp queries ${r.timestampQuerySupported}, reversed depth ${r.reversedDepthBuffer}`,
    ],
    [
      'Limits',
      ['maxTextureDimension2D', 'maxColorAttachmentBytesPerSample', 'maxStorageTexturesPerShaderStage', 'maxComputeWorkgroupSizeX']
        .map((k) => `${k} ${r.limits[k]?.value ?? '—'}`)
        .join(', '),
    ],
    ['Features', r.features.join(', ') || 'none'],
    ['Measured by', `worker ${v.producer.workerId} on ${v.producer.host}, lane ${v.producer.lane}; ${v.producer.placement}`],
  ];
  const p = v.performance;
  const timingRows = p.arms.map(
    (a) =>
      html`<tr><td>${a.name}</td><td>${a.samples.value}</td><td>${fmt(a.stats?.p50)}</td><td>${fmt(a.stats?.p95)}</td><td>${a.stats?.cv ? a.stats.cv.value.toFixed(3) : '—'}</td></tr>`,
  );
  const statRows = p.statistics.map(
    (
      st,
    ) => html`<tr><td><code>${st.metric}</code></td><td>${st.baseline ? html`${st.candidate} − ${st.baseline}` : st.candidate}</td><td>${fmt(st.estimate)}</td>
      <td>${st.estimate?.ci ? html`[${fmt(st.estimate.ci.low)}, ${fmt(st.estimate.ci.high)}]` : '—'}</td><td>${st.stop} (${st.framesPerArm.value} frames/arm)</td></tr>`,
  );
  const b = v.baseline;
  const history = links.workload(v.summary.workloadId);
  const archive = links.archive(v.summary.id);
  const toBaseline = b && b.id !== v.summary.id ? links.compare(b.id, v.summary.id) : undefined;
  const body = html`<p><a href="${links.home}">← all workloads</a>${history ? html` · <a href="${history}">${v.summary.workloadId} history</a>` : ''}${archive ? html` · <a href="${archive}" download>Download bundle (.tar.gz)</a>` : ''}${
    toBaseline
      ? html` · <a href="${toBaseline}">Difference to baseline</a>`
      : b && b.id === v.summary.id
        ? ' · this run is the baseline'
        : ''
  }</p>
  <h1>${v.summary.workloadId}</h1><p>${v.summary.title}</p>
  <p>Bundle <code>${v.summary.id}</code>, ${v.summary.adapterClass} adapter (${v.summary.adapter})${v.summary.workerId ? html`, measured by worker <code>${v.summary.workerId}</code>` : ''}.
     Integrity: ${v.integrity.ok ? 'verified' : html`<strong>CORRUPT</strong> ${v.integrity.problems.join('; ')}`}</p>
  <h2>Claims</h2><ul>${Object.entries(v.envelope.claimVerdicts).map(([k, val]) => html`<li>${k}: ${verdictBadge(val)}</li>`)}</ul>
  <h2 id="gates">Gates</h2><div class="table-wrap"><table aria-labelledby="gates">
    <thead><tr><th scope="col">Gate</th><th scope="col">Metric</th><th scope="col">Value</th><th scope="col">Label</th><th scope="col">Threshold</th><th scope="col">Verdict</th></tr></thead>
    <tbody>${gateRows}</tbody></table></div>
  ${configRows.length ? html`<h2 id="configuration">Configuration</h2><p>Checks of constants and of formulas of the manifest's own parameters: what was configured, not evidence; no claim reads them.</p><div class="table-wrap"><table aria-labelledby="configuration"><thead><tr><th scope="col">Check</th><th scope="col">Metric</th><th scope="col">Value</th><th scope="col">Expected</th><th scope="col">Result</th></tr></thead><tbody>${configRows}</tbody></table></div>` : ''}
  <h2>Timing</h2><p>Stopped: ${p.stop.reason} after ${p.stop.samples.value} frames in ${p.stop.seconds.value.toFixed(2)} s (${p.framePolicy.mode} policy);
    compile ${p.compileMs.value.toFixed(0)} ms${p.stop.worstRelativeHalfWidth ? html`; widest CI half-width ${(p.stop.worstRelativeHalfWidth.value * 100).toFixed(1)}% of its estimate` : ''}.</p>
  <div class="table-wrap"><table aria-label="Timed statistics"><thead><tr><th scope="col">Statistic</th><th scope="col">Arms</th><th scope="col">Estimate</th><th scope="col">CI</th><th scope="col">Stopped</th></tr></thead><tbody>${statRows}</tbody></table></div>
  <div class="table-wrap"><table aria-label="Timing per arm"><thead><tr><th scope="col">Arm</th><th scope="col">Frames</th><th scope="col">p50</th><th scope="col">p95</th><th scope="col">CV</th></tr></thead><tbody>${timingRows}</tbody></table></div>
  ${v.sweep ? sweepSection(v.sweep, links.file(v.summary.id, 'images/pareto.png')) : ''}
  <h2 id="histogram">Raw frame times</h2>${histogramSvg(frames, { width: 480, height: 120, bins: 24 })}
  ${extremeRows.length ? html`<h2 id="extremes">Extremes</h2><div class="table-wrap"><table aria-labelledby="extremes"><thead><tr><th scope="col">Extreme</th><th scope="col">Metric</th><th scope="col">Value</th><th scope="col">Verdict</th></tr></thead><tbody>${extremeRows}</tbody></table></div>` : ''}
  <h2>Images</h2>${images}
  <h2 id="environment">Environment</h2><div class="table-wrap"><table aria-labelledby="environment"><tbody>${envRows.map(([k, val]) => html`<tr><th scope="row">${k}</th><td>${val}</td></tr>`)}</tbody></table></div>
  <h2>Limitations</h2><ul>${v.envelope.limitations.filter((l) => l.status === 'ACTIVE').map((l) => html`<li><strong>${l.id}</strong>: ${l.statement}</li>`)}</ul>`;
  return page(`render-evidence: ${v.summary.workloadId}`, body);
}

const param = (p: SweepResults['variants'][number]['params']) =>
  Object.entries(p)
    .map(([k, x]) => `${k}=${typeof x === 'object' ? x.value : String(x)}`)
    .join(', ');

/** The speed/accuracy trade: the Pareto plot, then each variant's cost and error with CIs. */
function sweepSection(s: SweepResults, paretoSrc: string) {
  const rows = s.variants.map(
    (x) => html`<tr${x.name === s.recommendation.variant ? html` class="recommended"` : ''}>
      <td>${x.name}${x.name === s.recommendation.variant ? html` <strong>(recommended)</strong>` : ''}</td><td>${param(x.params)}</td>
      <td>${fmt(x.cost)}${x.cost?.ci ? html`<br><small>[${fmt(x.cost.ci.low)}, ${fmt(x.cost.ci.high)}]</small>` : ''}</td>
      <td>${fmt(x.error)}${x.error?.ci ? html`<br><small>[${fmt(x.error.ci.low)}, ${fmt(x.error.ci.high)}]</small>` : ''}</td>
      <td>${x.paretoOptimal ? 'Pareto-optimal' : `dominated by ${x.dominatedBy.join(', ')}`}</td></tr>`,
  );
  return html`<h2 id="sweep">Speed against accuracy</h2>
  <p>Error: ${s.errorMetric} of <code>${s.view}</code> against a ${s.reference.supersample.value}x supersampled reference (${param(s.reference.params)}${s.reference.cacheHit ? ', reused from the reference cache' : ''}).
     Recommendation${s.recommendation.maxError ? html` for error ≤ ${s.recommendation.maxError.value}` : ''}${s.recommendation.maxCostMs ? html` for cost ≤ ${s.recommendation.maxCostMs.value} ms` : ''}:
     <strong>${s.recommendation.variant ?? 'none'}</strong> (${s.recommendation.reason}).</p>
  <figure><img class="plot" src="${paretoSrc}" alt="Pareto plot: paired GPU cost against ${s.errorMetric}, with 95% confidence intervals"><figcaption>Cost against error; blue points are Pareto-optimal, red is recommended.</figcaption></figure>
  <div class="table-wrap"><table aria-labelledby="sweep"><thead><tr><th scope="col">Variant</th><th scope="col">Parameters</th><th scope="col">Cost (paired)</th><th scope="col">Error</th><th scope="col">Pareto</th></tr></thead><tbody>${rows}</tbody></table></div>`;
}
