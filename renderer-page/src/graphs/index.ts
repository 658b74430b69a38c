import type { WebGPURenderer } from 'three/webgpu';
import type { PlannedArm } from '../../../schemas/arm-plan.js';
import { buildAuroraProbe } from './aurora-probe.js';
import { buildAuroraSlab } from './aurora-slab.js';
import { buildFluidFire } from './fluid-fire.js';
import { buildGtao } from './gtao.js';
import { buildHologram } from './hologram.js';
import { buildLensFlare } from './lens-flare.js';
import { buildMaterialAtlas } from './material-atlas.js';
import { buildMaterialColor } from './material-color.js';
import { buildMaterialInstances } from './material-instances.js';
import { buildMaterialLedger } from './material-ledger.js';
import { buildMaterialPlate } from './material-plate.js';
import { buildMaterialProbe } from './material-probe.js';
import { buildMaterialTerrain } from './material-terrain.js';
import { buildModule } from './module.js';
import { buildSparkPool } from './spark-pool.js';
import type { ArmOf, BuiltArm } from './types.js';

/** One builder per mechanism; the arm's graph kind picks it. */
export function buildArm(renderer: WebGPURenderer, arm: PlannedArm): BuiltArm {
  switch (arm.graph.kind) {
    case 'material-plate':
      return buildMaterialPlate(renderer, arm as ArmOf<'material-plate'>);
    case 'material-probe':
      return buildMaterialProbe(renderer, arm as ArmOf<'material-probe'>);
    case 'material-color':
      return buildMaterialColor(renderer, arm as ArmOf<'material-color'>);
    case 'material-ledger':
      return buildMaterialLedger(renderer, arm as ArmOf<'material-ledger'>);
    case 'material-instances':
      return buildMaterialInstances(renderer, arm as ArmOf<'material-instances'>);
    case 'material-atlas':
      return buildMaterialAtlas(renderer, arm as ArmOf<'material-atlas'>);
    case 'material-terrain':
      return buildMaterialTerrain(renderer, arm as ArmOf<'material-terrain'>);
    case 'gtao':
      return buildGtao(renderer, arm as ArmOf<'gtao'>);
    case 'aurora-slab':
      return buildAuroraSlab(renderer, arm as ArmOf<'aurora-slab'>);
    case 'aurora-probe':
      return buildAuroraProbe(renderer, arm as ArmOf<'aurora-probe'>);
    case 'lens-flare':
      return buildLensFlare(renderer, arm as ArmOf<'lens-flare'>);
    case 'hologram':
      return buildHologram(renderer, arm as ArmOf<'hologram'>);
    case 'fluid-fire':
      return buildFluidFire(renderer, arm as ArmOf<'fluid-fire'>);
    case 'spark-pool':
      return buildSparkPool(renderer, arm as ArmOf<'spark-pool'>);
    case 'module':
      return buildModule(renderer, arm as ArmOf<'module'>);
  }
}
