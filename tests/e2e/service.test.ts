import { readFile } from 'node:fs/promises';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { unlabelledNumbers, validateWithExportedSchema } from '../helpers/bundle-checks.js';
import { cheapAurora, FEWEST_FRAMES } from '../helpers/cheap-workload.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const WORKLOADS = ['workloads/materials/gold-walnut-plate.json', 'workloads/ao/gtao-wall-receiver.json', 'workloads/vfx/aurora-slab.json'];
/**
 * A shipped workload as POSTed here: the extremes' renders are left out and it samples the fewest
 * frames (the HTTP path writes the same bundle either way; the CLI test validates bundles with their
 * extremes and a measured timing).
 */
const withoutExtremes = async (file: string) => {
  const { extremes: _extremes, ...m } = JSON.parse(await readFile(file, 'utf8')) as Record<string, unknown>;
  return JSON.stringify({ ...m, framePolicy: FEWEST_FRAMES });
};
const post = (base: string, body: string, headers: Record<string, string> = {}) =>
  fetch(`${base}/v1/workloads`, { method: 'POST', body, headers: { 'content-type': 'application/json', ...headers } });

describe('HTTP service end to end (real Chromium)', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService();
  });
  afterAll(async () => svc.close());

  it('turns each workload POST into a job that completes with a validated bundle', async () => {
    const pageLoads: string[] = [];
    for (const file of WORKLOADS) {
      const res = await post(svc.base, await withoutExtremes(file));
      expect(res.status).toBe(202);
      const accepted = (await res.json()) as { jobId: string; location: string };
      expect(res.headers.get('location')).toBe(accepted.location);
      const job = await waitForJob(svc.base, accepted.location);
      expect(job.state, String(job.error)).toBe('succeeded');
      const detail = (await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}`)).json()) as {
        integrity: { ok: boolean };
        files: string[];
      };
      expect(detail.integrity.ok).toBe(true);
      const envelope = await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}/files/evidence-manifest.json`)).json();
      expect(await validateWithExportedSchema(envelope)).toEqual([]);
      const gates = await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}/files/gates.json`)).json();
      expect(unlabelledNumbers(gates)).toEqual([]);
      const session = (await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}/files/capture-session.json`)).json()) as {
        phases: { phase: string; detail: string }[];
      };
      pageLoads.push(session.phases.find((p) => p.phase === 'page-load')!.detail);
    }
    const list = (await (await fetch(`${svc.base}/v1/bundles`)).json()) as unknown[];
    expect(list).toHaveLength(3);
    // The worker's first job runs on the page its adapter probe loaded; each later one (another graph kind) on a page opened ahead.
    expect(pageLoads).toEqual([
      "the worker's adapter-probe page",
      'harness page opened once the last job had sampled',
      'harness page opened once the last job had sampled',
    ]);
  }, 240_000);

  it('answers a broken manifest with 400 naming the field and the rule, and queues nothing', async () => {
    const m = JSON.parse(await readFile(WORKLOADS[1]!, 'utf8')) as { graph: { samples: number } };
    m.graph.samples = 0;
    const before = svc.store.jobs.recent().length;
    const res = await post(svc.base, JSON.stringify(m));
    expect(res.status).toBe(400);
    const body = (await res.json()) as { issues: { path: string; message: string }[] };
    expect(body.issues[0]).toMatchObject({ path: 'graph.samples' });
    expect(body.issues[0]!.message).toMatch(/>=1/);
    expect(svc.store.jobs.recent().length).toBe(before);
    const unknown = await post(svc.base, JSON.stringify({ ...m, graph: { ...m.graph, samples: 16 }, extra: true }));
    expect(unknown.status).toBe(400);
    expect(((await unknown.json()) as { error: string }).error).toMatch(/extra/);
    expect((await post(svc.base, '{not json')).status).toBe(400);
  });

  it('serves OpenAPI generated from the zod schemas and a health report', async () => {
    const spec = (await (await fetch(`${svc.base}/openapi.json`)).json()) as {
      paths: Record<
        string,
        Record<string, { requestBody?: { content: Record<string, { schema: { properties: Record<string, unknown> } }> } }>
      >;
    };
    const body = spec.paths['/v1/workloads']!.post!.requestBody!.content['application/json']!.schema;
    expect(Object.keys(body.properties)).toContain('framePolicy');
    const health = (await (await fetch(`${svc.base}/healthz`)).json()) as {
      browser: { connected: boolean; sandboxed: boolean };
      adapter: { adapterClass: string };
    };
    expect(health.browser.connected).toBe(true);
    expect(health.adapter.adapterClass).toBe('software');
    expect(typeof health.browser.sandboxed).toBe('boolean');
  });

  it('serves only files the envelope lists: traversal is refused', async () => {
    const [bundle] = (await (await fetch(`${svc.base}/v1/bundles`)).json()) as { id: string }[];
    for (const evil of ['../render-evidence.sqlite', '..%2F..%2Frender-evidence.sqlite', 'readbacks/../../render-evidence.sqlite']) {
      const res = await fetch(`${svc.base}/v1/bundles/${bundle!.id}/files/${evil}`);
      expect(res.status, evil).toBe(404);
    }
  });
});

describe('write routes with a configured token', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ token: 's3cret' });
  });
  afterAll(async () => svc.close());

  it('refuses a write without the bearer token and keeps reads open', async () => {
    const body = JSON.stringify(cheapAurora());
    expect((await post(svc.base, body)).status).toBe(401);
    expect((await post(svc.base, body, { authorization: 'Bearer wrong' })).status).toBe(401);
    expect((await fetch(`${svc.base}/v1/bundles`)).status).toBe(200);
    const ok = await post(svc.base, body, { authorization: 'Bearer s3cret' });
    expect(ok.status).toBe(202);
    await waitForJob(svc.base, ((await ok.json()) as { location: string }).location);
  }, 120_000);
});
