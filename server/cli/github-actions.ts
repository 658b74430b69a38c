import { appendFile } from 'node:fs/promises';
import path from 'node:path';
import { regressionsOf, type WorkloadOutcome } from './reports.js';

// Workflow-command escaping as GitHub's toolkit does it (@actions/core, command.ts): the message
// escapes %, CR and LF; a property value also escapes : and , (they separate properties).
const escapeData = (s: string) => s.replace(/%/g, '%25').replace(/\r/g, '%0D').replace(/\n/g, '%0A');
const escapeProperty = (s: string) => escapeData(s).replace(/:/g, '%3A').replace(/,/g, '%2C');

function errorCommand(props: { file: string; title: string }, message: string): string {
  return `::error file=${escapeProperty(props.file)},title=${escapeProperty(props.title)}::${escapeData(message)}`;
}

/** One `::error` per failed gate (and per INSUFFICIENT_EVIDENCE under --strict), per workload not measured, and per regression, on the manifest file. */
export function annotations(outcomes: WorkloadOutcome[], strict: boolean, cwd = process.cwd()): string[] {
  const file = (f: string) => path.relative(cwd, path.resolve(cwd, f));
  const lines = outcomes.flatMap((o) =>
    o.kind === 'error'
      ? [errorCommand({ file: file(o.file), title: `${o.workloadId}: not measured` }, o.reason)]
      : o.gates
          .filter((g) => g.verdict === 'FAIL' || (strict && g.verdict === 'INSUFFICIENT_EVIDENCE'))
          .map((g) => errorCommand({ file: file(o.file), title: `${o.workloadId} / ${g.id}: ${g.verdict}` }, g.reason)),
  );
  for (const r of regressionsOf(outcomes))
    lines.push(
      errorCommand({ file: file(r.file), title: `${r.workloadId} / ${r.gate}: regressed` }, `against ${r.baselineBundleId}: ${r.reason}`),
    );
  return lines;
}

/** In a GitHub Actions job: the summary goes to the job summary page and failures become annotations. */
export async function reportToGitHub(env: NodeJS.ProcessEnv, summary: string, outcomes: WorkloadOutcome[], strict: boolean): Promise<void> {
  if (env.GITHUB_STEP_SUMMARY) await appendFile(env.GITHUB_STEP_SUMMARY, `${summary}\n`);
  if (env.GITHUB_ACTIONS === 'true') for (const line of annotations(outcomes, strict)) process.stdout.write(`${line}\n`);
}
