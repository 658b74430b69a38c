/** A rule on one pipeline fact (see page/drawn-objects.ts pipelineFacts): the fact's key and its test. */
export type PipelineRule = [key: string, holds: (v: number) => boolean];

export const is = (want: number) => (v: number) => v === want;

/**
 * The rules each of a mesh's recorded render-object pipelines breaks (`<prefix>.pass-<k>.<key>`, k
 * below `count`), as `pass <k> <key>`; undefined when there is no pass or one was not recorded.
 */
export function pipelineViolations(
  facts: Record<string, number>,
  prefix: string,
  count: number,
  rules: PipelineRule[],
): string[] | undefined {
  const passes = Array.from({ length: count }, (_, k) => `${prefix}.pass-${k}`);
  if (!passes.length || passes.some((p) => facts[`${p}.pipeline-recorded`] === undefined)) return undefined;
  return passes.flatMap((p, k) => rules.filter(([key, holds]) => !holds(facts[`${p}.${key}`] ?? NaN)).map(([key]) => `pass ${k} ${key}`));
}
