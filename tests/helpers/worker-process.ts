import { type ChildProcess, spawn } from 'node:child_process';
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
  /** Resolves with the signal (or exit code) once the process has exited. */
  exited: Promise<NodeJS.Signals | number | null>;
}

/** An API process: a WorkerProcess that also says where it listens. */
export interface ApiProcess extends WorkerProcess {
  /** Resolves with http://127.0.0.1:<port> once it serves. */
  url: Promise<string>;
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

/** A `render-evidence <args>` process configured by environment; its stdout goes to `onStdout`. */
function spawnCli(args: string[], env: Record<string, string>, onStdout?: (text: string) => void): WorkerProcess {
  const child = spawn(process.execPath, [path.resolve('bin/render-evidence.js'), ...args], {
    env: { ...process.env, LOG_LEVEL: 'warn', ...env },
    stdio: ['ignore', onStdout ? 'pipe' : 'ignore', 'pipe'],
  });
  let stderr = '';
  child.stderr!.on('data', (d: Buffer) => (stderr += d.toString()));
  child.stdout?.on('data', (d: Buffer) => onStdout!(d.toString()));
  const exited = new Promise<NodeJS.Signals | number | null>((resolve) => child.once('exit', (code, signal) => resolve(signal ?? code)));
  const alive = () => child.exitCode === null && child.signalCode === null;
  return {
    child,
    exited,
    log: () => stderr,
    kill: () => {
      if (alive()) child.kill('SIGKILL');
    },
    children: () => childrenOf(child.pid!),
    async stop() {
      if (!alive()) return;
      child.kill('SIGTERM');
      await exited;
    },
  };
}

/** `render-evidence worker` as its own process, configured by environment. */
export function spawnWorker(env: Record<string, string>): WorkerProcess {
  return spawnCli(['worker'], env);
}

/** `render-evidence serve --no-worker` on a free port of 127.0.0.1 as its own process (an API tier that can be killed). */
export function spawnApi(env: Record<string, string>): ApiProcess {
  let stdout = '';
  let found: (url: string) => void = () => undefined;
  const url = new Promise<string>((resolve) => (found = resolve));
  const proc = spawnCli(['serve', '--no-worker', '--host', '127.0.0.1', '--port', '0'], { LOG_LEVEL: 'info', ...env }, (text) => {
    stdout += text;
    const serving = /"url":"(http:\/\/[^"]+)"[^\n]*"msg":"serving"|"msg":"serving"[^\n]*"url":"(http:\/\/[^"]+)"/.exec(stdout);
    if (serving) found((serving[1] ?? serving[2])!);
  });
  const ready = Promise.race([
    url,
    proc.exited.then((how) => Promise.reject(new Error(`the API exited (${how}) before serving:\n${proc.log().slice(-3000)}`))),
  ]);
  // Callers that never wait for the URL must not see an unhandled rejection when the process dies.
  ready.catch(() => undefined);
  return { ...proc, url: ready };
}
