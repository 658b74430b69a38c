import fc from 'fast-check';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService } from '../helpers/service.js';

type Json = unknown;
type Path = (string | number)[];

/** Every position in a JSON value (the root excluded), as key paths. */
function positionsOf(node: Json, at: Path = []): Path[] {
  if (node === null || typeof node !== 'object') return [];
  return Object.entries(node).flatMap(([k, v]) => {
    const here = [...at, Array.isArray(node) ? Number(k) : k];
    return [here, ...positionsOf(v, here)];
  });
}

/** A valid manifest with one random edit at any position: a value replaced, removed, or an extra key added beside it. */
const mutated = (base: Json): fc.Arbitrary<Json> =>
  fc
    .record({
      at: fc.constantFrom(...positionsOf(base)),
      edit: fc.constantFrom('replace', 'remove', 'add-key'),
      value: fc.jsonValue({ maxDepth: 2 }),
      key: fc.string({ maxLength: 12 }),
    })
    .map(({ at, edit, value, key }) => {
      const root = structuredClone(base);
      const parent = at.slice(0, -1).reduce((n, k) => (n as Record<string | number, Json>)[k], root) as Record<string | number, Json>;
      const last = at.at(-1)!;
      if (edit === 'replace') parent[last] = value;
      else if (edit === 'remove' && Array.isArray(parent)) parent.splice(last as number, 1);
      else if (edit === 'remove') delete parent[last];
      else if (!Array.isArray(parent)) parent[key] = value;
      return root;
    });

const RUNS = 4_000;

describe(`manifest fuzzer: ${RUNS} random and mutated manifests against the real service`, () => {
  let svc: TestService;
  beforeAll(async () => {
    // No worker: accepted manifests are persisted but not rendered.
    svc = await startService({ worker: false, queueCap: 10 * RUNS, rateLimitPerMinute: 0 });
  });
  afterAll(async () => svc.close());

  it('never answers 5xx: a 202, or a 4xx whose issues each name a field path', async () => {
    const valid = cheapAuroraJob();
    const statuses = new Map<number, number>();
    await fc.assert(
      fc.asyncProperty(
        fc.oneof({ arbitrary: mutated(valid), weight: 4 }, { arbitrary: fc.jsonValue({ maxDepth: 3 }), weight: 1 }),
        async (body) => {
          // In process (fastify inject): the full route, validation and queue, without a socket per request.
          const res = await svc.app.inject({
            method: 'POST',
            url: '/v1/workloads',
            headers: { 'content-type': 'application/json' },
            payload: JSON.stringify(body),
          });
          const status = res.statusCode;
          statuses.set(status, (statuses.get(status) ?? 0) + 1);
          const reply = res.json<{ jobId?: string; error?: string; issues?: { path: string; message: string }[] }>();
          if (status === 202) {
            expect(reply.jobId).toBeTruthy();
            return;
          }
          expect(status, JSON.stringify(reply)).toBe(400);
          expect(reply.issues?.length, JSON.stringify(reply)).toBeGreaterThan(0);
          for (const issue of reply.issues!) {
            expect(issue.path).toMatch(/\S/);
            expect(issue.message).toMatch(/\S/);
          }
        },
      ),
      { numRuns: RUNS, seed: 20_261_213 },
    );
    // Both branches of the property ran: some mutations keep the manifest valid.
    expect(statuses.get(202)).toBeGreaterThan(0);
    expect(statuses.get(400)).toBeGreaterThan(0);
    // One real request over loopback, so the socket path answers the same.
    expect((await postJson(svc.base, valid)).status).toBe(202);
    expect((await fetch(`${svc.base}/healthz`)).status).toBe(200);
    expect(svc.store.jobs.countByState('running')).toBe(0);
  }, 180_000);
});
