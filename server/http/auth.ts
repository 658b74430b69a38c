import { createHash, timingSafeEqual } from 'node:crypto';
import type { FastifyReply, FastifyRequest } from 'fastify';

export interface AuthConfig {
  /** Needed by write routes (POST, PUT, PATCH, DELETE) when set; it also grants reads. */
  token?: string | undefined;
  /** Needed by read routes when set. */
  readToken?: string | undefined;
}

/** Routes that stay open whatever is configured: container health checks and the API description. */
const PUBLIC_PATHS = new Set(['/healthz', '/openapi.json']);
const WRITE_METHODS = new Set(['POST', 'PUT', 'PATCH', 'DELETE']);

export function bearerOf(req: FastifyRequest): string | undefined {
  const header = req.headers.authorization;
  const match = header === undefined ? null : /^Bearer\s+(\S+)\s*$/i.exec(header);
  return match?.[1];
}

const digest = (s: string) => createHash('sha256').update(s).digest();
/** Compared as digests so the comparison takes the same time whatever the length or content. */
const same = (given: string, expected: string) => timingSafeEqual(digest(given), digest(expected));

/** An onRequest hook: decided before the body is read, so an unauthorised client cannot make us parse it. */
export function authHook(config: AuthConfig) {
  return async (req: FastifyRequest, reply: FastifyReply) => {
    const path = req.url.split('?')[0]!;
    if (PUBLIC_PATHS.has(path)) return;
    const write = WRITE_METHODS.has(req.method);
    const accepted = write ? [config.token] : config.readToken ? [config.readToken, config.token] : [];
    const required = accepted.filter((t): t is string => t !== undefined);
    if (required.length === 0) return;
    const given = bearerOf(req);
    if (given !== undefined && required.some((t) => same(given, t))) return;
    return reply
      .code(401)
      .header('www-authenticate', 'Bearer')
      .send({
        error: `${given === undefined ? 'a' : 'a valid'} bearer token is required for ${write ? 'write' : 'read'} routes (Authorization: Bearer <token>)`,
      });
  };
}
