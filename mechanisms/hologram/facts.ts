/** Facts the hologram page reads from its built objects, under the keys its metrics read them by. */
export const HOLOGRAM_FACTS = {
  hologramShapes: 'built.hologram-shapes',
  sweepMaxY: 'built.sweep-max-y',
  sweepMinY: 'built.sweep-min-y',
} as const;
