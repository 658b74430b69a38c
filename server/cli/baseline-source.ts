import { readdir, readFile } from 'node:fs/promises';
import path from 'node:path';
import { BaselineApproval } from '../../schemas/api.js';
import type { GateResult } from '../../schemas/bundle-files.js';
import { parseBundleFile } from '../bundle/bundle-file.js';

/** A workload's baseline bundle: its id, and its files by path inside the bundle. */
export interface BaselineBundle {
  bundleId: string;
  read(file: string): Promise<Buffer>;
}

/** Where `run --baseline` finds a workload's baseline bundle: a folder of bundles, or a service's approved baseline. */
export function baselineBundle(where: string, token?: string): (workloadId: string) => Promise<BaselineBundle | undefined> {
  if (/^https?:\/\//.test(where)) {
    const base = where.replace(/\/+$/, '');
    const headers: Record<string, string> = token ? { authorization: `Bearer ${token}` } : {};
    return async (workloadId) => {
      const approved = await fetch(`${base}/v1/workloads/${encodeURIComponent(workloadId)}/baseline`, { headers });
      if (approved.status === 404) return undefined;
      if (!approved.ok) throw new Error(`baseline of ${workloadId} from ${base}: HTTP ${approved.status}`);
      const { bundleId } = BaselineApproval.parse(await approved.json());
      return {
        bundleId,
        async read(file) {
          const res = await fetch(`${base}/v1/bundles/${encodeURIComponent(bundleId)}/files/${file}`, { headers });
          if (!res.ok) throw new Error(`${file} of baseline ${bundleId} from ${base}: HTTP ${res.status}`);
          return Buffer.from(await res.arrayBuffer());
        },
      };
    };
  }
  // A folder written by an earlier `run --out`: the newest bundle of the workload (ids sort by time).
  return async (workloadId) => {
    const names = (await readdir(where, { withFileTypes: true }))
      .filter((d) => d.isDirectory() && d.name.startsWith(`${workloadId}.`))
      .map((d) => d.name)
      .sort();
    const newest = names.at(-1);
    return newest === undefined ? undefined : { bundleId: newest, read: (file) => readFile(path.join(where, newest, file)) };
  };
}

/** A workload's baseline gates. */
export type BaselineSource = (workloadId: string) => Promise<{ bundleId: string; gates: GateResult[] } | undefined>;

export function baselineSource(where: string, token?: string): BaselineSource {
  const find = baselineBundle(where, token);
  return async (workloadId) => {
    const bundle = await find(workloadId);
    return bundle && { bundleId: bundle.bundleId, gates: parseBundleFile('gates.json', await bundle.read('gates.json')).gates };
  };
}
