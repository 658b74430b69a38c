import type { WebGPURenderer } from 'three/webgpu';
import type { PlannedArm } from '../../../schemas/arm-plan.js';
import { buildAuroraSlab } from './aurora-slab.js';
import { buildGtao } from './gtao.js';
import { buildMaterialPlate } from './material-plate.js';
import type { ArmOf, BuiltArm } from './types.js';

/** One builder per mechanism; the arm's graph kind picks it. */
export function buildArm(renderer: WebGPURenderer, arm: PlannedArm): BuiltArm {
  switch (arm.graph.kind) {
    case 'material-plate':
      return buildMaterialPlate(renderer, arm as ArmOf<'material-plate'>);
    case 'gtao':
      return buildGtao(renderer, arm as ArmOf<'gtao'>);
    case 'aurora-slab':
      return buildAuroraSlab(renderer, arm as ArmOf<'aurora-slab'>);
  }
}
