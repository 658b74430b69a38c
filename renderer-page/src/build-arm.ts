import type { WebGPURenderer } from 'three/webgpu';
import { buildAuroraProbe } from '../../mechanisms/aurora-probe/page/build.js';
import { buildAuroraSlab } from '../../mechanisms/aurora-slab/page/build.js';
import { buildFluidFire } from '../../mechanisms/fluid-fire/page/build.js';
import { buildGtao } from '../../mechanisms/gtao/page/build.js';
import { buildHologram } from '../../mechanisms/hologram/page/build.js';
import { buildLensFlare } from '../../mechanisms/lens-flare/page/build.js';
import { buildMaterialAtlas } from '../../mechanisms/material-atlas/page/build.js';
import { buildMaterialColor } from '../../mechanisms/material-color/page/build.js';
import { buildMaterialInstances } from '../../mechanisms/material-instances/page/build.js';
import { buildMaterialLayers } from '../../mechanisms/material-layers/page/build.js';
import { buildMaterialLeases } from '../../mechanisms/material-leases/page/build.js';
import { buildMaterialLedger } from '../../mechanisms/material-ledger/page/build.js';
import { buildMaterialPhysics } from '../../mechanisms/material-physics/page/build.js';
import { buildMaterialPlate } from '../../mechanisms/material-plate/page/build.js';
import { buildMaterialProbe } from '../../mechanisms/material-probe/page/build.js';
import { buildMaterialSlots } from '../../mechanisms/material-slots/page/build.js';
import { buildMaterialTerrain } from '../../mechanisms/material-terrain/page/build.js';
import { buildModule } from '../../mechanisms/module/page/build.js';
import { buildReentry } from '../../mechanisms/reentry/page/build.js';
import type { MechanismKind } from '../../mechanisms/registry.js';
import { ownFrame } from '../../mechanisms/shared/page/node-frame.js';
import { reads } from '../../mechanisms/shared/page/read-views.js';
import { wrapDraws } from '../../mechanisms/shared/page/shared-draws.js';
import type { ArmBuilder, BuiltArm } from '../../mechanisms/shared/page/types.js';
import { buildSparkPool } from '../../mechanisms/spark-pool/page/build.js';
import type { PlannedArm } from '../../schemas/arm-plan.js';

/** One builder per registered mechanism: a kind without its builder, or a builder of another kind's arm, does not compile. */
const BUILDERS: { [K in MechanismKind]: ArmBuilder<K> } = {
  'material-plate': buildMaterialPlate,
  'material-probe': buildMaterialProbe,
  'material-color': buildMaterialColor,
  'material-ledger': buildMaterialLedger,
  'material-instances': buildMaterialInstances,
  'material-atlas': buildMaterialAtlas,
  'material-terrain': buildMaterialTerrain,
  'material-physics': buildMaterialPhysics,
  'material-slots': buildMaterialSlots,
  'material-layers': buildMaterialLayers,
  'material-leases': buildMaterialLeases,
  gtao: buildGtao,
  'aurora-slab': buildAuroraSlab,
  'aurora-probe': buildAuroraProbe,
  'lens-flare': buildLensFlare,
  hologram: buildHologram,
  'fluid-fire': buildFluidFire,
  'spark-pool': buildSparkPool,
  reentry: buildReentry,
  module: buildModule,
};

/**
 * The arm's graph kind picks its mechanism's builder. Every draw of the built arm is a node frame of
 * its own (ownFrame), wherever it is drawn: timed frames in a block, views in one task. The final
 * image's view stays the arm's draw, and a same-frame view still reads the frame of the arm's draw
 * just before it.
 */
export function buildArm(renderer: WebGPURenderer, arm: PlannedArm): BuiltArm {
  const built = (BUILDERS[arm.graph.kind] as ArmBuilder<MechanismKind>)(renderer, arm as Parameters<ArmBuilder<MechanismKind>>[1]);
  const draw = ownFrame(renderer, built.draw);
  // Views the plan takes from another arm, or does not read, are neither drawn nor read back (the builder still disposes them).
  const elsewhere = new Set(arm.viewsFrom?.views ?? []);
  const read = built.views.filter((v) => !elsewhere.has(v.name) && reads(arm, v.name));
  // An arm that builds none of the views its plan reads (a sweep's baseline of other features) reads its final image.
  const kept = read.length > 0 || !arm.readViews ? read : built.views.filter((v) => v.draw === built.draw);
  built.views = wrapDraws(
    kept,
    (d) => (d === built.draw ? draw : ownFrame(renderer, d)),
    (v) => v.sameFrame === true,
  );
  built.draw = draw;
  return built;
}
