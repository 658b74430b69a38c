/** Facts the material-terrain page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_TERRAIN_FACTS = {
  fieldVersion: 'built.field-version',
  waterRestElevationM: 'built.water-rest-elevation-m',
  /** 1 when the built material's receivedShadowPositionNode is set (the seed leaves it null). */
  receivedShadowPositionSet: 'built.received-shadow-position-set',
} as const;
