import type { Skill } from '../schemas/skill.js';
import { AuroraProbeGraph } from './aurora-probe/params.js';
import { AuroraGraph } from './aurora-slab/params.js';
import { FluidFireGraph } from './fluid-fire/params.js';
import { GtaoGraph } from './gtao/params.js';
import { HologramGraph } from './hologram/params.js';
import { LensFlareGraph } from './lens-flare/params.js';
import { MaterialAtlasGraph } from './material-atlas/params.js';
import { MaterialColorGraph } from './material-color/params.js';
import { MaterialInstancesGraph } from './material-instances/params.js';
import { MaterialLayersGraph } from './material-layers/params.js';
import { MaterialLeasesGraph } from './material-leases/params.js';
import { MaterialLedgerGraph } from './material-ledger/params.js';
import { MaterialPhysicsGraph } from './material-physics/params.js';
import { MaterialPlateGraph } from './material-plate/params.js';
import { MaterialProbeGraph } from './material-probe/params.js';
import { MaterialSlotsGraph } from './material-slots/params.js';
import { MaterialTerrainGraph } from './material-terrain/params.js';
import { ModuleGraph } from './module/params.js';
import { ReentryGraph } from './reentry/params.js';
import { SparkPoolGraph } from './spark-pool/params.js';

/**
 * Every shipped mechanism, once: its parameter schema (whose `kind` literal names it) and the skill
 * it belongs to. The manifest's graph union, its skill table and parameter-name check derive from
 * this list; the page's builders (pages.ts) and the metrics table (metrics.ts) are typed by its kinds,
 * so a kind without its builder or its metrics does not compile. A user's `module` belongs to no
 * skill of its own (null): its manifest names the skill it claims under.
 */
export const MECHANISMS = [
  { graph: MaterialPlateGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialProbeGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialColorGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialLedgerGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialInstancesGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialTerrainGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialAtlasGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialPhysicsGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialSlotsGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialLayersGraph, skill: 'threejs-procedural-materials' },
  { graph: MaterialLeasesGraph, skill: 'threejs-procedural-materials' },
  { graph: GtaoGraph, skill: 'threejs-ambient-contact-shading' },
  { graph: AuroraGraph, skill: 'threejs-procedural-vfx' },
  { graph: AuroraProbeGraph, skill: 'threejs-procedural-vfx' },
  { graph: LensFlareGraph, skill: 'threejs-procedural-vfx' },
  { graph: HologramGraph, skill: 'threejs-procedural-vfx' },
  { graph: SparkPoolGraph, skill: 'threejs-procedural-vfx' },
  { graph: FluidFireGraph, skill: 'threejs-procedural-vfx' },
  { graph: ReentryGraph, skill: 'threejs-procedural-vfx' },
  { graph: ModuleGraph, skill: null },
] as const satisfies readonly { graph: unknown; skill: Skill | null }[];

type Mechanisms = typeof MECHANISMS;
export type MechanismKind = Mechanisms[number]['graph']['shape']['kind']['value'];
/** The parameter schemas as a tuple, in registry order (what a discriminated union takes). */
type GraphsOf<T extends readonly unknown[]> = { -readonly [I in keyof T]: T[I] extends { graph: infer G } ? G : never };
export type MechanismGraphs = GraphsOf<Mechanisms>;

export const MECHANISM_GRAPHS = MECHANISMS.map((m) => m.graph) as unknown as MechanismGraphs;
export const kindOf = (m: Mechanisms[number]): MechanismKind => m.graph.shape.kind.value;
