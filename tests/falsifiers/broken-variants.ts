/**
 * Every known mistake the seeds name, as a change to a shipped workload's graph parameters, with
 * the gates it must make FAIL (the first is the gate the seed names for it). The e2e broken-variants
 * test runs each in Chromium and asserts those gates PASS as shipped and FAIL when broken; the
 * falsifiability listing counts each as the falsifier of its gates.
 */
export interface BrokenVariant {
  mistake: string;
  /** Path under workloads/ without `.json`. */
  workload: string;
  graph: Record<string, unknown>;
  gates: string[];
}

export const BROKEN_VARIANTS_TEST = 'tests/e2e/broken-variants.test.ts';

export const BROKEN: BrokenVariant[] = [
  {
    mistake: 'AO multiplied into the final colour',
    workload: 'ao/gtao-direct-only',
    graph: { aoComposition: 'final-multiply' },
    gates: ['ao-leaves-direct-light'],
  },
  {
    mistake: 'AO sampled with mesh uv()',
    workload: 'ao/gtao-wall-receiver',
    graph: { aoSampling: 'mesh-uv' },
    gates: ['scrambled-uvs-leave-ao-unchanged'],
  },
  {
    mistake: 'denoise embedded in builtinAOContext',
    workload: 'ao/gtao-tier-full',
    graph: { denoisePlacement: 'inline' },
    gates: ['denoise-materialised-once'],
  },
  {
    mistake: 'raw half-scale AO through texture filtering taken for the reconstruction',
    workload: 'ao/gtao-tier-balanced',
    graph: { upsampling: 'texture-filtering' },
    gates: ['reconstruction-leaks-less-than-raw'],
  },
  {
    mistake: "AO 'off' by zero strength",
    workload: 'ao/gtao-ao-off',
    graph: { aoBypass: 'zero-strength' },
    gates: ['no-unneeded-attachments'],
  },
  {
    mistake: 'fractional metalness 0.78 for gold',
    workload: 'materials/gold-walnut-plate',
    graph: { goldMetalness: 0.78 },
    gates: ['metalness-endpoints'],
  },
  {
    mistake: 'Fresnel multiplied into colorNode',
    workload: 'materials/fresnel-furnace-probes',
    graph: { colorFresnel: 'multiplied' },
    gates: ['furnace-never-exceeds-incident'],
  },
  {
    mistake: 'a cloned material per instance',
    workload: 'materials/instanced-dissolve',
    graph: { perInstanceState: 'cloned-material' },
    gates: ['one-material'],
  },
  {
    mistake: 'specular AA adding the geometric term again',
    workload: 'materials/gold-walnut-plate',
    graph: { specularAA: 'geometric-again' },
    gates: ['aa-no-geometric-double-count'],
  },
  {
    mistake: 'a colour texture sampled as NoColorSpace',
    workload: 'materials/colour-management',
    graph: { colorTextureColorSpace: 'none' },
    gates: ['colour-texture-decoded'],
  },
  {
    mistake: 'an atlas without mip gutters',
    workload: 'materials/atlas-mip-gutters',
    graph: { gutterTexels: 0 },
    gates: ['no-atlas-bleed'],
  },
  {
    mistake: 'a static roughness / height map compressed to BC1 without per-channel error gates',
    workload: 'materials/atlas-mip-gutters',
    graph: { staticMapFormat: 'bc1-rgb' },
    gates: ['static-roughness-max-error', 'static-roughness-rms-error', 'static-height-max-error', 'static-height-rms-error'],
  },
  {
    mistake: 'aurora accumulation without step length',
    workload: 'vfx/aurora-slab',
    graph: { accumulation: 'unweighted' },
    gates: ['mean-radiance-step-independent'],
  },
  {
    mistake: 'a normalised zero optical-axis vector',
    workload: 'vfx/lens-flare',
    graph: { axisDirection: 'normalize-zero' },
    gates: ['extreme-source-on-axis-finite'],
  },
  {
    mistake: 'screen-radius deformation instead of field angle',
    workload: 'vfx/lens-flare',
    graph: { deformation: 'screen-radius' },
    gates: ['pupil-deformed-by-field-angle'],
  },
  {
    mistake: 'scanlines faded to zero',
    workload: 'vfx/hologram',
    graph: { scanlineFade: 'zero' },
    gates: ['far-scanlines-fade-to-band-mean'],
  },
  { mistake: 'per-shape sweep ranges', workload: 'vfx/hologram', graph: { sweepRange: 'per-shape' }, gates: ['sweep-line-continuous'] },
  {
    mistake: 'scanlines not filtered by footprint',
    workload: 'vfx/hologram',
    graph: { scanlineFilter: 'none' },
    gates: ['far-band-no-moire'],
  },
  {
    mistake: 'a cycle clock accumulated per drawn frame (dropped frames desynchronise shape order and sweep)',
    workload: 'vfx/hologram',
    graph: { cycleClock: 'accumulated' },
    gates: ['sweep-at-seed-progress', 'spin-0-5-rad-per-s'],
  },
  {
    mistake: 'a dense swap that updates only mesh.count',
    workload: 'vfx/spark-pool',
    graph: { swap: 'count-only' },
    gates: ['dense-swap-invariant'],
  },
  {
    mistake: 'an odd Jacobi count (projection reads stale pressure A)',
    workload: 'vfx/fluid-fire',
    graph: { jacobiIterations: 3 },
    gates: ['no-stale-pressure'],
  },
  {
    mistake: 'velocity advected without world-size conversion on a non-cubic box',
    workload: 'vfx/fluid-advection',
    graph: { velocityConversion: 'none' },
    gates: ['dye-moves-by-velocity'],
  },
  {
    mistake: 'the turbulence bands combined without the second strength 0.2',
    workload: 'vfx/fluid-forces-reference',
    graph: { turbulenceCombination: 'strength-once' },
    gates: ['turbulence-matches-cpu'],
  },
  { mistake: 'Math.random seeding', workload: 'vfx/spark-pool', graph: { random: 'math-random' }, gates: ['seeded-rerun-identical'] },
  {
    mistake: "other spark constants than the seed's (lifetime 1, decay 8, X/Z spawn speed 3, multiplier 60)",
    workload: 'vfx/spark-pool-overflow',
    graph: { lifetimeSeconds: 1, velocityDecay: 8, spawnSpeedXZ: 3, sparkMultiplier: 60 },
    gates: ['trajectory-seed-formula', 'scale-seed-formula', 'hdr-colour-seed-ramp', 'spawn-velocity-within-2'],
  },
  {
    mistake: 'an aurora slab footprint widened x40',
    workload: 'vfx/aurora-slab',
    graph: { footprint: 'widened' },
    gates: ['hit-mask-matches-analytic-slab', 'no-horizon-band'],
  },
  {
    mistake: 'aurora start jitter removed (horizontal slice flicker)',
    workload: 'vfx/aurora-slab',
    graph: { startJitter: 'none' },
    gates: ['start-jitter-per-pixel', 'start-jitter-quarter-step'],
  },
  {
    mistake: 'an aurora material FOV that disagrees with the raster camera (curtains vanish overhead)',
    workload: 'vfx/aurora-slab',
    graph: { rayCamera: 'fov-mismatch' },
    gates: ['material-ray-is-raster-ray', 'hit-mask-matches-analytic-slab'],
  },
  {
    mistake: 'an aurora footprint misoriented, X and Z extents swapped (main lobes clipped)',
    workload: 'vfx/aurora-slab',
    graph: { footprint: 'misoriented' },
    gates: ['hit-mask-matches-analytic-slab'],
  },
  {
    mistake: 'probe jitter from the frame time',
    workload: 'vfx/aurora-probe',
    graph: { probeJitter: 'frame-time' },
    gates: ['probe-static-in-time'],
  },
  {
    mistake: 'an aurora probe of a widened footprint',
    workload: 'vfx/aurora-probe',
    graph: { footprint: 'widened' },
    gates: ['probe-no-horizon-band'],
  },
  {
    mistake: 'flare visibility from the frame only, no facing fade',
    workload: 'vfx/lens-flare',
    graph: { visibility: 'frame-only' },
    gates: ['invisible-behind-camera'],
  },
  {
    mistake: 'GTAO temporal rotation without TRAA',
    workload: 'ao/gtao-temporal',
    graph: { temporal: 'rotation-only' },
    gates: ['no-rotation-without-traa', 'traa-live'],
  },
  {
    mistake: 'TRAA history kept across a camera cut',
    workload: 'ao/gtao-temporal',
    graph: { cameraCut: 'keep-history' },
    gates: ['camera-cut-rebuilds-traa'],
  },
  {
    mistake: 'a shadow mask that ignores the dissolve',
    workload: 'materials/instanced-dissolve',
    graph: { shadowMask: 'ignores-dissolve' },
    gates: ['shadow-mask-matches'],
  },
  {
    mistake: 'coast wetness and water depth from material noise',
    workload: 'materials/coast-terrain',
    graph: { coastSource: 'material-noise' },
    gates: ['water-depth-from-field', 'wetness-boundaries-agree'],
  },
  {
    mistake: 'roughness from its own texture instead of the shared data texture',
    workload: 'materials/triplanar-ledger',
    graph: { channelTextures: 'per-channel' },
    gates: ['wgsl-matches-ledger', 'samples-within-authored-ceiling'],
  },
  {
    mistake: 'an output transform in the material and again in the pipeline',
    workload: 'materials/colour-management',
    graph: { outputTransform: 'material-and-pipeline' },
    gates: ['one-output-transform', 'no-post-view-linear', 'data-texture-unchanged', 'colour-texture-decoded', 'hdr-survives'],
  },
  {
    mistake: 'an 8-bit scene target before tone mapping',
    workload: 'materials/colour-management',
    graph: { intermediateType: 'unorm8' },
    gates: ['hdr-half-float', 'hdr-survives'],
  },
  {
    mistake: 'the rim normal in the model basis instead of the inverse transpose',
    workload: 'vfx/hologram',
    graph: { rimNormal: 'model-basis' },
    gates: ['rim-fresnel-inverse-transpose'],
  },
  {
    mistake: 'a signed facing term in the rim Fresnel instead of abs()',
    workload: 'vfx/hologram',
    graph: { fresnelIncidence: 'signed' },
    gates: ['rim-incidence-abs'],
  },
  {
    mistake: 'foam painted into the shore albedo as a white stripe',
    workload: 'materials/coast-terrain',
    graph: { shoreAlbedo: 'white-stripe' },
    gates: ['colour-matches-identity-bundle'],
  },
  {
    mistake: 'shallow water faked with cyan seabed emission',
    workload: 'materials/coast-terrain',
    graph: { seabed: 'cyan-emission' },
    gates: ['terrain-emits-nothing'],
  },
  {
    mistake: 'roughness a scalar afterthought',
    workload: 'materials/coast-terrain',
    graph: { roughnessSource: 'scalar' },
    gates: ['roughness-matches-identity-bundle'],
  },
  {
    mistake: 'roughness from its own unrelated noise',
    workload: 'materials/coast-terrain',
    graph: { roughnessSource: 'own-noise' },
    gates: ['roughness-boundaries-agree', 'roughness-matches-identity-bundle'],
  },
  {
    mistake: 'roughness transitions from thresholds of its own',
    workload: 'materials/coast-terrain',
    graph: { roughnessSource: 'own-thresholds' },
    gates: ['roughness-boundaries-agree', 'roughness-matches-identity-bundle'],
  },
  {
    mistake: 'the box statistic added on top of the band term',
    workload: 'materials/footprint-aa-plate',
    graph: { specularAA: 'band-and-box' },
    gates: ['aa-alpha-is-seed-formula'],
  },
  {
    mistake: 'the averaged normal normalized before its variance is taken',
    workload: 'materials/footprint-aa-plate',
    graph: { normalStatistic: 'normalized-mean' },
    gates: ['footprint-normal-variance-is-seed-formula'],
  },
  {
    mistake: 'bands surviving past their projected footprint',
    workload: 'materials/footprint-aa-plate',
    graph: { bandLimit: false },
    gates: ['band-variance-matches-footprint', 'aa-alpha-is-seed-formula'],
  },
  {
    mistake: 'removed band variance discarded (no specular AA)',
    workload: 'materials/footprint-aa-plate',
    graph: { specularAA: 'none' },
    gates: ['aa-alpha-is-seed-formula', 'aa-widens-where-detail-removed'],
  },
  {
    mistake: 'environmental occlusion darkening the emission',
    workload: 'materials/lava-ebony-emission',
    graph: { environmentOcclusion: 'emission-too' },
    gates: ['emission-follows-blackbody-ramp'],
  },
  {
    mistake: 'emission owning lighting and bloom through the colour slot',
    workload: 'materials/lava-ebony-emission',
    graph: { emissionSlot: 'colour' },
    gates: ['emission-is-hdr'],
  },
  {
    mistake: 'identity roughness blended as scalars instead of alpha = roughness^2',
    workload: 'materials/coast-terrain',
    graph: { roughnessBlend: 'linear' },
    gates: ['transitions-blend-alpha'],
  },
  {
    mistake: 'physics properties inferred from the render material roughness',
    workload: 'materials/physics-boundary',
    graph: { physicsSource: 'pbr' },
    gates: ['collider-record-is-registry-record', 'shader-state-keeps-contact'],
  },
  {
    mistake: 'the PhysicsMaterialId read through the current render LOD',
    workload: 'materials/physics-boundary',
    graph: { physicsSource: 'render-lod' },
    gates: ['quality-transition-keeps-physics'],
  },
  {
    mistake: 'the PhysicsMaterialId derived from the MaterialResponseBundleId',
    workload: 'materials/physics-boundary',
    graph: { idDerivation: 'physics-from-response' },
    gates: ['physics-id-bound-independently'],
  },
  {
    mistake: 'the MaterialResponseBundleId derived from the PhysicsMaterialId',
    workload: 'materials/physics-boundary',
    graph: { idDerivation: 'response-from-physics' },
    gates: ['response-id-bound-independently'],
  },
  {
    mistake: 'plausible constants fabricated for omitted physics properties',
    workload: 'materials/physics-boundary',
    graph: { unsupportedProperties: 'fabricated' },
    gates: ['collider-record-is-registry-record'],
  },
  {
    mistake: 'colliders carrying bare coefficients without their record declarations',
    workload: 'materials/physics-boundary',
    graph: { recordForm: 'coefficients-only' },
    gates: ['records-declare-model'],
  },
  {
    mistake: 'pair lookup keyed in contact order',
    workload: 'materials/physics-boundary',
    graph: { pairKey: 'contact-order' },
    gates: ['pair-lookup-order-free', 'one-admissible-pair-law'],
  },
  {
    mistake: 'restitution and damping laws stacked for one pair',
    workload: 'materials/physics-boundary',
    graph: { pairLawSelection: 'restitution-plus-damping' },
    gates: ['one-admissible-pair-law', 'dissipated-work-reported'],
  },
  {
    mistake: 'one emitter instead of the composed shell, core, haze and two lobes',
    workload: 'vfx/reentry',
    graph: { composition: 'single-emitter' },
    gates: ['composed-layers'],
  },
  {
    mistake: 'a generic sphere shell instead of a clone of the ship mesh',
    workload: 'vfx/reentry',
    graph: { shellShape: 'sphere' },
    gates: ['shell-is-ship-clone'],
  },
  {
    mistake: "the wake started at the ship's centre instead of its support point",
    workload: 'vfx/reentry',
    graph: { wakeOrigin: 'centre' },
    gates: ['wake-origin-at-support-point', 'wake-origin-on-hull'],
  },
  {
    mistake: 'an unrelated occluder in front of the depth-test-off wake',
    workload: 'vfx/reentry',
    graph: { occluder: 'in-front' },
    gates: ['wake-not-drawn-through-occluders'],
  },
  {
    mistake: "three's default material state on the shell and wakes, and a 48-segment core",
    workload: 'vfx/reentry',
    graph: { passState: 'default-material', coreRadialSegments: 48 },
    gates: ['shell-pass-state', 'wake-pass-state', 'wake-tessellation'],
  },
  {
    mistake: "page constants drifted from the seed's (shell scale, expansion, haze and lobe opacity, facing edge)",
    workload: 'vfx/reentry',
    graph: { shellScale: 1.05, expansion: 1.5, hazeOpacity: 0.5, lobeOpacity: 0.2, facingLow: 0.3 },
    gates: ['shell-scale-1-005', 'wake-capsule-profile', 'haze-opacity-0-28', 'lobe-opacity-0-34', 'shell-facing-mask'],
  },
  {
    mistake: 'a wake frame without the local-right fallback when the fall is parallel to up',
    workload: 'vfx/reentry-parallel-fall',
    graph: { wakeFrameFallback: 'none' },
    gates: ['wake-frame-orthonormal'],
  },
];
