/** Facts the material-plate page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_PLATE_FACTS = {
  wgslFragmentDerivativeOps: 'built.wgsl.fragment-derivative-ops',
  wgslFragmentDerivativesInControlFlow: 'built.wgsl.fragment-derivatives-in-control-flow',
  /** Perlin noise call sites in the plate's fragment WGSL: noise-field evaluations per fragment. */
  wgslFragmentNoiseCalls: 'built.wgsl.fragment-noise-calls',
} as const;
