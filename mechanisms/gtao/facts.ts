/** Facts the gtao page reads from its built objects, under the keys its metrics read them by. */
export const GTAO_FACTS = {
  gtaoDefaultResolutionScale: 'built.gtao-default-resolution-scale',
  gtaoNormalFromMrt: 'built.gtao-normal-from-mrt',
  gtaoResolutionScale: 'built.gtao-resolution-scale',
  gtaoSamples: 'built.gtao-samples',
  gtaoTemporalFiltering: 'built.gtao-temporal-filtering',
  outputTransforms: 'built.output-transforms',
  renderUnitsPerMeter: 'built.render-units-per-meter',
  sceneTraversals: 'built.scene-traversals',
  traaAfterCutNodeId: 'built.traa-after-cut-node-id',
  traaHistoryNodeId: 'built.traa-history-node-id',
  traaNodesCreated: 'built.traa-nodes-created',
  traaResolved: 'built.traa-resolved',
  transparentMaterials: 'built.transparent-materials',
  wgslDenoiseDepthReads: 'built.wgsl.denoise-depth-reads',
  wgslDenoiseFilteredSamples: 'built.wgsl.denoise-filtered-samples',
  wgslGtaoDepthReadSites: 'built.wgsl.gtao-depth-read-sites',
} as const;
