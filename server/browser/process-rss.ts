import { readdir, readFile } from 'node:fs/promises';

/**
 * Resident memory of a process and every process whose parent chain leads to it (Chromium's GPU,
 * renderer and utility processes under the browser), summed from VmRSS in /proc/<pid>/status.
 * Linux only; processes that exit while being read are skipped.
 */
export async function processTreeRssBytes(rootPid: number): Promise<number> {
  const parentOf = new Map<number, number>();
  for (const entry of await readdir('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    const stat = await readFile(`/proc/${entry}/stat`, 'utf8').catch(() => undefined);
    // The command name (field 2) is parenthesised and may hold spaces: the parent pid follows its last ')'.
    if (!stat) continue;
    const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
    if (Number.isInteger(ppid)) parentOf.set(Number(entry), ppid);
  }
  const inTree = (pid: number): boolean => {
    for (let p: number | undefined = pid, hops = 0; p !== undefined && p > 0 && hops < 64; p = parentOf.get(p), hops++)
      if (p === rootPid) return true;
    return false;
  };
  let total = 0;
  for (const pid of parentOf.keys()) {
    if (!inTree(pid)) continue;
    const status = await readFile(`/proc/${pid}/status`, 'utf8').catch(() => '');
    const kb = /^VmRSS:\s+(\d+)\s+kB/m.exec(status)?.[1];
    if (kb) total += Number(kb) * 1024;
  }
  return total;
}
