import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { Counter, collectDefaultMetrics, Gauge, Histogram, Registry } from 'prom-client';
import type { JobStatus } from '../../../schemas/api.js';
import type { AppDeps } from '../app-deps.js';

const FINISHED = new Set(['succeeded', 'failed', 'cancelled']);
/** Finished job ids remembered so a repeated change event is counted once. */
const SEEN_LIMIT = 10_000;
const SECONDS = [0.5, 1, 2, 5, 10, 20, 30, 60, 120, 300, 600];

const seconds = (from: string | null, to: string | null) => (from && to ? (Date.parse(to) - Date.parse(from)) / 1000 : undefined);

/** Prometheus text at /metrics: queue depth, live workers, job wait and run latency, finished jobs. */
export const metricsRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue }) => {
  const registry = new Registry();
  collectDefaultMetrics({ register: registry, prefix: 'render_evidence_' });
  new Gauge({
    name: 'render_evidence_queue_jobs',
    help: 'Jobs waiting or running, by state',
    labelNames: ['state'],
    registers: [registry],
    async collect() {
      const c = await queue.counts();
      this.set({ state: 'queued' }, c.queued);
      this.set({ state: 'running' }, c.running);
    },
  });
  new Gauge({
    name: 'render_evidence_workers',
    help: 'Workers with a current heartbeat, by adapter class and state',
    labelNames: ['adapter_class', 'state'],
    registers: [registry],
    async collect() {
      this.reset();
      for (const w of await queue.workers()) this.inc({ adapter_class: w.capabilities.adapterClass, state: w.state });
    },
  });
  const wait = new Histogram({
    name: 'render_evidence_job_wait_seconds',
    help: 'From accepted to started, per finished job',
    buckets: SECONDS,
    registers: [registry],
  });
  const run = new Histogram({
    name: 'render_evidence_job_run_seconds',
    help: 'From started to finished, per finished job',
    labelNames: ['state'],
    buckets: SECONDS,
    registers: [registry],
  });
  const finished = new Counter({
    name: 'render_evidence_jobs_finished_total',
    help: 'Jobs that reached a final state',
    labelNames: ['state'],
    registers: [registry],
  });
  const seen = new Set<string>();
  const unsubscribe = queue.onChange((job: JobStatus) => {
    if (!FINISHED.has(job.state) || seen.has(job.id)) return;
    seen.add(job.id);
    if (seen.size > SEEN_LIMIT) seen.delete(seen.values().next().value!);
    finished.inc({ state: job.state });
    const waited = seconds(job.createdAt, job.startedAt);
    const ran = seconds(job.startedAt, job.finishedAt);
    if (waited !== undefined) wait.observe(waited);
    if (ran !== undefined) run.observe({ state: job.state }, ran);
  });
  app.addHook('onClose', async () => unsubscribe());

  app.get('/metrics', { schema: { summary: 'Prometheus metrics (text exposition format)', hide: false } }, async (_req, reply) => {
    return reply.header('content-type', registry.contentType).send(await registry.metrics());
  });
};
