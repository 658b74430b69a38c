/** Facts the material-plate page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_PLATE_FACTS = {
  wgslFragmentDerivativeOps: 'built.wgsl.fragment-derivative-ops',
  wgslFragmentDerivativesInControlFlow: 'built.wgsl.fragment-derivatives-in-control-flow',
  /** Perlin noise evaluations per fragment of the plate's fragment WGSL: call sites times their constant loops and calls. */
  wgslFragmentNoiseCalls: 'built.wgsl.fragment-noise-calls',
  /** Of those, the call sites under a loop whose trip count the WGSL text does not fix: the count above is then not trusted. */
  wgslFragmentNoiseCallsUnbounded: 'built.wgsl.fragment-noise-calls-unbounded',
  /** The built BloomNode's own settings, read from its uniforms: what the glow reference recomputes with. */
  bloomStrength: 'built.bloom.strength',
  bloomRadius: 'built.bloom.radius',
  bloomThreshold: 'built.bloom.threshold',
  bloomSmoothWidth: 'built.bloom.smooth-width',
  bloomResolutionScale: 'built.bloom.resolution-scale',
} as const;

/** Mip level the normal-mean texture's statistic is read at: each of its texels averages 4 x 4 level-0 texels. */
export const NORMAL_MIP_LEVEL = 2;

/** Sub-pixel camera offsets (pixels) the bloom arm renders its frame at, before and after post: a 2 x 2 grid of half-pixel steps. */
export const BLOOM_JITTER_OFFSETS: readonly (readonly [number, number])[] = [
  [0, 0],
  [0.5, 0],
  [0, 0.5],
  [0.5, 0.5],
];
