/** Facts the material-ledger page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_LEDGER_FACTS = {
  declaredTextureLookups: 'built.declared-texture-lookups',
  geometryHasUv: 'built.geometry-has-uv',
  limitVertexStorageBuffers: 'built.limit.max-storage-buffers-in-vertex-stage',
  limitVertexStorageTextures: 'built.limit.max-storage-textures-in-vertex-stage',
  manualTaps: 'built.manual-taps',
  peakLiveBytes: 'built.memory.peak-live-bytes',
  projectionCount: 'built.projection-count',
  wgslFragmentSampleOps: 'built.wgsl.fragment-sample-ops',
} as const;
