import { type ChildProcess, fork } from 'node:child_process';
import { randomUUID } from 'node:crypto';
import type { z } from 'zod';
import { type BlockedRequest, PageCallError } from '../browser/page-session.js';
import type { ReadbackIngest, RenderSession } from '../run/workload-runtime.js';

/** The ingest URLs' prefix; the page (renderer-page/src/dawn-page.ts) is told it and POSTs nothing else. */
const INGEST_PREFIX = 'ipc://driver/ingest/';
/** A quick question to a page that just failed a call. */
const PROBE_MS = 2_000;
/** How much of the page process's stderr a failure quotes. */
const STDERR_TAIL = 2_000;

type PageMessage =
  | { ready: true }
  | { fatal: string }
  | { id: number; value?: unknown; error?: string }
  | { ingest: string; bytes: Uint8Array }
  | { blocked: string }
  | { consoleError: string };

/** Readback bytes the page process sent over IPC, kept per ingest slot until measure() takes them. */
export class IpcIngest implements ReadbackIngest {
  private readonly slots = new Map<string, Map<string, Buffer>>();

  openIngest() {
    const id = randomUUID();
    const slot = new Map<string, Buffer>();
    this.slots.set(id, slot);
    return { url: `${INGEST_PREFIX}${id}`, take: (name: string) => slot.get(name), close: () => void this.slots.delete(id) };
  }

  /** `url` is `<ingest url>/<name>`, as the page POSTed it; anything else is dropped. */
  deliver(url: string, bytes: Uint8Array): void {
    if (!url.startsWith(INGEST_PREFIX)) return;
    const [id, name, ...rest] = url.slice(INGEST_PREFIX.length).split('/');
    const slot = this.slots.get(id ?? '');
    if (slot && name && rest.length === 0 && /^[a-z0-9-]+$/.test(name))
      slot.set(name, Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  }
}

export interface DawnPageOptions {
  script: string;
  env: NodeJS.ProcessEnv;
  timeoutMs: number;
}

/**
 * The renderer page as a Node child process on dawn.node. A process of its own, like a browser
 * page: a call that times out or is cancelled kills it (a wedged device cannot hold the driver), a
 * crash in native code ends only the page, and each job starts clean.
 */
export class DawnSession implements RenderSession {
  readonly blockedRequests: BlockedRequest[] = [];
  readonly consoleErrors: string[] = [];
  private readonly pending = new Map<number, { name: string; resolve: (v: unknown) => void; reject: (e: PageCallError) => void }>();
  private nextId = 1;
  private stderr = '';
  private killedBy: PageCallError | undefined;
  private readonly exited: Promise<void>;

  private constructor(
    private readonly child: ChildProcess,
    private readonly ingest: IpcIngest,
    private readonly timeoutMs: number,
  ) {
    child.stderr?.on('data', (d: Buffer) => (this.stderr = (this.stderr + d.toString()).slice(-STDERR_TAIL)));
    child.on('message', (m: PageMessage) => this.onMessage(m));
    this.exited = new Promise((resolve) =>
      child.once('exit', (code, signal) => {
        this.fail(new PageCallError(`dawn page process exited (${signal ?? `code ${code}`})${this.stderrTail()}`, 'browser-gone'));
        resolve();
      }),
    );
  }

  /** Start the page process and wait until its harness is installed. */
  static async open(ingest: IpcIngest, opts: DawnPageOptions): Promise<DawnSession> {
    const child = fork(opts.script, [], {
      env: { ...opts.env, RENDER_EVIDENCE_DAWN_INGEST: INGEST_PREFIX },
      serialization: 'advanced',
      stdio: ['ignore', 'ignore', 'pipe', 'ipc'],
    });
    const session = new DawnSession(child, ingest, opts.timeoutMs);
    await session
      .withTimeout(
        'ready',
        new Promise<void>((resolve, reject) => {
          child.on('message', (m: PageMessage) => {
            if ('ready' in m) resolve();
            if ('fatal' in m) reject(new PageCallError(`dawn page failed to start: ${m.fatal}`, 'page-error'));
          });
          child.once('error', (err) => reject(new PageCallError(`dawn page process could not start: ${err.message}`, 'browser-gone')));
          void session.exited.then(() => reject(session.killedBy));
        }),
        opts.timeoutMs,
      )
      .catch(async (err: unknown) => {
        await session.close();
        throw err;
      });
    return session;
  }

