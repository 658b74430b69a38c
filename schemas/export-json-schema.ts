import { mkdir, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { z } from 'zod';
import { ClaimsLedger } from './claims-ledger.js';
import { EvidenceManifest } from './evidence-manifest.js';
import { WorkloadManifest } from './manifest.js';
import { RunResults } from './run-results.js';

/** JSON Schema files generated from the zod schemas: never written by hand. */
export const JSON_SCHEMAS = {
  'workload-manifest.schema.json': WorkloadManifest,
  'evidence-manifest.schema.json': EvidenceManifest,
  'run-results.schema.json': RunResults,
  'claims-ledger.schema.json': ClaimsLedger,
} as const;

export function jsonSchemaOf(schema: z.ZodType, title: string): Record<string, unknown> {
  // Refinements (cross-field rules) cannot be expressed in JSON Schema; zod still enforces them.
  return { title, ...z.toJSONSchema(schema, { target: 'draft-2020-12', unrepresentable: 'any', io: 'input' }) };
}

async function main(): Promise<void> {
  // `npm run build` runs this from the package root.
  const dir = path.resolve('schemas', 'json');
  await mkdir(dir, { recursive: true });
  for (const [file, schema] of Object.entries(JSON_SCHEMAS)) {
    await writeFile(path.join(dir, file), `${JSON.stringify(jsonSchemaOf(schema, file.replace('.schema.json', '')), null, 2)}\n`);
  }
}

if (import.meta.url === `file://${process.argv[1]}`) await main();
