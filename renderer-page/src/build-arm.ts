import type { WebGPURenderer } from 'three/webgpu';
import type { PlannedArm } from '../../schemas/arm-plan.js';
import { buildAuroraProbe } from '../../mechanisms/aurora-probe/page/build.js';
import { buildAuroraSlab } from '../../mechanisms/aurora-slab/page/build.js';
import { buildFluidFire } from '../../mechanisms/fluid-fire/page/build.js';
import { buildGtao } from '../../mechanisms/gtao/page/build.js';
import { buildHologram } from '../../mechanisms/hologram/page/build.js';
import { buildLensFlare } from '../../mechanisms/lens-flare/page/build.js';
import { buildMaterialAtlas } from '../../mechanisms/material-atlas/page/build.js';
import { buildMaterialColor } from '../../mechanisms/material-color/page/build.js';
import { buildMaterialInstances } from '../../mechanisms/material-instances/page/build.js';
import { buildMaterialLedger } from '../../mechanisms/material-ledger/page/build.js';
import { buildMaterialPlate } from '../../mechanisms/material-plate/page/build.js';
import { buildMaterialProbe } from '../../mechanisms/material-probe/page/build.js';
import { buildMaterialTerrain } from '../../mechanisms/material-terrain/page/build.js';
import { buildSparkPool } from '../../mechanisms/spark-pool/page/build.js';
import type { ArmOf, BuiltArm } from '../../mechanisms/shared/page/types.js';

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
  }
}
