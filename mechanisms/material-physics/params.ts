import { z } from 'zod';
import { Slug } from '../../schemas/labelled.js';
import { int, real, vec3Of } from '../../schemas/param-ranges.js';
import { PHYSICS_PROPERTIES } from './facts.js';

export const PhysicsProperty = z.enum(PHYSICS_PROPERTIES);
export type PhysicsProperty = z.infer<typeof PhysicsProperty>;

/** A PhysicsMaterialRegistry record: constitutive model, SI units, validity, uncertainty, provenance, version, combine rule. */
export const PhysicsRecord = z.strictObject({
  id: Slug,
  version: int(1, 1_000_000),
  model: z.string().min(1),
  units: z.literal('SI'),
  /** Impact speeds (m/s) over which the restitution value is valid. */
  validImpactSpeedMps: z.tuple([real(0, 1e3), real(0, 1e3)]),
  /** Relative uncertainty of the stated properties. */
  uncertainty: real(0, 1),
  provenance: z.string().min(1),
  /** How a pair without its own law combines the two records' restitution. */
  combineRule: z.enum(['min', 'max', 'average', 'multiply']),
  properties: z.strictObject({
    density: real(1, 3e4).optional(),
    staticFriction: real(0, 10).optional(),
    dynamicFriction: real(0, 10).optional(),
    restitution: real(0, 1).optional(),
    /** Normal contact damping, N s/m. */
    normalDamping: real(0, 1e6).optional(),
  }),
  omitted: z.array(PhysicsProperty).max(PHYSICS_PROPERTIES.length),
});
export type PhysicsRecord = z.infer<typeof PhysicsRecord>;

/** A semantic surface slot bound to a render response bundle and, independently, to a physics material. */
export const SurfaceSlot = z.strictObject({
  responseBundleId: Slug,
  physicsMaterialId: Slug,
  colour: vec3Of(0, 1),
  roughness: real(0, 1),
  metalness: z.union([z.literal(0), z.literal(1)]),
});
export type SurfaceSlot = z.infer<typeof SurfaceSlot>;

/** An explicit pair law: restitution of the (unordered) pair a, b. */
export const PairLaw = z.strictObject({ a: Slug, b: Slug, law: z.literal('restitution'), restitution: real(0, 1) });
export type PairLaw = z.infer<typeof PairLaw>;

/**
 * The material / physics boundary: render surfaces with their response bundles, collider proxies
 * with their PhysicsMaterialId and registry record, a shader state change (wet: darker and shinier)
 * and a quality transition (full to budgeted render tier), and the contact solve of every ordered
 * slot pair from the canonical pair lookup.
 */
export const MaterialPhysicsGraph = z.strictObject({
  kind: z.literal('material-physics'),
  slots: z.array(SurfaceSlot).min(2).max(6),
  physicsMaterials: z.array(PhysicsRecord).min(1).max(8),
  pairLaws: z.array(PairLaw).max(16),
  impactSpeedMps: real(0.01, 100),
  probeMassKg: real(1e-3, 1e4),
  /** The wet shader state: base colour times colourScale and this roughness (render only). */
  wetShaderState: z.strictObject({ colourScale: real(0, 1), roughness: real(0, 1) }),
  /**
   * Where the collider's physics comes from: the registry by its bound id (`registry`), or a known
   * mistake: `pbr` (properties inferred from the render material's roughness and colour), `render-lod`
   * (the id read through the current render LOD's material).
   */
  physicsSource: z.enum(['registry', 'pbr', 'render-lod']).default('registry'),
  /** Known mistakes: one id derived from the other (`physics-from-response`, `response-from-physics`). */
  idDerivation: z.enum(['independent', 'physics-from-response', 'response-from-physics']).default('independent'),
  /** Known mistake `fabricated`: plausible constants filled in for the properties a record omits. */
  unsupportedProperties: z.enum(['omitted', 'fabricated']).default('omitted'),
  /** Known mistake `coefficients-only`: colliders carry bare coefficients without model, units, validity, uncertainty, provenance, version, combine rule. */
  recordForm: z.enum(['declared', 'coefficients-only']).default('declared'),
  /** Known mistake `contact-order`: the pair key in contact order instead of the canonical sorted id/version key. */
  pairKey: z.enum(['canonical', 'contact-order']).default('canonical'),
  /** Known mistake `restitution-plus-damping`: the records' damping stacked on top of the selected restitution law. */
  pairLawSelection: z.enum(['one-law', 'restitution-plus-damping']).default('one-law'),
});
