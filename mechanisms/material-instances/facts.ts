/** Facts the material-instances page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_INSTANCES_FACTS = {
  casterDrawCalls: 'built.caster-draw-calls',
  casterMaterials: 'built.caster-materials',
  casterObjects: 'built.caster-objects',
  casterPipelines: 'built.caster-pipelines',
  instances: 'built.instances',
} as const;
