import type { WorkerInfo } from '../../schemas/api.js';
import { describeLane } from '../lanes.js';
import { html, type Raw } from './html.js';

/** The live workers: where they run, on what adapter, which lanes they take, what they are doing. */
export function workersSection(workers: WorkerInfo[]): Raw {
  const rows = workers.map(
    (w) => html`<tr>
      <td><code>${w.id}</code><br><small>${w.host}, pid ${w.pid}</small></td>
      <td>${w.capabilities.adapterClass}<br><small>${w.capabilities.adapter}</small><br><small>adapter ${w.capabilities.adapterIdentity.slice(0, 19)}...</small></td>
      <td><small>${w.lanes.map(describeLane).join('; ')}</small></td>
      <td>${w.state}${w.currentJob ? html`<br><small>job <code>${w.currentJob}</code></small>` : ''}</td>
      <td>${w.jobsDone} done, ${w.jobsFailed} failed</td>
      <td><time datetime="${w.heartbeatAt}">${w.heartbeatAt.replace('T', ' ').replace(/\.\d+Z$/, 'Z')}</time></td>
    </tr>`,
  );
  return html`<section aria-labelledby="workers-title"><h2 id="workers-title">Workers</h2><div class="table-wrap"><table aria-label="Workers">
    <thead><tr><th scope="col">Worker</th><th scope="col">Adapter</th><th scope="col">Takes jobs for</th><th scope="col">State</th><th scope="col">Jobs</th><th scope="col">Last heartbeat</th></tr></thead>
    <tbody>${rows.length ? rows : html`<tr><td colspan="6">No live worker: queued jobs wait until one registers.</td></tr>`}</tbody>
  </table></div></section>`;
}
