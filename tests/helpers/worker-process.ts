import { spawn, type ChildProcess } from 'node:child_process';
import path from 'node:path';

export interface WorkerProcess {
  child: ChildProcess;
  /** What it wrote to stderr (its warnings and errors), for failure messages. */
  log(): string;
  /** SIGKILL its process group: the worker and its Chromium go at once, as when a host dies. */
  kill(): void;
  /** SIGTERM and wait: the worker drains (finishes or releases its job) and exits. */
  stop(): Promise<void>;
}

/** `render-evidence worker` as its own process (and process group), configured by environment. */
export function spawnWorker(env: Record<string, string>): WorkerProcess {
  const child = spawn(process.execPath, [path.resolve('bin/render-evidence.js'), 'worker'], {
    env: { ...process.env, LOG_LEVEL: 'warn', ...env },
    detached: true,
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  let stderr = '';
  child.stderr!.on('data', (d: Buffer) => (stderr += d.toString()));
  const alive = () => child.exitCode === null && child.signalCode === null;
  return {
    child,
    log: () => stderr,
    kill: () => {
      if (alive()) process.kill(-child.pid!, 'SIGKILL');
    },
    async stop() {
      if (!alive()) return;
      const exited = new Promise((r) => child.once('exit', r));
      child.kill('SIGTERM');
      await exited;
    },
  };
}
