/**
 * Authored response bundles of the coast identities, in semantic-id order; adjacent identities
 * differ in colour and roughness. Pure data, shared by the page that builds them and the metrics
 * that hold the readbacks to them.
 */
export const TERRAIN_IDENTITIES = [
  { id: 'grass', colour: [0.09, 0.16, 0.04], roughness: 0.8, metalness: 0, wetness: 0, normalStrength: 1 },
  { id: 'cliff-rock', colour: [0.22, 0.2, 0.18], roughness: 0.6, metalness: 0, wetness: 0, normalStrength: 1.6 },
  { id: 'dry-sand', colour: [0.55, 0.45, 0.3], roughness: 0.95, metalness: 0, wetness: 0, normalStrength: 0.6 },
  { id: 'wet-sand', colour: [0.3, 0.24, 0.16], roughness: 0.3, metalness: 0, wetness: 0.8, normalStrength: 0.4 },
  { id: 'submerged-sand', colour: [0.2, 0.17, 0.12], roughness: 0.5, metalness: 0, wetness: 1, normalStrength: 0.3 },
  { id: 'reef', colour: [0.28, 0.12, 0.16], roughness: 0.75, metalness: 0, wetness: 1, normalStrength: 1.2 },
] as const;

/** Macro colour variation of grass from moisture: its colour is the bundle's times a factor in this range (Authored). */
export const GRASS_MOISTURE_RANGE = [0.9, 1.1] as const;
