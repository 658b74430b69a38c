import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { Ajv2020, type ValidateFunction } from 'ajv/dist/2020.js';
import addFormatsModule from 'ajv-formats';

const addFormats = addFormatsModule as unknown as (ajv: Ajv2020) => void;

/** A validator for one JSON Schema file exported from zod at build time (schemas/json/), compiled on its first use. */
export function jsonSchemaValidator(file: string): (value: unknown) => Promise<string[]> {
  let compiled: Promise<ValidateFunction> | undefined;
  const compile = async () => {
    const schema = JSON.parse(await readFile(path.resolve('schemas/json', file), 'utf8')) as Record<string, unknown>;
    const ajv = new Ajv2020({ strict: false, allErrors: true });
    addFormats(ajv);
    return ajv.compile(schema);
  };
  return async (value) => {
    compiled ??= compile();
    const validate = await compiled;
    return validate(value) ? [] : (validate.errors ?? []).map((e) => `${e.instancePath} ${e.message ?? ''}`);
  };
}

/** Validate a parsed envelope against the JSON Schema file exported from zod at build time. */
export const validateWithExportedSchema = jsonSchemaValidator('evidence-manifest.schema.json');

const LABELS = new Set(['Authored', 'Derived', 'Measured', 'Gated']);

/** Paths of numbers that are not the `value` of a labelled number (schemaVersion excepted). */
export function unlabelledNumbers(node: unknown, at = '$'): string[] {
  if (typeof node === 'number') return [at];
  if (Array.isArray(node)) return node.flatMap((v, i) => unlabelledNumbers(v, `${at}[${i}]`));
  if (node && typeof node === 'object') {
    const o = node as Record<string, unknown>;
    const isLabelled =
      typeof o.value === 'number' &&
      typeof o.unit === 'string' &&
      o.unit !== '' &&
      typeof o.source === 'string' &&
      o.source !== '' &&
      LABELS.has(o.label as string);
    return Object.entries(o).flatMap(([k, v]) => {
      if (k === 'schemaVersion' && v === 2) return [];
      if (isLabelled && k === 'value') return [];
      return unlabelledNumbers(v, `${at}.${k}`);
    });
  }
  return [];
}
