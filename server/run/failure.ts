import { PageCallError } from '../browser/page-session.js';
import { MeasurementError } from './measure.js';

export type FailureKind =
  | 'invalid-manifest'
  | 'no-webgpu'
  | 'timeout'
  | 'device-lost'
  | 'browser-gone'
  | 'page-error'
  | 'protocol'
  | 'cancelled'
  | 'stalled'
  | 'internal';

/** A one-line reason and a kind for anything that stopped a run from being measured. */
export function failureOf(err: unknown): { kind: FailureKind; reason: string } {
  const message = (err instanceof Error ? err.message : String(err)).split('\n')[0]!;
  if (err instanceof MeasurementError)
    return { kind: 'invalid-manifest', reason: err.field ? `${err.field.join('.')}: ${message}` : message };
  if (err instanceof PageCallError) {
    if (/no WebGPU|WebGPU backend required/i.test(message)) return { kind: 'no-webgpu', reason: message };
    return { kind: err.kind, reason: message };
  }
  return { kind: 'internal', reason: message };
}

/**
 * Failures after which the browser is not trusted with the next job: it is gone, its device is, or a
 * page stopped answering (a wedged GPU process would wedge the next page too).
 */
export function leavesBrowserInDoubt(kind: FailureKind): boolean {
  return kind === 'browser-gone' || kind === 'device-lost' || kind === 'timeout';
}
