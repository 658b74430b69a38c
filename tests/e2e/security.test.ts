import { readFile, rm, symlink, writeFile } from 'node:fs/promises';
import { createServer, type Server } from 'node:http';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { runCli } from '../helpers/cli.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const WRITE = { authorization: 'Bearer write-secret' };
const READ = { authorization: 'Bearer read-secret' };

/** A server on another loopback port: a different origin, so the page must never reach it. Counts what arrives, connections too. */
async function startTrap(): Promise<{ origin: string; hits: string[]; connections(): number; close(): Promise<void> }> {
  const hits: string[] = [];
  let connections = 0;
  const server: Server = createServer((req, res) => {
    hits.push(req.url ?? '');
    res.end('trap');
  });
  server.on('connection', () => connections++);
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  const address = server.address();
  const origin = `http://127.0.0.1:${typeof address === 'object' && address ? address.port : 0}`;
  return { origin, hits, connections: () => connections, close: () => new Promise((resolve) => server.close(() => resolve())) };
}

describe('security of the service, its files and its browser (real Chromium)', () => {
  let svc: TestService;
  let trap: Awaited<ReturnType<typeof startTrap>>;
  const bundleIds: string[] = [];

  beforeAll(async () => {
    trap = await startTrap();
    svc = await startService({ token: 'write-secret', readToken: 'read-secret' });
    // A title with a URL in it: string fields are data, never fetched.
    for (const title of [`aurora, see ${trap.origin}/title.png`, 'aurora']) {
      const res = await postJson(svc.base, { ...cheapAuroraJob(), title }, WRITE);
      const job = await waitForJob(svc.base, ((await res.json()) as { location: string }).location, 120_000, READ);
      expect(job.state, String(job.error)).toBe('succeeded');
      bundleIds.push(job.bundleId as string);
    }
  }, 180_000);
  afterAll(async () => {
    await svc?.close();
    await trap?.close();
  });

  const get = (p: string, headers: Record<string, string> = READ) => fetch(`${svc.base}${p}`, { headers });

  it('refuses writes without the write token, and reads without a token once a read token is configured', async () => {
    const body = cheapAuroraJob();
    expect((await postJson(svc.base, body)).status).toBe(401);
    expect((await postJson(svc.base, body, READ)).status).toBe(401);
    expect((await postJson(svc.base, body, { authorization: 'Bearer wrong' })).status).toBe(401);
    const job = svc.store.jobs.recent()[0]!;
    for (const headers of [{}, READ])
      expect((await fetch(`${svc.base}/v1/jobs/${job.id}`, { method: 'DELETE', headers })).status).toBe(401);
    expect(svc.store.jobs.recent()).toHaveLength(2);
    for (const p of ['/v1/bundles', `/v1/jobs/${job.id}`, `/v1/bundles/${bundleIds[0]}`, '/']) {
      const open = await get(p, {});
      expect(open.status, p).toBe(401);
      expect(open.headers.get('www-authenticate')).toBe('Bearer');
      expect((await get(p, READ)).status, p).toBe(200);
      expect((await get(p, WRITE)).status, p).toBe(200);
    }
    expect((await get('/healthz', {})).status).toBe(200);
    expect((await get('/openapi.json', {})).status).toBe(200);
  });

  it('refuses a manifest carrying a URL-bearing asset reference, at any level, as an unknown key', async () => {
    const cases: [Record<string, unknown>, string][] = [
      [{ ...cheapAuroraJob(), asset: 'https://x' }, '(root)'],
      [{ ...cheapAuroraJob(), graph: { ...(cheapAuroraJob().graph as object), texture: 'https://x/t.png' } }, 'graph'],
    ];
    for (const [body, field] of cases) {
      const res = await postJson(svc.base, body, WRITE);
      expect(res.status).toBe(400);
      const reply = (await res.json()) as { issues: { path: string; message: string }[] };
      expect(reply.issues).toContainEqual({ path: field, message: expect.stringMatching(/asset|texture/) });
    }
    expect(svc.store.jobs.recent()).toHaveLength(2);
  });

  it('never fetches a URL found in a string field: the page tried no foreign request and the trap got none', async () => {
    const session = JSON.parse(await (await get(`/v1/bundles/${bundleIds[0]}/files/capture-session.json`)).text()) as {
      events: { event: string }[];
    };
    expect(session.events.map((e) => e.event)).not.toContain('requests-blocked');
    expect(trap.hits).toEqual([]);
  });

  it('lets the page reach only the harness origin: foreign requests are blocked before any connection and recorded', async () => {
    const { harness, driver } = await svc.runtime.acquire();
    const page = await driver.openSession(harness);
    try {
      // Only CSP-refused subresources for non-loopback addresses: the renderer refuses them before any
      // lookup or connection. Interception (which also aborts before connecting) is shown on the loopback trap.
      const outcome = await page.evaluate(async () => {
        const fetched = await fetch('http://example.com/').then(
          () => 'fetched',
          (e: unknown) => `refused: ${String(e)}`,
        );
        const image = await new Promise<string>((resolve) => {
          const img = document.createElement('img');
          img.onload = () => resolve('loaded');
          img.onerror = () => resolve('refused');
          img.src = 'http://10.0.0.1/';
          document.body.append(img);
        });
        return { fetched, image };
      });
      expect(outcome).toEqual({ fetched: expect.stringMatching(/^refused: TypeError/), image: 'refused' });
      expect(page.blockedRequests).toEqual(
        expect.arrayContaining([
          { url: 'http://example.com/', blockedBy: 'csp:connect-src' },
          { url: 'http://10.0.0.1/', blockedBy: 'csp:img-src' },
        ]),
      );
    } finally {
      await page.close();
    }
    const nav = await driver.openSession(harness);
    try {
      const target = `${trap.origin}/navigated`;
      await nav.evaluate((url) => {
        window.location.href = url;
      }, target);
      for (let i = 0; i < 50 && !nav.blockedRequests.some((b) => b.url === target); i++) await new Promise((r) => setTimeout(r, 20));
      expect(nav.blockedRequests).toContainEqual({ url: target, blockedBy: 'interception' });
    } finally {
      await nav.close();
    }
    expect(trap.hits).toEqual([]);
    // Not even a TCP connection: network prediction would preconnect to the navigation's target.
    expect(trap.connections()).toBe(0);
  });

  it('refuses traversal in the file route, plain or encoded, and files symlinked out of the bundle', async () => {
    const id = bundleIds[1]!;
    const evil = [
      '../render-evidence.sqlite',
      '..%2F..%2Frender-evidence.sqlite',
      '%2e%2e/%2e%2e/render-evidence.sqlite',
      '%2E%2E%2F%2E%2E%2Frender-evidence.sqlite',
      'readbacks/..%2F..%2F..%2Frender-evidence.sqlite',
      '%252e%252e%252f%252e%252e%252frender-evidence.sqlite',
      '..%5C..%5Crender-evidence.sqlite',
      '%2Fetc%2Fpasswd',
      'gates.json%00.png',
    ];
    for (const p of evil) {
      const res = await get(`/v1/bundles/${id}/files/${p}`);
      expect(res.status, p).toBe(404);
      expect(await res.text(), p).not.toMatch(/SQLite format|root:/);
    }
    // A listed file replaced by a symlink to the store: listed, but no longer inside the bundle.
    const dir = svc.store.index.bundleDir(id);
    await rm(path.join(dir, 'gates.json'));
    await symlink(path.join(svc.dataDir, 'render-evidence.sqlite'), path.join(dir, 'gates.json'));
    const linked = await get(`/v1/bundles/${id}/files/gates.json`);
    expect(linked.status).toBe(404);
    expect(await linked.text()).not.toMatch(/SQLite format/);
    const detail = (await (await get(`/v1/bundles/${id}`)).json()) as { corrupt: boolean; integrity: { problems: string[] } };
    expect(detail.corrupt).toBe(true);
    expect(detail.integrity.problems).toContain('gates.json: escapes the bundle folder');
  });

  it('reports a bundle whose file was altered after writing as corrupt, through the API and the CLI', async () => {
    const id = bundleIds[0]!;
    const dir = svc.store.index.bundleDir(id);
    expect(((await (await get(`/v1/bundles/${id}`)).json()) as { corrupt: boolean }).corrupt).toBe(false);
    expect((await runCli(['verify', dir])).code).toBe(0);
    const file = path.join(dir, 'mechanism-metrics.json');
    await writeFile(
      file,
      (await readFile(file, 'utf8')).replace(/"value": ?(\d)/, (_m, d: string) => `"value":${(Number(d) + 1) % 10}`),
    );
    const detail = (await (await get(`/v1/bundles/${id}`)).json()) as { corrupt: boolean; integrity: { ok: boolean; problems: string[] } };
    expect(detail).toMatchObject({ corrupt: true, integrity: { ok: false } });
    expect(detail.integrity.problems).toContainEqual(expect.stringMatching(/^mechanism-metrics\.json: sha256 differs from the envelope/));
    const cli = await runCli(['verify', dir]);
    expect(cli.code).toBe(1);
    expect(cli.stdout).toMatch(/CORRUPT/);
    expect(cli.stdout).toMatch(/mechanism-metrics\.json: sha256 differs/);
  });

  it('re-derives claim verdicts from gates.json: an envelope whose verdict was edited does not verify', async () => {
    const dir = svc.store.index.bundleDir(bundleIds[0]!);
    const file = path.join(dir, 'evidence-manifest.json');
    const envelope = JSON.parse(await readFile(file, 'utf8')) as { claimVerdicts: Record<string, string> };
    const was = envelope.claimVerdicts.visualCorrectness;
    envelope.claimVerdicts.visualCorrectness = was === 'PASS' ? 'FAIL' : 'PASS';
    await writeFile(file, JSON.stringify(envelope, null, 2));
    const cli = await runCli(['verify', dir]);
    expect(cli.code).toBe(1);
    expect(cli.stdout).toContain(
      `claimVerdicts.visualCorrectness: the envelope says ${envelope.claimVerdicts.visualCorrectness}, gates.json rolls up to ${was}`,
    );
  });

  it('runs Chromium with its sandbox unless the service runs as root, and /healthz says which', async () => {
    const health = (await (await get('/healthz', {})).json()) as { browser: { sandboxed: boolean; flags: string[] } };
    const root = process.getuid?.() === 0;
    expect(health.browser.sandboxed).toBe(!root);
    expect(health.browser.flags.includes('--no-sandbox')).toBe(root);
  });
});
