import type { BundleSummary } from '../../schemas/api.js';
import type { GatesFile, PerformanceEnvelope } from '../../schemas/bundle-files.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import type { LabelledNumber } from '../../schemas/labelled.js';
import { html, page, verdictBadge } from './html.js';

export interface BundleView {
  summary: BundleSummary;
  envelope: EvidenceManifest;
  gates: GatesFile;
  performance: PerformanceEnvelope;
  integrity: { ok: boolean; problems: string[] };
}

const fmt = (n: LabelledNumber | undefined) => (n ? `${Number(n.value.toPrecision(5))} ${n.unit}` : '—');

/** One bundle: its gates table, images and timing summary. */
export function bundlePage(v: BundleView): string {
  const id = encodeURIComponent(v.summary.id);
  const gateRows = v.gates.gates.map(
    (g) => html`<tr>
      <td>${g.id}<br><small>${g.claim}</small></td><td><code>${g.metric}</code></td>
      <td>${g.value ? fmt(g.value) : '—'}${g.value?.ci ? html`<br><small>CI [${fmt(g.value.ci.low)}, ${fmt(g.value.ci.high)}]</small>` : ''}</td>
      <td>${g.value?.label ?? '—'}</td>
      <td>${g.comparison} ${fmt(g.threshold)}${g.tolerance ? html` ± ${g.tolerance.value}` : ''}<br><small>${g.threshold.label}: ${g.threshold.source}</small></td>
      <td>${verdictBadge(g.verdict)}<br><small>${g.reason}</small></td>
    </tr>`,
  );
  const images = v.envelope.images.map((img) => html`<figure><img src="/v1/bundles/${id}/files/${img.path}" alt="${img.role} readback preview"><figcaption>${img.path.replace(/^images\/|\.png$/g, '')} <small>(${img.role})</small></figcaption></figure>`);
  const p = v.performance;
  const timingRows = p.arms.map((a) => html`<tr><td>${a.name}</td><td>${a.samples.value}</td><td>${fmt(a.stats?.p50)}</td><td>${fmt(a.stats?.p95)}</td><td>${a.stats?.cv ? a.stats.cv.value.toFixed(3) : '—'}</td></tr>`);
  const statRows = p.statistics.map(
    (st) => html`<tr><td><code>${st.metric}</code></td><td>${st.baseline ? html`${st.candidate} − ${st.baseline}` : st.candidate}</td><td>${fmt(st.estimate)}</td>
      <td>${st.estimate?.ci ? html`[${fmt(st.estimate.ci.low)}, ${fmt(st.estimate.ci.high)}]` : '—'}</td><td>${st.stop} (${st.framesPerArm.value} frames/arm)</td></tr>`,
  );
  const body = html`<p><a href="/">← all bundles</a></p>
  <h1>${v.summary.workloadId}</h1><p>${v.summary.title}</p>
  <p>Bundle <code>${v.summary.id}</code>, ${v.summary.adapterClass} adapter (${v.summary.adapter}).
     Integrity: ${v.integrity.ok ? 'verified' : html`<strong>CORRUPT</strong> ${v.integrity.problems.join('; ')}`}</p>
  <h2>Claims</h2><ul>${Object.entries(v.envelope.claimVerdicts).map(([k, val]) => html`<li>${k}: ${verdictBadge(val)}</li>`)}</ul>
  <h2 id="gates">Gates</h2><div class="table-wrap"><table aria-labelledby="gates">
    <thead><tr><th scope="col">Gate</th><th scope="col">Metric</th><th scope="col">Value</th><th scope="col">Label</th><th scope="col">Threshold</th><th scope="col">Verdict</th></tr></thead>
    <tbody>${gateRows}</tbody></table></div>
  <h2>Timing</h2><p>Stopped: ${p.stop.reason} after ${p.stop.samples.value} frames in ${p.stop.seconds.value.toFixed(2)} s (${p.framePolicy.mode} policy);
    compile ${p.compileMs.value.toFixed(0)} ms${p.stop.worstRelativeHalfWidth ? html`; widest CI half-width ${(p.stop.worstRelativeHalfWidth.value * 100).toFixed(1)}% of its estimate` : ''}.</p>
  <div class="table-wrap"><table aria-label="Timed statistics"><thead><tr><th scope="col">Statistic</th><th scope="col">Arms</th><th scope="col">Estimate</th><th scope="col">CI</th><th scope="col">Stopped</th></tr></thead><tbody>${statRows}</tbody></table></div>
  <div class="table-wrap"><table aria-label="Timing per arm"><thead><tr><th scope="col">Arm</th><th scope="col">Frames</th><th scope="col">p50</th><th scope="col">p95</th><th scope="col">CV</th></tr></thead><tbody>${timingRows}</tbody></table></div>
  <h2>Images</h2><div class="images">${images}</div>
  <h2>Limitations</h2><ul>${v.envelope.limitations.filter((l) => l.status === 'ACTIVE').map((l) => html`<li><strong>${l.id}</strong>: ${l.statement}</li>`)}</ul>`;
  return page(`render-evidence: ${v.summary.workloadId}`, body);
}
