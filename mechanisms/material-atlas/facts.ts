/** Facts the material-atlas page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_ATLAS_FACTS = {
  atlasTilesPerSide: 'built.atlas.tiles-per-side',
} as const;
