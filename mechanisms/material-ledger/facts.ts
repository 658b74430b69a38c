/** Facts the material-ledger page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_LEDGER_FACTS = {
  declaredTextureLookups: 'built.declared-texture-lookups',
  geometryHasUv: 'built.geometry-has-uv',
  manualTaps: 'built.manual-taps',
  projectionCount: 'built.projection-count',
  wgslFragmentSampleOps: 'built.wgsl.fragment-sample-ops',
} as const;
