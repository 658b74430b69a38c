import { spawn, type ChildProcess } from 'node:child_process';
import { readdir, readFile } from 'node:fs/promises';
import path from 'node:path';

export interface WorkerProcess {
  child: ChildProcess;
  /** What it wrote to stderr (its warnings and errors), for failure messages. */
  log(): string;
  /** SIGKILL the worker alone, as the OOM killer would: its Chromium must go with it. */
  kill(): void;
  /** Pids of the processes it started (its Chromium). */
  children(): Promise<number[]>;
  /** SIGTERM and wait: the worker drains (finishes or releases its job) and exits. */
  stop(): Promise<void>;
}

/** Processes whose parent is `pid`, from /proc. */
export async function childrenOf(pid: number): Promise<number[]> {
  const found: number[] = [];
  for (const entry of (await readdir('/proc')).filter((e) => /^\d+$/.test(e))) {
    const stat = await readFile(`/proc/${entry}/stat`, 'utf8').catch(() => '');
    // Fields after the parenthesised command: state, then the parent pid.
    const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
    if (ppid === pid) found.push(Number(entry));
  }
  return found;
}

export const isAlive = (pid: number) => {
  try {
    process.kill(pid, 0);
    return true;
  } catch {
    return false;
  }
};

/** `render-evidence worker` as its own process, configured by environment. */
export function spawnWorker(env: Record<string, string>): WorkerProcess {
  const child = spawn(process.execPath, [path.resolve('bin/render-evidence.js'), 'worker'], {
    env: { ...process.env, LOG_LEVEL: 'warn', ...env },
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  let stderr = '';
  child.stderr!.on('data', (d: Buffer) => (stderr += d.toString()));
  const alive = () => child.exitCode === null && child.signalCode === null;
  return {
    child,
    log: () => stderr,
    kill: () => {
      if (alive()) child.kill('SIGKILL');
    },
    children: () => childrenOf(child.pid!),
    async stop() {
      if (!alive()) return;
      const exited = new Promise((r) => child.once('exit', r));
      child.kill('SIGTERM');
      await exited;
    },
  };
}
