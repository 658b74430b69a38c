import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { FLUID_FIRE_FACTS } from './facts.js';
import { gridDims } from './grid.js';

const JACOBI = 5;
const BAKE = 1;
const PROJECT = 6;

/**
 * What the seed asks the fire to report (Diagnostics: render-grid and physics-grid dimensions,
 * raymarch steps, pressure-iteration count), each read from the renderer's own objects: the grids
 * as the velocity A and dye A textures were allocated, against the grids Derived from the world box
 * and voxel counts; the raymarch's step count as the bound of its loop in the generated fragment
 * WGSL; the pressure iterations as the Jacobi dispatches of the first recorded step.
 */
export function reportMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') return;
  const f = primaryFacts(inputs);

  const declared = { physics: gridDims(g.worldSize, g.physicsVoxels), render: gridDims(g.worldSize, g.renderVoxels) };
  const allocated = (prefix: string) => [0, 1, 2].map((a) => f[`${prefix}${'xyz'[a]}`]);
  const physics = allocated(FLUID_FIRE_FACTS.physicsGrid);
  const render = allocated(FLUID_FIRE_FACTS.renderGrid);
  if ([...physics, ...render].some((v) => v === undefined))
    out.missing('fluid.reported-grid-mismatches', 'the page reported no grid textures');
  else {
    const wrong =
      [0, 1, 2].filter((a) => physics[a] !== declared.physics[a]).length + [0, 1, 2].filter((a) => render[a] !== declared.render[a]).length;
    out.put(
      'fluid.reported-grid-mismatches',
      wrong,
      'axes',
      'Measured',
      `axes where the allocated velocity A (${physics.join(' x ')}) or dye A (${render.join(' x ')}) texture differs from the physics (${declared.physics.join(' x ')}) or render (${declared.render.join(' x ')}) grid Derived from the world box ${g.worldSize.join(' x ')} m and ${g.physicsVoxels} / ${g.renderVoxels} voxels on its longest axis`,
    );
  }

  const loops = f[FLUID_FIRE_FACTS.raymarchLoops];
  const bound = f[FLUID_FIRE_FACTS.raymarchLoopBound];
  if (loops !== 1 || bound === undefined)
    out.missing(
      'fluid.raymarch-steps',
      `the raymarch's generated fragment WGSL has ${loops ?? 'no recorded'} constant-bound loops, not one`,
    );
  else
    out.put(
      'fluid.raymarch-steps',
      bound,
      'steps',
      'Measured',
      "the bound of the raymarch's step loop in the fragment WGSL three generated for it",
    );

  const n = f['built.fluid.dispatches'];
  if (n === undefined) return out.missing('fluid.pressure-iterations', 'the page recorded no dispatches');
  const kernels = Array.from({ length: n }, (_, i) => f[`built.fluid.dispatch.${i}.kernel`] ?? -1);
  const bake = kernels.indexOf(BAKE);
  const project = kernels.indexOf(PROJECT, bake + 1);
  if (bake < 0 || project < 0)
    return out.missing('fluid.pressure-iterations', 'no bake followed by a projection among the recorded dispatches');
  out.put(
    'fluid.pressure-iterations',
    kernels.slice(bake + 1, project).filter((k) => k === JACOBI).length,
    'iterations',
    'Measured',
    `Jacobi dispatches between the bake and the first projection in the recorded dispatch sequence (GPU compute pass encoder), ${inputs.adapter}`,
  );
}
