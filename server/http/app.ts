import { createHash } from 'node:crypto';
import rateLimit from '@fastify/rate-limit';
import swagger from '@fastify/swagger';
import underPressure from '@fastify/under-pressure';
import Fastify, { type FastifyBaseLogger, type FastifyError, type FastifyInstance } from 'fastify';
import {
  hasZodFastifySchemaValidationErrors,
  jsonSchemaTransform,
  serializerCompiler,
  validatorCompiler,
  type ZodTypeProvider,
} from 'fastify-type-provider-zod';
import { QueueUnavailableError } from '../queue/job-queue.js';
import type { AppDeps } from './app-deps.js';
import { authHook, bearerOf } from './auth.js';
import { baselineRoutes } from './routes/baselines.js';
import { bundleRoutes } from './routes/bundles.js';
import { dashboardRoutes } from './routes/dashboard.js';
import { eventRoutes } from './routes/events.js';
import { healthRoutes } from './routes/health.js';
import { jobRoutes } from './routes/jobs.js';
import { metricsRoutes } from './routes/metrics.js';
import { workerRoutes } from './routes/workers.js';
import { workloadRoutes } from './routes/workloads.js';

/** Request bodies past this are refused with 413 before they are parsed. */
export const BODY_LIMIT_BYTES = 1024 * 1024;

/** Seconds a client under a 503 is asked to wait: pressure samples are a second apart. */
const PRESSURE_RETRY_AFTER_S = 5;

export async function buildApp(deps: AppDeps): Promise<FastifyInstance> {
  const { http } = deps;
  const app = Fastify({
    loggerInstance: deps.logger as FastifyBaseLogger,
    bodyLimit: BODY_LIMIT_BYTES,
    // A body that never finishes holds a socket and a parser: Node answers 408 and closes it. The
    // check runs every second (Node's default is 30 s), so the limit holds to about a second.
    requestTimeout: http.requestTimeoutMs,
    http: { headersTimeout: http.requestTimeoutMs, connectionsCheckingInterval: Math.min(1000, http.requestTimeoutMs) },
  }).withTypeProvider<ZodTypeProvider>();
  app.setValidatorCompiler(validatorCompiler);
  app.setSerializerCompiler(serializerCompiler);

  // Every 400 names the field (zod issue path, or the body as a whole) and the rule it broke.
  app.setErrorHandler((err: FastifyError, req, reply) => {
    if (hasZodFastifySchemaValidationErrors(err)) {
      const issues = err.validation.map((v) => ({
        path: v.instancePath.split('/').filter(Boolean).join('.') || '(root)',
        message: v.message ?? v.keyword,
      }));
      return reply.code(400).send({
        error: `invalid ${err.validationContext ?? 'request'}: ${issues.map((i) => `${i.path}: ${i.message}`).join('; ')}`,
        issues,
      });
    }
    if (err instanceof QueueUnavailableError) {
      req.log.warn({ err: err.message }, 'queue unavailable');
      return reply
        .code(503)
        .header('retry-after', PRESSURE_RETRY_AFTER_S)
        .send({ error: `${err.message}; retry after ${PRESSURE_RETRY_AFTER_S} s` });
    }
    const status = err.statusCode ?? 500;
    if (status >= 500) {
      req.log.error({ err }, 'request failed');
      return reply.code(status).send({ error: 'internal error' });
    }
    // The body parser's refusals (malformed JSON, forbidden keys) concern the body as a whole.
    const bodyIssue = status === 400 && err.code?.startsWith('FST_ERR_CTP_') ? { issues: [{ path: '(root)', message: err.message }] } : {};
    return reply.code(status).send({ error: err.message, ...bodyIssue });
  });

  // Shed load first: a saturated event loop or an oversized process answers 503 before doing any work.
  await app.register(underPressure, {
    maxEventLoopDelay: http.maxEventLoopDelayMs,
    maxRssBytes: http.maxRssBytes,
    // Answered here: the plugin's default hands a 503 error to our handler, which hides every 5xx message.
    pressureHandler: (_req, reply, type, value) => {
      const measured = typeof value === 'number' ? ` ${Math.round(value)}` : '';
      void reply
        .code(503)
        .header('retry-after', PRESSURE_RETRY_AFTER_S)
        .send({ error: `service under pressure (${type}${measured} over its limit); retry after ${PRESSURE_RETRY_AFTER_S} s` });
    },
  });
  if (http.rateLimitPerMinute > 0) {
    await app.register(rateLimit, {
      max: http.rateLimitPerMinute,
      timeWindow: 60_000,
      // Per token when one is presented (digested: the bucket map holds no secrets), else per address.
      keyGenerator: (req) => {
        const token = bearerOf(req);
        return token ? `token:${createHash('sha256').update(token).digest('hex').slice(0, 32)}` : `ip:${req.ip}`;
      },
      errorResponseBuilder: (_req, ctx) =>
        Object.assign(new Error(`rate limit exceeded: ${ctx.max} requests per minute per token or address; retry in ${ctx.after}`), {
          statusCode: ctx.statusCode,
        }),
    });
  }
  app.addHook('onRequest', authHook(http));

  await app.register(swagger, {
    openapi: {
      info: { title: 'render-evidence', version: '0.1.0', description: 'Workload manifests in, schema-v2 evidence bundles out.' },
      components: { securitySchemes: { bearer: { type: 'http', scheme: 'bearer' } } },
    },
    transform: jsonSchemaTransform,
  });
  app.get('/openapi.json', { schema: { hide: true } }, async () => app.swagger());

  await app.register(workloadRoutes, deps);
  await app.register(jobRoutes, deps);
  await app.register(bundleRoutes, deps);
  await app.register(baselineRoutes, deps);
  await app.register(eventRoutes, deps);
  await app.register(healthRoutes, deps);
  await app.register(workerRoutes, deps);
  await app.register(metricsRoutes, deps);
  await app.register(dashboardRoutes, deps);
  return app;
}
