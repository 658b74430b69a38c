import { createHash } from 'node:crypto';

/** JSON with object keys sorted at every level: the form every digest is taken over. */
export function canonicalJson(value: unknown): string {
  return JSON.stringify(value, (_key, v: unknown) => {
    if (v && typeof v === 'object' && !Array.isArray(v)) {
      return Object.fromEntries(Object.entries(v as Record<string, unknown>).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)));
    }
    return v;
  });
}

export type Sha256 = `sha256:${string}`;

export function sha256(data: string | Uint8Array): Sha256 {
  return `sha256:${createHash('sha256').update(data).digest('hex')}`;
}

export function digestOf(value: unknown): Sha256 {
  return sha256(canonicalJson(value));
}
