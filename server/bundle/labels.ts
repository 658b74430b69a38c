import { type LabelledNumber, labelled, type NumberLabel } from '../../schemas/labelled.js';

/** Shorthands for the labelled numbers bundle files are made of. */
export const measured = (value: number, unit: string, source: string): LabelledNumber => labelled(value, unit, 'Measured', source);
export const num = (value: number, unit: string, label: NumberLabel, source: string): LabelledNumber =>
  labelled(value, unit, label, source);
/** A labelled number only when the value is finite: absent beats a fake zero. */
export const ifFinite = <K extends string>(
  key: K,
  value: number,
  make: (v: number) => LabelledNumber,
): Partial<Record<K, LabelledNumber>> => (Number.isFinite(value) ? ({ [key]: make(value) } as Record<K, LabelledNumber>) : {});
export const json = (value: unknown) => Buffer.from(`${JSON.stringify(value, null, 2)}\n`);
