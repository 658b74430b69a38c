import { readdir } from 'node:fs/promises';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const POSTS = 200;
const QUEUE_CAP = 15;
/** Each key is sent twice, concurrently: retries of one request must not become two jobs. */
const keyOf = (i: number) => `load-${i % (POSTS / 2)}`;

describe(`${POSTS} concurrent POSTs on 127.0.0.1 (queue cap ${QUEUE_CAP}, real Chromium)`, () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ queueCap: QUEUE_CAP });
  });
  afterAll(async () => svc.close());

  it('answers each 202 or 429 (never 5xx), completes every accepted job once, and duplicates nothing', async () => {
    const body = JSON.stringify(cheapAuroraJob());
    const answers = await Promise.all(
      Array.from({ length: POSTS }, async (_, i) => {
        const res = await postJson(svc.base, body, { 'idempotency-key': keyOf(i) });
        const json = (await res.json()) as { jobId?: string; error?: string };
        return { i, status: res.status, retryAfter: res.headers.get('retry-after'), ...json };
      }),
    );
    expect(answers.filter((a) => a.status !== 202 && a.status !== 429)).toEqual([]);
    const accepted = answers.filter((a) => a.status === 202);
    const refused = answers.filter((a) => a.status === 429);
    expect(accepted.length).toBeGreaterThanOrEqual(QUEUE_CAP);
    expect(refused.length).toBeGreaterThan(0);
    for (const r of refused) {
      expect(Number(r.retryAfter)).toBeGreaterThanOrEqual(1);
      expect(r.error).toMatch(/queue is full/);
    }
    // Both requests of one key name one job; no job exists that no answer named.
    const jobOfKey = new Map<string, string>();
    for (const a of accepted) {
      const seen = jobOfKey.get(keyOf(a.i));
      if (seen) expect(a.jobId).toBe(seen);
      else jobOfKey.set(keyOf(a.i), a.jobId!);
    }
    const jobIds = [...new Set(jobOfKey.values())];
    expect(
      svc.store.jobs
        .recent(1000)
        .map((j) => j.id)
        .sort(),
    ).toEqual([...jobIds].sort());

    for (const id of jobIds) {
      const job = await waitForJob(svc.base, `/v1/jobs/${id}`);
      expect(job.state, `${id}: ${String(job.error)}`).toBe('succeeded');
      expect(job.attempts).toBe(1);
    }
    const bundles = svc.store.index.bundles({ limit: 1000 });
    expect(bundles.map((b) => b.jobId).sort()).toEqual([...jobIds].sort());
    const folders = await readdir(svc.store.index.bundlesDir);
    expect(folders.sort()).toEqual(bundles.map((b) => b.id).sort());
    expect((await fetch(`${svc.base}/healthz`)).status).toBe(200);
  }, 150_000);
});