  private onMessage(m: PageMessage): void {
    if ('ingest' in m) this.ingest.deliver(m.ingest, m.bytes);
    else if ('blocked' in m) this.blockedRequests.push({ url: m.blocked, blockedBy: 'dawn-page-fetch' });
    else if ('consoleError' in m) this.consoleErrors.push(m.consoleError);
    else if ('id' in m) {
      const p = this.pending.get(m.id);
      if (!p) return;
      this.pending.delete(m.id);
      if (m.error !== undefined) p.reject(classify(p.name, m.error));
      else p.resolve(m.value);
    }
  }

  private stderrTail(): string {
    const tail = this.stderr.trim().split('\n').slice(-3).join(' | ');
    return tail ? `: ${tail}` : '';
  }

  /** Send `harness[name](...args)` to the page; no validation (see call). */
  private send(name: string, args: unknown[], ms: number): Promise<unknown> {
    if (this.killedBy) return Promise.reject(this.killedBy);
    const id = this.nextId++;
    const reply = new Promise<unknown>((resolve, reject) => this.pending.set(id, { name, resolve, reject }));
    this.child.send({ id, name, args });
    return this.withTimeout(name, reply, ms);
  }

  async call<S extends z.ZodType>(name: string, args: unknown[], schema: S, timeoutMs = this.timeoutMs): Promise<z.infer<S>> {
    let result: unknown;
    try {
      result = await this.send(name, args, timeoutMs);
    } catch (err) {
      throw await this.blameLostDevice(err as PageCallError);
    }
    const parsed = schema.safeParse(result);
    if (!parsed.success)
      throw new PageCallError(`page reply to ${name} is malformed: ${parsed.error.issues[0]?.message ?? ''}`, 'protocol');
    return parsed.data;
  }

  /** As in the browser: a lost device surfaces as whatever call failed next, so ask the page whether it heard the loss. */
  private async blameLostDevice(err: PageCallError): Promise<PageCallError> {
    if (err.kind !== 'page-error' && err.kind !== 'device-lost') return err;
    const lost = (await this.send('deviceLost', [], PROBE_MS).catch(() => null)) as string | null;
    if (!lost && err.kind === 'page-error') return err;
    return new PageCallError(`device lost${lost ? ` (${lost})` : ''}; ${err.message}`, 'device-lost');
  }

  private async withTimeout<T>(what: string, promise: Promise<T>, ms: number): Promise<T> {
    let timer: NodeJS.Timeout | undefined;
    const late = new Promise<never>(() => {
      timer = setTimeout(() => void this.kill(new PageCallError(`timeout: page call ${what} exceeded ${ms} ms`, 'timeout')), ms);
    });
    try {
      return await Promise.race([promise, late]);
    } finally {
      clearTimeout(timer);
    }
  }

  /** Reject every pending call with `reason`; later calls fail with it too. */
  private fail(reason: PageCallError): void {
    this.killedBy ??= reason;
    for (const p of this.pending.values()) p.reject(this.killedBy);
    this.pending.clear();
  }

  async kill(reason: PageCallError): Promise<void> {
    this.fail(reason);
    await this.close();
  }

  /** End the page process: its state is per job, so nothing is lost by not waiting for a clean exit. */
  async close(): Promise<void> {
    if (this.child.pid === undefined) return;
    if (this.child.exitCode === null && this.child.signalCode === null) this.child.kill('SIGKILL');
    await this.exited;
  }
}

function classify(name: string, message: string): PageCallError {
  return new PageCallError(`page call ${name} failed: ${message}`, /device (was )?lost/i.test(message) ? 'device-lost' : 'page-error');
}
