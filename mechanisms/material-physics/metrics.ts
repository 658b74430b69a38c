import { coverage } from '../../server/image/material-measures.js';
import { views } from '../shared/material-common.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { PHYSICS_FACTS, PHYSICS_PROPERTIES, type PhysicsState } from './facts.js';
import { DECLARATION_FIELDS, pairRestitution } from './pair-law.js';

const KEYS = [
  'physics.collider-id-mismatches',
  'physics.response-id-mismatches',
  'physics.record-mismatches',
  'physics.records-undeclared',
  'physics.shader-state-physics-changes',
  'physics.quality-transition-physics-changes',
  'physics.pair-order-asymmetry',
  'physics.rebound-max-error',
  'physics.dissipated-work-max-error',
  'physics.wet-render-change',
];

/**
 * The material / physics boundary, from the colliders, surfaces and contact solves the page built,
 * against the Authored bindings, registry and pair laws of the manifest: ids bound independently,
 * records as registered (declared, nothing fabricated), physics unchanged by a shader state or a
 * quality transition, pair lookup independent of contact order, and one admissible law whose
 * rebound and dissipated work are Newton's restitution.
 */
export function materialPhysicsMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-physics') return;
  const f = primaryFacts(inputs);
  if (f['built.slot-count'] !== g.slots.length) {
    for (const k of KEYS) out.missing(k, `the page built ${f['built.slot-count'] ?? 'no'} slots, the manifest has ${g.slots.length}`);
    return;
  }
  const n = g.slots.length;
  const slots = [...g.slots.keys()];
  const registryIndex = (i: number) => g.physicsMaterials.findIndex((r) => r.id === g.slots[i]!.physicsMaterialId);
  const src = (what: string) => `${what}, read from the built colliders and surfaces of ${n} slots, ${inputs.adapter}`;

  const idMiss = slots.filter((i) => f[PHYSICS_FACTS.colliderIndex('full', i)] !== registryIndex(i));
  out.put(
    'physics.collider-id-mismatches',
    idMiss.length,
    'colliders',
    'Measured',
    src(`colliders whose PhysicsMaterialId is not the slot's Authored binding (slots ${idMiss.join(', ') || 'none'})`),
  );
  const rbMiss = slots.filter((i) => f[PHYSICS_FACTS.responseIndex('full', i)] !== i);
  out.put(
    'physics.response-id-mismatches',
    rbMiss.length,
    'surfaces',
    'Measured',
    src(`render surfaces whose MaterialResponseBundleId is not the slot's Authored binding (slots ${rbMiss.join(', ') || 'none'})`),
  );

  let recordMiss = 0;
  let undeclared = 0;
  for (const i of slots) {
    const r = g.physicsMaterials[registryIndex(i)];
    if ((f[PHYSICS_FACTS.declaredFields('full', i)] ?? 0) < DECLARATION_FIELDS.length) undeclared++;
    if (!r) {
      recordMiss++;
      continue;
    }
    if (f[PHYSICS_FACTS.colliderVersion('full', i)] !== r.version) recordMiss++;
    for (const p of PHYSICS_PROPERTIES) {
      const stated = r.properties[p];
      const built = f[PHYSICS_FACTS.property('full', i, p)];
      if (stated !== undefined ? built !== stated : built !== undefined) recordMiss++;
      if (r.omitted.includes(p) !== (f[PHYSICS_FACTS.omitted('full', i, p)] === 1)) recordMiss++;
    }
  }
  out.put(
    'physics.record-mismatches',
    recordMiss,
    'fields',
    'Measured',
    src(
      'collider record fields (version, each property stated, omitted or absent) that differ from the Authored registry record of the slot; an omitted property given a value counts',
    ),
  );
  out.put(
    'physics.records-undeclared',
    undeclared,
    'colliders',
    'Measured',
    src(`colliders whose record lacks any of ${DECLARATION_FIELDS.join(', ')}`),
  );

  const physicsKeys = (s: PhysicsState) =>
    slots.flatMap((i) => [
      PHYSICS_FACTS.colliderIndex(s, i),
      PHYSICS_FACTS.colliderVersion(s, i),
      ...PHYSICS_PROPERTIES.map((p) => PHYSICS_FACTS.property(s, i, p)),
      ...slots.map((j) => PHYSICS_FACTS.rebound(s, i, j)),
    ]);
  const changes = (s: PhysicsState) => {
    const full = physicsKeys('full');
    return physicsKeys(s).filter((k, x) => f[k] !== f[full[x]!]).length;
  };
  out.put(
    'physics.shader-state-physics-changes',
    changes('wet'),
    'facts',
    'Measured',
    src('collider ids, versions, properties and contact rebounds that differ between the full and the wet (darker, shinier) shader state'),
  );
  out.put(
    'physics.quality-transition-physics-changes',
    changes('budgeted'),
    'facts',
    'Measured',
    src('collider ids, versions, properties and contact rebounds that differ between the full and the budgeted render tier'),
  );

  const v = g.impactSpeedMps;
  const m = g.probeMassKg;
  let asym = 0;
  let reboundErr = 0;
  let workErr = 0;
  const unresolved: string[] = [];
  for (const i of slots)
    for (const j of slots) {
      const rebound = f[PHYSICS_FACTS.rebound('full', i, j)];
      const back = f[PHYSICS_FACTS.rebound('full', j, i)];
      if (rebound !== undefined && back !== undefined) asym = Math.max(asym, Math.abs(rebound - back));
      const rec = (k: number) => g.physicsMaterials[registryIndex(k)] ?? { id: g.slots[k]!.physicsMaterialId, properties: {} };
      const e = pairRestitution(rec(i), rec(j), g.pairLaws, g.physicsMaterials, 'canonical');
      if (e === undefined) continue;
      const work = f[PHYSICS_FACTS.dissipated('full', i, j)];
      if (rebound === undefined || work === undefined) {
        unresolved.push(`${i}-${j}`);
        continue;
      }
      reboundErr = Math.max(reboundErr, Math.abs(rebound - e * v));
      workErr = Math.max(workErr, Math.abs(work - (m * v * v * (1 - e * e)) / 2));
    }
  out.put(
    'physics.pair-order-asymmetry',
    asym,
    'm/s',
    'Measured',
    src(`max |rebound(i onto j) - rebound(j onto i)| over the ordered slot pairs solved`),
  );
  const why = `the contact solve left pairs ${unresolved.join(', ')} unresolved that the registry resolves`;
  const derived = `the Derived value of the one pair law the canonical lookup selects over the Authored registry and pair laws (explicit law, else the combine rule), v = ${v} m/s, m = ${m} kg`;
  if (unresolved.length) out.missing('physics.rebound-max-error', why);
  else out.put('physics.rebound-max-error', reboundErr, 'm/s', 'Measured', src(`max |solved rebound - e v| with e ${derived}`));
  if (unresolved.length) out.missing('physics.dissipated-work-max-error', why);
  else
    out.put(
      'physics.dissipated-work-max-error',
      workErr,
      'J',
      'Measured',
      src(`max |reported dissipated work - m v^2 (1 - e^2) / 2| (Newton's restitution) with e ${derived}`),
    );

  const hdr = views(inputs, ['full', 'wet']);
  if (typeof hdr === 'string') return out.missing('physics.wet-render-change', hdr);
  const [full, wet] = hdr;
  const covered = coverage(full!);
  let sum = 0;
  let px = 0;
  for (let p = 0; p < covered.length; p++) {
    if (!covered[p]) continue;
    for (let c = 0; c < 3; c++) sum += Math.abs(full!.data[p * full!.channels + c]! - wet!.data[p * wet!.channels + c]!);
    px++;
  }
  out.put(
    'physics.wet-render-change',
    px ? sum / (3 * px) : NaN,
    'linear radiance',
    'Measured',
    `mean |full - wet| per RGB channel of the lit readbacks over ${px} covered pixels: the shader state the physics must ignore did change the render, ${inputs.adapter}`,
  );
}
