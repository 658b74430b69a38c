import { readdir } from 'node:fs/promises';
import path from 'node:path';
import { BaselineApproval } from '../../schemas/api.js';
import type { GateResult } from '../../schemas/bundle-files.js';
import { parseBundleFile, readBundleFile } from '../bundle/bundle-file.js';

/** Where `run --baseline` finds a workload's baseline gates: a folder of bundles, or a service's approved baseline. */
export type BaselineSource = (workloadId: string) => Promise<{ bundleId: string; gates: GateResult[] } | undefined>;

export function baselineSource(where: string, token?: string): BaselineSource {
  if (/^https?:\/\//.test(where)) {
    const base = where.replace(/\/+$/, '');
    const headers: Record<string, string> = token ? { authorization: `Bearer ${token}` } : {};
    return async (workloadId) => {
      const approved = await fetch(`${base}/v1/workloads/${encodeURIComponent(workloadId)}/baseline`, { headers });
      if (approved.status === 404) return undefined;
      if (!approved.ok) throw new Error(`baseline of ${workloadId} from ${base}: HTTP ${approved.status}`);
      const { bundleId } = BaselineApproval.parse(await approved.json());
      const gates = await fetch(`${base}/v1/bundles/${encodeURIComponent(bundleId)}/files/gates.json`, { headers });
      if (!gates.ok) throw new Error(`gates of baseline ${bundleId} from ${base}: HTTP ${gates.status}`);
      return { bundleId, gates: parseBundleFile('gates.json', await gates.text()).gates };
    };
  }
  // A folder written by an earlier `run --out`: the newest bundle of the workload (ids sort by time).
  return async (workloadId) => {
    const names = (await readdir(where, { withFileTypes: true })).filter((d) => d.isDirectory() && d.name.startsWith(`${workloadId}.`)).map((d) => d.name).sort();
    const newest = names.at(-1);
    if (!newest) return undefined;
    return { bundleId: newest, gates: (await readBundleFile(path.join(where, newest), 'gates.json')).gates };
  };
}
