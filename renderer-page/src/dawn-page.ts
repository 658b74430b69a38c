/// <reference types="node" />
import { create, globals } from 'webgpu';
import type { Harness } from './harness.js';

/**
 * The renderer page in Node on Dawn (npm `webgpu`): the same harness module the browser loads, in a
 * child process of the driver. Node has no page, so this entry gives the harness what a page would:
 * `navigator.gpu` from dawn.node, a window to install itself on, an offscreen canvas stand-in, a
 * display-rate `requestAnimationFrame`, and a `fetch` whose only reachable origin is the driver (the
 * readback POSTs travel over this process's IPC channel). Calls arrive as `{id, name, args}`.
 */

/** Dawn toggles and dawn.node options from the driver, one per line. */
const dawnFlags = (process.env.RENDER_EVIDENCE_DAWN_FLAGS ?? '').split('\n').filter(Boolean);
/** Where readbacks are "POSTed": the driver hands out ingest URLs under this prefix. */
const INGEST_PREFIX = process.env.RENDER_EVIDENCE_DAWN_INGEST ?? '';
/** A headless browser ticks its animation frames at the display rate: 60 Hz. */
const FRAME_MS = 1000 / 60;

type Message = { id: number; name: string; args: unknown[] };
type Send = (message: unknown) => void;

const send: Send = (message) => process.send!(message);

function pageGlobals(): void {
  const g = globalThis as Record<string, unknown>;
  Object.assign(g, globals);
  const gpu = create(dawnFlags);
  g.navigator = { gpu, userAgent: `Node.js/${process.versions.node} dawn.node (npm webgpu)` };
  g.window = g;
  g.self = g;
  // three draws offscreen only (render targets): its canvas is never configured, so a stand-in does.
  const canvas = () => ({ width: 1, height: 1, style: {}, addEventListener() {}, removeEventListener() {}, getContext: () => null });
  g.document = { documentElement: { dataset: {} }, createElementNS: canvas, createElement: canvas };
  g.requestAnimationFrame = (f: (t: number) => void) => setTimeout(() => f(performance.now()), FRAME_MS);
  g.cancelAnimationFrame = (id: NodeJS.Timeout) => clearTimeout(id);
  g.fetch = ingestFetch;
}

/** The page's only network: an ingest POST becomes a message to the driver; anything else is refused and reported. */
async function ingestFetch(input: string | URL, init?: { method?: string; body?: Uint8Array }): Promise<Response> {
  const url = String(input);
  if (!url.startsWith(INGEST_PREFIX) || init?.method !== 'POST' || !(init.body instanceof Uint8Array)) {
    send({ blocked: url });
    throw new TypeError(`fetch refused: ${url} is outside the driver's ingest`);
  }
  send({ ingest: url, bytes: init.body });
  return new Response(null, { status: 204 });
}

async function serve(): Promise<void> {
  if (!INGEST_PREFIX) throw new Error('RENDER_EVIDENCE_DAWN_INGEST is unset: the driver names its readback ingest');
  pageGlobals();
  await import('./harness.js');
  const harness = (globalThis as unknown as { harness: Harness & Record<string, (...a: unknown[]) => unknown> }).harness;
  process.on('message', (m: Message) => {
    void (async () => {
      try {
        const fn = harness[m.name];
        if (typeof fn !== 'function') throw new Error(`harness has no function ${m.name}`);
        send({ id: m.id, value: await fn(...m.args) });
      } catch (err) {
        send({ id: m.id, error: err instanceof Error ? err.message : String(err) });
      }
    })();
  });
  process.on('unhandledRejection', (err) => send({ consoleError: String(err) }));
  send({ ready: true });
}

serve().catch((err: unknown) => {
  send({ fatal: err instanceof Error ? err.message : String(err) });
  process.exit(1);
});
