/** Facts the material-plate page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_PLATE_FACTS = {
  wgslFragmentDerivativeOps: 'built.wgsl.fragment-derivative-ops',
  wgslFragmentDerivativesInControlFlow: 'built.wgsl.fragment-derivatives-in-control-flow',
  /** Perlin noise call sites in the plate's fragment WGSL: noise-field evaluations per fragment. */
  wgslFragmentNoiseCalls: 'built.wgsl.fragment-noise-calls',
} as const;

/** Mip level the normal-mean texture's statistic is read at: each of its texels averages 4 x 4 level-0 texels. */
export const NORMAL_MIP_LEVEL = 2;
