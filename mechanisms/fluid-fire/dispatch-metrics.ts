import { type MetricInputs, type MetricSet, primaryFacts, seedValues } from '../shared/metric-set.js';
import { gridDims, type Vec3 } from './grid.js';

/** Kernel codes the page reports: the seed's schedule step (0 the curl precompute, 10 the page's reset). */
const CURL = 0;
const RESET = 10;
const INJECT = 8;

/**
 * The recorded dispatches (the GPU encoder's workgroup counts, each kernel's generated WGSL) against
 * the seed: every grid kernel's workgroup is seedValues.workgroup, its counts are ceil(n / 4) of the
 * grid it runs on (Derived from the world box: curl, physics, or render for dye), its WGSL rejects
 * global IDs outside exactly that grid before any texture access, and one step dispatches the
 * seed's order (seedValues.schedule, the Jacobi entry repeated per pressure iteration).
 */
export function dispatchMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') return;
  const keys = ['fluid.workgroup-mismatches', 'fluid.dispatch-count-mismatches', 'fluid.unguarded-kernels', 'fluid.schedule-mismatches'];
  const f = primaryFacts(inputs);
  const workgroup = seedValues(inputs, 'workgroup', 3);
  const schedule = seedValues(inputs, 'schedule');
  const n = f['built.fluid.dispatches'];
  if (typeof workgroup === 'string' || typeof schedule === 'string')
    return keys.forEach((k) => out.missing(k, [workgroup, schedule].find((v) => typeof v === 'string') as string));
  if (n === undefined) return keys.forEach((k) => out.missing(k, 'the page recorded no dispatches'));
  const physics = gridDims(g.worldSize, g.physicsVoxels);
  const render = gridDims(g.worldSize, g.renderVoxels);
  const curl: Vec3 = [g.curlSize, g.curlSize, g.curlSize];
  const d = Array.from({ length: n }, (_, i) => {
    const v = (what: string) => [0, 1, 2].map((a) => f[`built.fluid.dispatch.${i}.${what}-${'xyz'[a]}`] ?? NaN);
    return { kernel: f[`built.fluid.dispatch.${i}.kernel`] ?? -1, groups: v('groups'), workgroup: v('workgroup'), guard: v('guard') };
  });
  /** The grid each kernel runs on: dye advection on render; the reset's second kernel (dye) on render too. */
  let resets = 0;
  const gridOf = (kernel: number): Vec3 | null => {
    if (kernel === CURL) return curl;
    if (kernel === RESET) return resets++ === 0 ? physics : render;
    if (kernel === 7) return render;
    return kernel >= 1 && kernel <= 6 ? physics : null;
  };
  let wrongWorkgroup = 0;
  let wrongCounts = 0;
  let unguarded = 0;
  let gridKernels = 0;
  for (const x of d) {
    const grid = gridOf(x.kernel);
    if (!grid) continue;
    gridKernels++;
    if (x.workgroup.some((w, a) => w !== workgroup[a])) wrongWorkgroup++;
    if (x.groups.some((c, a) => c !== Math.ceil(grid[a]! / workgroup[a]!))) wrongCounts++;
    if (x.guard.some((b, a) => b !== grid[a])) unguarded++;
  }
  const src = `over the ${gridKernels} grid-kernel dispatches of the curl precompute and the first frame's reset, bake and first step (workgroup counts as the GPU compute pass encoder received them, workgroup size and guard from three's generated WGSL), grids Derived: curl ${curl.join('x')}, physics ${physics.join('x')}, render ${render.join('x')}; ${inputs.adapter}`;
  out.put(keys[0]!, wrongWorkgroup, 'kernels', 'Measured', `kernels whose @workgroup_size is not ${workgroup.join(' x ')} ${src}`);
  out.put(
    keys[1]!,
    wrongCounts,
    'kernels',
    'Measured',
    `kernels not dispatched ceil(n / ${workgroup[0]}) workgroups per axis of their grid ${src}`,
  );
  out.put(
    keys[2]!,
    unguarded,
    'kernels',
    'Measured',
    `kernels whose WGSL does not bound globalId by exactly their grid before the first texture access ${src}`,
  );
  const step = d.map((x) => x.kernel).filter((k) => k >= 1 && k <= INJECT);
  const bake = step.indexOf(1);
  const steps = step.slice(bake + 1);
  const expected = schedule
    .flatMap((k) => (k === 5 ? Array(g.jacobiIterations).fill(5) : [k]))
    .filter((k) => k !== INJECT || g.scenario === 'fire');
  const mismatches =
    (bake < 0 || bake > step.indexOf(2) ? 1 : 0) +
    expected.reduce((m, k, i) => m + (steps[i] === k ? 0 : 1), 0) +
    Math.abs(steps.length - expected.length);
  out.put(
    keys[3]!,
    mismatches,
    'dispatches',
    'Measured',
    `positions where the first step's dispatched kernels (${steps.join(' ')}) differ from the seed's order (${expected.join(' ')}), plus 1 if the bake was not dispatched before it, from the recorded dispatch sequence; ${inputs.adapter}`,
  );
}
