import Fastify, { type FastifyBaseLogger, type FastifyInstance } from 'fastify';
import swagger from '@fastify/swagger';
import { hasZodFastifySchemaValidationErrors, jsonSchemaTransform, serializerCompiler, validatorCompiler, type ZodTypeProvider } from 'fastify-type-provider-zod';
import type { Logger } from 'pino';
import type { JobQueue } from '../queue/job-queue.js';
import type { RenderRuntime } from '../run/render-runtime.js';
import type { Store } from '../store/store.js';
import { bundleRoutes } from './routes/bundles.js';
import { dashboardRoutes } from './routes/dashboard.js';
import { healthRoutes } from './routes/health.js';
import { jobRoutes } from './routes/jobs.js';
import { workloadRoutes } from './routes/workloads.js';

export interface AppDeps {
  store: Store;
  queue: JobQueue;
  runtime: RenderRuntime;
  logger: Logger;
  token?: string;
}

/** Request bodies past this are refused with 413 before they are parsed. */
export const BODY_LIMIT_BYTES = 1024 * 1024;

export async function buildApp(deps: AppDeps): Promise<FastifyInstance> {
  const app = Fastify({ loggerInstance: deps.logger as FastifyBaseLogger, bodyLimit: BODY_LIMIT_BYTES }).withTypeProvider<ZodTypeProvider>();
  app.setValidatorCompiler(validatorCompiler);
  app.setSerializerCompiler(serializerCompiler);

  // Every 400 names the field (zod issue path) and the rule it broke.
  app.setErrorHandler((err, req, reply) => {
    if (hasZodFastifySchemaValidationErrors(err)) {
      const issues = err.validation.map((v) => ({ path: v.instancePath.split('/').filter(Boolean).join('.') || '(root)', message: v.message ?? v.keyword }));
      return reply.code(400).send({ error: `invalid ${err.validationContext ?? 'request'}: ${issues.map((i) => `${i.path}: ${i.message}`).join('; ')}`, issues });
    }
    const status = (err as { statusCode?: number }).statusCode ?? 500;
    if (status >= 500) req.log.error({ err }, 'request failed');
    return reply.code(status).send({ error: status >= 500 ? 'internal error' : (err as Error).message });
  });

  await app.register(swagger, {
    openapi: { info: { title: 'render-evidence', version: '0.1.0', description: 'Workload manifests in, schema-v2 evidence bundles out.' } },
    transform: jsonSchemaTransform,
  });
  app.get('/openapi.json', { schema: { hide: true } }, async () => app.swagger());

  await app.register(workloadRoutes, deps);
  await app.register(jobRoutes, deps);
  await app.register(bundleRoutes, deps);
  await app.register(healthRoutes, deps);
  await app.register(dashboardRoutes, deps);
  return app;
}
