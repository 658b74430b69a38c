/** The collider, render mesh and contact facts the material-physics page reads from its built objects, per state. */
export const PHYSICS_STATES = ['full', 'wet', 'budgeted'] as const;
export type PhysicsState = (typeof PHYSICS_STATES)[number];

/**
 * The physics properties a record may state; each one a record does not support is listed as omitted.
 * Here, not beside the zod schemas, because the page reads it and the page bundle carries no zod.
 */
export const PHYSICS_PROPERTIES = ['density', 'staticFriction', 'dynamicFriction', 'restitution', 'normalDamping'] as const;

export const PHYSICS_FACTS = {
  /** Index of the collider's PhysicsMaterialId in the manifest's registry, -1 when it names none. */
  colliderIndex: (s: PhysicsState, i: number) => `built.${s}.collider-${i}.physics-index`,
  colliderVersion: (s: PhysicsState, i: number) => `built.${s}.collider-${i}.version`,
  declaredFields: (s: PhysicsState, i: number) => `built.${s}.collider-${i}.declared-fields`,
  property: (s: PhysicsState, i: number, p: string) => `built.${s}.collider-${i}.property.${p}`,
  omitted: (s: PhysicsState, i: number, p: string) => `built.${s}.collider-${i}.omitted.${p}`,
  /** Index of the render mesh's MaterialResponseBundleId among the manifest slots' ids, -1 when it names none. */
  responseIndex: (s: PhysicsState, i: number) => `built.${s}.mesh-${i}.response-index`,
  rebound: (s: PhysicsState, i: number, j: number) => `built.${s}.contact-${i}-${j}.rebound-mps`,
  dissipated: (s: PhysicsState, i: number, j: number) => `built.${s}.contact-${i}-${j}.dissipated-j`,
} as const;
