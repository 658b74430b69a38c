import { afterEach, describe, expect, it } from 'vitest';
import type { ServiceConfig } from '../../server/config.js';
import { BODY_LIMIT_BYTES } from '../../server/http/app.js';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService } from '../helpers/service.js';

/** These services never render: API tiers without a worker, so accepted jobs stay queued. */
const running: TestService[] = [];
const apiOnly = async (opts: Partial<ServiceConfig> = {}) => {
  const svc = await startService({ worker: false, ...opts });
  running.push(svc);
  return svc;
};
afterEach(async () => {
  for (const svc of running.splice(0)) await svc.close();
});

describe('limits of the HTTP API', () => {
  it('refuses a body over the limit with 413 and queues nothing', async () => {
    const svc = await apiOnly();
    const res = await postJson(svc.base, { ...cheapAuroraJob(), title: 'x'.repeat(BODY_LIMIT_BYTES) });
    expect(res.status).toBe(413);
    expect(((await res.json()) as { error: string }).error).toMatch(/too large/i);
    expect(svc.store.jobs.recent()).toEqual([]);
  });

  it('answers 429 with Retry-After once the queue holds its cap, and still replays a known key', async () => {
    const svc = await apiOnly({ queueCap: 2 });
    const key = { 'idempotency-key': 'first' };
    expect((await postJson(svc.base, cheapAuroraJob(), key)).status).toBe(202);
    expect((await postJson(svc.base, cheapAuroraJob())).status).toBe(202);
    const full = await postJson(svc.base, cheapAuroraJob());
    expect(full.status).toBe(429);
    expect(Number(full.headers.get('retry-after'))).toBeGreaterThanOrEqual(1);
    expect(((await full.json()) as { error: string }).error).toBe('queue is full: 2 jobs queued or running (cap 2); retry after 10 s');
    expect((await postJson(svc.base, cheapAuroraJob(), key)).status).toBe(202);
    expect(svc.store.jobs.recent()).toHaveLength(2);
  });

  it('returns the same job for the same Idempotency-Key and body, and 422 for the same key with another body', async () => {
    const svc = await apiOnly();
    const headers = { 'idempotency-key': 'abc-123' };
    const first = await postJson(svc.base, cheapAuroraJob(), headers);
    // Same manifest, keys in another order: the same body.
    const reordered = Object.fromEntries(Object.entries(cheapAuroraJob()).reverse());
    const again = await postJson(svc.base, reordered, headers);
    expect([first.status, again.status]).toEqual([202, 202]);
    const [a, b] = [(await first.json()) as { jobId: string }, (await again.json()) as { jobId: string }];
    expect(b.jobId).toBe(a.jobId);
    expect(again.headers.get('idempotent-replayed')).toBe('true');
    const other = await postJson(svc.base, { ...cheapAuroraJob(), seed: 7 }, headers);
    expect(other.status).toBe(422);
    const reply = (await other.json()) as { error: string; issues: { path: string }[] };
    expect(reply.error).toMatch(/Idempotency-Key "abc-123" was already used for job .* with a different body/);
    expect(reply.issues[0]!.path).toBe('idempotency-key');
    const bad = await postJson(svc.base, cheapAuroraJob(), { 'idempotency-key': 'has space' });
    expect(bad.status).toBe(400);
    expect(((await bad.json()) as { issues: { path: string }[] }).issues[0]!.path).toBe('idempotency-key');
    expect(svc.store.jobs.recent()).toHaveLength(1);
  });

  it("refuses at POST a resolution past every live worker's maxTextureDimension2D", async () => {
    const svc = await apiOnly();
    // A worker on a small adapter registers (SwiftShader's own 8192 equals the schema's cap).
    const caps = {
      adapterClass: 'hardware' as const,
      adapterIdentity: `sha256:${'a'.repeat(64)}`,
      adapter: 'small adapter',
      browser: 'test',
      maxTextureDimension2D: 64,
    };
    const now = new Date().toISOString();
    await svc.queue.heartbeatWorker(
      {
        id: 'small-1',
        host: 'h',
        pid: 1,
        state: 'idle',
        capabilities: caps,
        lanes: ['any'],
        currentJob: null,
        jobsDone: 0,
        jobsFailed: 0,
        startedAt: now,
        heartbeatAt: now,
      },
      60_000,
    );
    const res = await postJson(svc.base, { ...cheapAuroraJob(), resolution: { width: 128, height: 32, dpr: 1 } });
    expect(res.status).toBe(400);
    expect(await res.json()).toEqual({
      error: "invalid body: resolution: resolution 128x32 exceeds this adapter's maxTextureDimension2D 64",
      issues: [{ path: 'resolution', message: "resolution 128x32 exceeds this adapter's maxTextureDimension2D 64" }],
    });
    expect((await postJson(svc.base, cheapAuroraJob())).status).toBe(202);
  });

  it('answers 503 with Retry-After under memory pressure', async () => {
    // Any process is over a 1-byte RSS limit: the check trips at its first sample (once a second).
    const svc = await apiOnly({ maxRssBytes: 1 });
    let res = await fetch(`${svc.base}/v1/bundles`);
    for (let i = 0; i < 40 && res.status !== 503; i++) {
      await new Promise((r) => setTimeout(r, 100));
      res = await fetch(`${svc.base}/v1/bundles`);
    }
    expect(res.status).toBe(503);
    expect(res.headers.get('retry-after')).toBe('5');
    expect(((await res.json()) as { error: string }).error).toMatch(/^service under pressure \(rssBytes \d+ over its limit\)/);
  });

  it('rate-limits per token, each token in its own bucket, with Retry-After', async () => {
    const svc = await apiOnly({ rateLimitPerMinute: 3 });
    const as = (token: string) => fetch(`${svc.base}/v1/jobs`, { headers: { authorization: `Bearer ${token}` } });
    for (let i = 0; i < 3; i++) expect((await as('alice')).status).toBe(200);
    const limited = await as('alice');
    expect(limited.status).toBe(429);
    expect(Number(limited.headers.get('retry-after'))).toBeGreaterThan(0);
    expect(((await limited.json()) as { error: string }).error).toMatch(/^rate limit exceeded: 3 requests per minute/);
    expect((await as('bob')).status).toBe(200);
  });

  it('documents cancelling and the cancelled state in OpenAPI', async () => {
    const svc = await apiOnly();
    const spec = (await (await fetch(`${svc.base}/openapi.json`)).json()) as { paths: Record<string, Record<string, unknown>> };
    expect(Object.keys(spec.paths['/v1/jobs/{id}']!)).toEqual(expect.arrayContaining(['get', 'delete']));
    expect(JSON.stringify(spec.paths['/v1/jobs/{id}'])).toContain('cancelled');
  });
});
