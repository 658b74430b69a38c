/** Facts the material-probe page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_PROBE_FACTS = {
  grazingViewDeg: 'built.grazing-view-deg',
  viewAngleDeg: 'built.view-angle-deg',
  waterProbeIor: 'built.water-probe-ior',
} as const;
