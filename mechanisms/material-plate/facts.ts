/** Facts the material-plate page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_PLATE_FACTS = {
  wgslFragmentDerivativeOps: 'built.wgsl.fragment-derivative-ops',
  wgslFragmentDerivativesInControlFlow: 'built.wgsl.fragment-derivatives-in-control-flow',
} as const;
