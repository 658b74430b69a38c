import { readdir, readFile } from 'node:fs/promises';
import path from 'node:path';
import { type BrokenVariant, type Claim, ClaimsLedger, coverageCounts, decisionGates, gatesOf } from '../../schemas/claims-ledger.js';
import { applyOverrides, type Skill, WorkloadManifest } from '../../schemas/manifest.js';
import { PROJECT_ROOT } from '../config.js';
import { effectiveGates } from '../gates/effective-gates.js';

/** The shipped ledgers, one `claims/<skill>.json` per skill. */
export const CLAIMS_DIR = path.join(PROJECT_ROOT, 'claims');

/** Every ledger in the folder, validated; a broken one is an error naming the file and the zod path. */
export async function loadLedgers(dir: string = CLAIMS_DIR): Promise<ClaimsLedger[]> {
  const files = (await readdir(dir)).filter((f) => f.endsWith('.json')).sort();
  const out: ClaimsLedger[] = [];
  for (const f of files) {
    const r = ClaimsLedger.safeParse(JSON.parse(await readFile(path.join(dir, f), 'utf8')));
    if (!r.success)
      throw new Error(`claims ledger ${f}: ${r.error.issues.map((i) => `${i.path.join('.') || '(root)'}: ${i.message}`).join('; ')}`);
    if (f !== `${r.data.skill}.json`)
      throw new Error(`claims ledger ${f}: a ledger of skill ${r.data.skill} is named ${r.data.skill}.json`);
    out.push(r.data);
  }
  return out;
}

/** A ledger's broken variant of a shipped workload: its graph overrides applied, its features (when it names them) instead of the workload's. */
export function brokenVariantOf(w: WorkloadManifest, b: BrokenVariant): unknown {
  const { graph, features } = applyOverrides(w.graph, b.features ? [] : w.features, b.graph);
  return { ...w, graph, features: b.features ?? features };
}

/**
 * What is wrong between a ledger and the shipped workloads: a claim naming a workload or gate
 * that does not exist, a hardware-only gate whose workload does not require hardware, a broken
 * variant that is no valid manifest, a refusal whose test does not assert its error, and (for a
 * complete ledger) a gate of the skill's workloads that answers no claim. A claim may name a gate
 * a declared extreme implies (`extreme-<id>-finite`); completeness asks only for the manifest's own
 * gates, since the implied ones answer the extremes' declaration, not a seed statement each.
 */
export function ledgerProblems(
  ledger: ClaimsLedger,
  workloads: WorkloadManifest[],
  testText: (file: string) => string | undefined,
): string[] {
  const problems: string[] = [];
  const byId = new Map(workloads.map((w) => [w.id, w]));
  const answered = new Set<string>();
  for (const claim of ledger.claims) {
    // A decision's rows run anywhere; only the claim's own gates say what needs hardware.
    const own = new Set(claim.status === 'not-gated' ? [] : claim.gates.map((g) => `${g.workload}/${g.gate}`));
    const rowGates = new Set(
      decisionGates(claim)
        .map((g) => `${g.workload}/${g.gate}`)
        .filter((k) => !own.has(k)),
    );
    for (const ref of gatesOf(claim)) {
      const w = byId.get(ref.workload);
      answered.add(`${ref.workload}/${ref.gate}`);
      if (!w) problems.push(`${claim.id}: no workload ${ref.workload}`);
      else if (w.skill !== ledger.skill) problems.push(`${claim.id}: workload ${ref.workload} belongs to ${w.skill}`);
      else if (!effectiveGates(w).some((g) => g.id === ref.gate))
        problems.push(`${claim.id}: workload ${ref.workload} has no gate ${ref.gate}`);
      else if (claim.status === 'hardware-only' && w.requires?.adapterClass !== 'hardware' && !rowGates.has(`${ref.workload}/${ref.gate}`))
        problems.push(`${claim.id}: hardware-only, but workload ${ref.workload} does not declare requires.adapterClass hardware`);
    }
    if (claim.status === 'gated' && claim.brokenVariant) {
      const b = claim.brokenVariant;
      const w = byId.get(b.workload);
      if (w) {
        const parsed = WorkloadManifest.safeParse(brokenVariantOf(w, b));
        if (!parsed.success)
          problems.push(
            `${claim.id}: broken variant of ${b.workload} is no valid manifest: ${parsed.error.issues.map((i) => `${i.path.join('.')}: ${i.message}`).join('; ')}`,
          );
      }
    }
    if (claim.status === 'gated') {
      for (const r of claim.refusals ?? []) {
        const text = testText(r.test);
        if (text === undefined) problems.push(`${claim.id}: refusal test ${r.test} does not exist`);
        else if (!text.includes(r.error)) problems.push(`${claim.id}: refusal test ${r.test} does not assert '${r.error}'`);
      }
    }
  }
  if (ledger.coverage === 'complete') {
    for (const w of workloads.filter((x) => x.skill === ledger.skill)) {
      for (const g of w.gates)
        if (!answered.has(`${w.id}/${g.id}`)) problems.push(`gate ${w.id}/${g.id} answers no claim of the ${ledger.skill} ledger`);
    }
  }
  return [...new Set(problems)];
}

/** The ledger for a skill, if one is shipped. */
export function ledgerOf(ledgers: ClaimsLedger[], skill: Skill): ClaimsLedger | undefined {
  return ledgers.find((l) => l.skill === skill);
}

/** The claims a workload's gates answer, each with the answering gates of that workload. */
export function claimsAnsweredBy(ledger: ClaimsLedger, workloadId: string): { claim: Claim; gates: string[] }[] {
  return ledger.claims.flatMap((claim) => {
    const gates = [
      ...new Set(
        gatesOf(claim)
          .filter((g) => g.workload === workloadId)
          .map((g) => g.gate),
      ),
    ];
    return gates.length ? [{ claim, gates }] : [];
  });
}

/** `gated 80 / hardware-only 12 / not-gated 9 of 101 (91% gated or hardware-only)`. */
export function coverageLine(ledger: ClaimsLedger): string {
  const c = coverageCounts(ledger);
  const share = c.total ? ` (${Math.round((100 * (c.gated + c['hardware-only'])) / c.total)}% gated or hardware-only)` : '';
  return `gated ${c.gated} / hardware-only ${c['hardware-only']} / not-gated ${c['not-gated']} of ${c.total}${share}${ledger.coverage === 'partial' ? ', ledger partial' : ''}`;
}
