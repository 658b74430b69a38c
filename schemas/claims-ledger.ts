import { z } from 'zod';
import { Decision } from './decision.js';
import { Slug } from './labelled.js';
import { Skill } from './manifest.js';

/** What sort of statement a seed makes; the kind decides what evidence can answer it. */
export const ClaimKind = z.enum([
  'numeric-formula',
  'identity-contract',
  'decision-table-row',
  'budget',
  'named-mistake',
  'required-diagnostic-view',
  'tier',
  'signature',
]);
export type ClaimKind = z.infer<typeof ClaimKind>;

/** A gate of a shipped workload: the workload's manifest id and the gate's id in it. */
export const GateRef = z.strictObject({ workload: Slug, gate: Slug });
export type GateRef = z.infer<typeof GateRef>;

/**
 * A named mistake built on purpose: the shipped workload with these graph parameters changed
 * (or features replaced) must make the named gate FAIL while it passes as shipped.
 */
export const BrokenVariant = z.strictObject({
  workload: Slug,
  graph: z.record(z.string(), z.union([z.string(), z.number(), z.boolean()])),
  features: z.array(z.string()).optional(),
  gate: Slug,
});
export type BrokenVariant = z.infer<typeof BrokenVariant>;

/**
 * A hard gate that is a refusal, not a measured gate: the test (a file of the repository) asserts
 * that the product refuses the condition with this error text.
 */
export const Refusal = z.strictObject({ test: z.string().regex(/^tests\/[a-z0-9/._-]+\.test\.ts$/), error: z.string().min(8) });

const common = {
  id: Slug,
  /** The seed's own words, shortened; never paraphrased into a stronger claim. */
  quote: z.string().min(3).max(400),
  /** The seed section the quote stands in. */
  section: z.string().min(1).max(120),
  kind: ClaimKind,
  /** Why these gates answer the claim, or what they leave open; optional. */
  note: z.string().max(400).optional(),
};

export const GatedClaim = z.strictObject({
  ...common,
  status: z.literal('gated'),
  gates: z.array(GateRef).default([]),
  refusals: z.array(Refusal).optional(),
  /** For a named mistake: the broken variant whose gate fails. */
  brokenVariant: BrokenVariant.optional(),
  /** For a decision table: its rows, whose first admissible one a folder run computes. */
  decision: Decision.optional(),
});

/** Gated, but decided only on a hardware adapter: each gate's workload declares `requires: { adapterClass: "hardware" }`. */
export const HardwareOnlyClaim = z.strictObject({
  ...common,
  status: z.literal('hardware-only'),
  gates: z.array(GateRef).min(1),
  decision: Decision.optional(),
});

export const NotGatedClaim = z.strictObject({
  ...common,
  status: z.literal('not-gated'),
  reason: z.string().min(10).max(400),
});

export const Claim = z.discriminatedUnion('status', [GatedClaim, HardwareOnlyClaim, NotGatedClaim]).superRefine((c, ctx) => {
  if (c.status !== 'gated') return;
  if (c.gates.length === 0 && !c.refusals?.length && !c.decision)
    ctx.addIssue({ code: 'custom', path: ['gates'], message: 'a gated claim names at least one gate, refusal or decision' });
  if (c.kind === 'named-mistake' && !c.brokenVariant)
    ctx.addIssue({ code: 'custom', path: ['brokenVariant'], message: 'a gated named mistake names the broken variant whose gate fails' });
});
export type Claim = z.infer<typeof Claim>;
export type ClaimStatus = Claim['status'];

export const ClaimsLedger = z
  .strictObject({
    ledgerVersion: z.literal(1),
    skill: Skill,
    /** The seed the claims are read from, relative to the repository's parent folder. */
    seed: z.string().min(1),
    /**
     * `complete`: every testable claim of the seed is listed, so every gate of the skill's
     * workloads must answer one; `partial`: entries are still being read from the seed.
     */
    coverage: z.enum(['complete', 'partial']),
    claims: z.array(Claim),
  })
  .superRefine((l, ctx) => {
    const seen = new Set<string>();
    l.claims.forEach((c, i) => {
      if (seen.has(c.id)) ctx.addIssue({ code: 'custom', path: ['claims', i, 'id'], message: `duplicate claim id ${c.id}` });
      seen.add(c.id);
    });
    if (l.coverage === 'complete' && l.claims.length === 0)
      ctx.addIssue({ code: 'custom', path: ['claims'], message: "a complete ledger lists the seed's claims" });
  });
export type ClaimsLedger = z.infer<typeof ClaimsLedger>;

/** How many claims stand in each status. */
export function coverageCounts(ledger: ClaimsLedger): Record<ClaimStatus, number> & { total: number } {
  const n = (s: ClaimStatus) => ledger.claims.filter((c) => c.status === s).length;
  return { gated: n('gated'), 'hardware-only': n('hardware-only'), 'not-gated': n('not-gated'), total: ledger.claims.length };
}

/** Every gate a claim names, its broken variant's and its decision rows' gates included. */
export function gatesOf(claim: Claim): GateRef[] {
  if (claim.status === 'not-gated') return [];
  return [...claim.gates, ...brokenVariantGates(claim), ...decisionGates(claim)];
}

function brokenVariantGates(claim: Claim): GateRef[] {
  return claim.status === 'gated' && claim.brokenVariant
    ? [{ workload: claim.brokenVariant.workload, gate: claim.brokenVariant.gate }]
    : [];
}

/** The gates a claim's decision rows read: acceptance and disqualifiers. */
export function decisionGates(claim: Claim): GateRef[] {
  if (claim.status === 'not-gated' || !claim.decision) return [];
  return claim.decision.rows.flatMap((r) => [...r.gates, ...(r.disqualifiedBy ?? [])].map((gate) => ({ workload: r.workload, gate })));
}
