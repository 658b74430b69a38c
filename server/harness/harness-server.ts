import { createHash, randomUUID } from 'node:crypto';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import Fastify, { type FastifyInstance } from 'fastify';
import { RENDERER_PAGE_DIR, THREE_DIR } from '../config.js';

/**
 * The origin the browser is allowed to reach: the renderer page, three.js from node_modules, and an
 * ingest endpoint that receives readbacks as raw bytes. Bound to 127.0.0.1 only (WebGPU needs a
 * secure context, which loopback http is).
 */
export interface HarnessServer {
  origin: string;
  /** A fresh ingest slot; the page POSTs a readback call's views to `<url>/<READBACK_UPLOAD>`. */
  openIngest(): { url: string; take(name: string): Buffer | undefined; close(): void };
  /** Serve a bundled module at a URL of its own on this origin until closed (a user's graph, imported by the page). */
  serveModule(code: string): { url: string; close(): void };
  close(): Promise<void>;
}

const MIME: Record<string, string> = { '.js': 'text/javascript', '.html': 'text/html; charset=utf-8', '.json': 'application/json' };
const MAX_READBACK_BYTES = 512 * 1024 * 1024;

export async function startHarnessServer(): Promise<HarnessServer> {
  const app: FastifyInstance = Fastify({ logger: false, bodyLimit: MAX_READBACK_BYTES });
  const indexHtml = await readFile(path.join(RENDERER_PAGE_DIR, 'index.html'), 'utf8');
  const importMap = /<script type="importmap">([\s\S]*?)<\/script>/.exec(indexHtml)?.[1] ?? '';
  const importMapHash = createHash('sha256').update(importMap).digest('base64');
  // Strict CSP: only our own origin, and the one inline import map by its hash.
  const csp = `default-src 'none'; script-src 'self' 'sha256-${importMapHash}'; connect-src 'self'; img-src 'self' data: blob:; style-src 'self'`;
  const slots = new Map<string, Map<string, Buffer>>();
  const modules = new Map<string, string>();

  app.addContentTypeParser('application/octet-stream', { parseAs: 'buffer', bodyLimit: MAX_READBACK_BYTES }, (_req, body, done) =>
    done(null, body),
  );

  app.get('/harness/index.html', async (_req, reply) => reply.header('content-security-policy', csp).type(MIME['.html']!).send(indexHtml));
  app.get('/harness/harness.js', async (_req, reply) => sendFile(reply, path.join(RENDERER_PAGE_DIR, 'dist', 'harness.js')));
  app.get<{ Params: { '*': string } }>('/vendor/three/*', async (req, reply) => {
    const rel = path.posix.normalize(req.params['*']);
    // Only three's builds and its examples' modules are served.
    if (rel.startsWith('..') || !(rel.startsWith('build/') || rel.startsWith('examples/jsm/')) || !rel.endsWith('.js')) {
      return reply.code(404).send();
    }
    return sendFile(reply, path.join(THREE_DIR, rel));
  });
  app.get<{ Params: { id: string } }>('/modules/:id', async (req, reply) => {
    const code = modules.get(req.params.id);
    return code === undefined ? reply.code(404).send() : reply.type(MIME['.js']!).send(code);
  });
  app.post<{ Params: { slot: string; name: string }; Body: Buffer }>('/ingest/:slot/:name', async (req, reply) => {
    const slot = slots.get(req.params.slot);
    if (!slot || !/^[a-z0-9-]+$/.test(req.params.name)) return reply.code(404).send();
    slot.set(req.params.name, req.body);
    return reply.code(204).send();
  });

  await app.listen({ host: '127.0.0.1', port: 0 });
  const address = app.server.address();
  if (address === null || typeof address === 'string') throw new Error('harness server has no TCP address');
  const origin = `http://127.0.0.1:${address.port}`;
  return {
    origin,
    openIngest() {
      const id = randomUUID();
      const slot = new Map<string, Buffer>();
      slots.set(id, slot);
      return { url: `${origin}/ingest/${id}`, take: (name) => slot.get(name), close: () => void slots.delete(id) };
    },
    serveModule(code) {
      const id = `${randomUUID()}.js`;
      modules.set(id, code);
      return { url: `${origin}/modules/${id}`, close: () => void modules.delete(id) };
    },
    close: () => app.close(),
  };
}

async function sendFile(reply: import('fastify').FastifyReply, file: string) {
  try {
    const body = await readFile(file);
    return reply.type(MIME[path.extname(file)] ?? 'application/octet-stream').send(body);
  } catch {
    return reply.code(404).send();
  }
}
