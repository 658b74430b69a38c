import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

/**
 * A discontinuity under a temporal AO graph: a `camera-cut`; changed `geometry` (an occluder moved),
 * `deformation` (its vertices sheared) or `coverage` (an occluder hidden); an `ao-parameter` change
 * (radius, thickness); a `quality` migration (GTAO resolution scale); an uncompensated `rebase`
 * (content moved, camera not); a world `scale` change (AO distances converted); and the radiance-only
 * changes `direct-light` (the sun dimmed, as a shadow does) and `emissive` (an occluder starts to glow).
 */
export const AoHistoryEvent = z.enum([
  'camera-cut',
  'geometry',
  'deformation',
  'coverage',
  'ao-parameter',
  'quality',
  'rebase',
  'scale',
  'direct-light',
  'emissive',
]);
export type AoHistoryEvent = z.infer<typeof AoHistoryEvent>;

export const GtaoGraph = z.strictObject({
  kind: z.literal('gtao'),
  /**
   * `wall-receiver` (hemisphere + sun), the same geometry lit by `direct-only` light or by
   * `emissive-only` materials (AO must not change either), an `open-plane` with no occluder in
   * radius, `thin-silhouette` slats floating far in front of a wall/floor crease, and
   * `transparent-receiver` (a transparent box beside the opaque one), and `smooth-sphere`: a coarse
   * (12 x 8 segment), smooth-shaded sphere on the floor beside the box, smooth normals over faceted depth.
   */
  scene: z.enum([
    'wall-receiver',
    'direct-only',
    'emissive-only',
    'open-plane',
    'thin-silhouette',
    'transparent-receiver',
    'smooth-sphere',
  ]),
  samples: int(1, 64),
  resolutionScale: real(0.1, 1),
  radius: real(0.01, 10),
  /**
   * The radius in pixels instead of world units: the page sets radius = radiusPixels x the world
   * size of one pixel at the nearest occluder (2 d tan(fov/2) / height), so "below a pixel" means
   * the same at every resolution.
   */
  radiusPixels: real(0.001, 1000).optional(),
  thickness: real(0.01, 10),
  /**
   * Camera path: the scene's `three-quarter` view, a `grazing` view a few degrees above the
   * receiver, or `screen-edge`: the eye in the plane of the box's right face, the frame a window of
   * a view twice as wide, centred (the box's face on the middle column); the `visibility-edge` probe
   * moves the window right by half its width, so the box leaves the view and its contact lies on the left edge.
   */
  camera: z.enum(['three-quarter', 'grazing', 'screen-edge']).default('three-quarter'),
  /** Camera near/far planes (the page refuses near >= far). */
  near: real(1e-4, 10).default(0.1),
  far: real(1, 1e6).default(50),
  /** The seed tier the manifest claims; gated against the built graph, never applied to it. */
  tier: z.enum(['none', 'full', 'balanced', 'constrained']).default('none'),
  /**
   * How an arm without the `ao` feature turns AO off: `rebuild` the output graph without it (the
   * seed's rule), or `zero-strength`, the known mistake that keeps its passes in the graph.
   */
  aoBypass: z.enum(['rebuild', 'zero-strength']).default('rebuild'),
  /**
   * `candidate`: the comparison candidate (without `ao`) is built with the complete AO graph, drawn,
   * then switched off at run time by `aoBypass`; the baseline is built without AO from the start.
   */
  toggleOff: z.enum(['none', 'candidate']).default('none'),
  /**
   * Temporal policy: `traa` enables GTAO's temporal rotation with a live TRAA resolve;
   * `rotation-only` is the known mistake of rotating the pattern without TRAA.
   */
  temporal: z.enum(['off', 'traa', 'rotation-only']).default('off'),
  /**
   * At each history event: `rebuild` the TRAA node and output graph (the seed's rule: TRAANode has
   * no public reset and no radiance-reactive mask), or the mistake of keeping its history.
   */
  cameraCut: z.enum(['none', 'rebuild', 'keep-history']).default('none'),
  /** The discontinuities drawn after accumulated history, each answered by `cameraCut` (see AoHistoryEvent). */
  historyEvents: z
    .array(AoHistoryEvent)
    .min(1)
    .max(AoHistoryEvent.options.length)
    .refine((xs) => new Set(xs).size === xs.length, 'history events must be unique')
    .default(['camera-cut']),
  /**
   * How far the production graph is drawn: the complete `lit` image; only the AO `visibility`
   * (scene pass -> GTAO -> reconstruction, shown fullscreen, no second lit pass); or only the
   * depth(+normal) scene `prepass`. Comparison arms set it to isolate deltaSecondScene and deltaNormal.
   */
  drawUntil: z.enum(['lit', 'visibility', 'prepass']).default('lit'),
  /** Known mistakes, each modelled so a negative test can catch it: AO as a final-colour multiply, ... */
  aoComposition: z.enum(['indirect', 'final-multiply', 'display-multiply']).default('indirect'),
  /**
   * `hdr`: the lit HDR frame is the output; `display`: one output owner tone-maps it (Reinhard) and
   * encodes sRGB, then a UI overlay is composited over the display-referred frame. `display-multiply`
   * above is the mistake of multiplying that finished frame, UI included, by the visibility.
   */
  output: z.enum(['hdr', 'display']).default('hdr'),
  /**
   * Where occlusion comes from: `screen` GTAO (the production graph); `authored-map`, the seed's
   * first decision row: a static aoMap on every material and one forward scene render; or
   * `deferred-indirect`, its second row: one G-buffer pass, GTAO, and deferred lighting that applies
   * the visibility to its exposed indirect term.
   */
  occlusion: z.enum(['screen', 'authored-map', 'deferred-indirect']).default('screen'),
  /**
   * Transparent materials, which builtinAOContext() skips: `none` (they get no screen AO), or the
   * authored policy `screen-ao-node`: their own material aoNode samples the visibility with screenUV.
   */
  transparentPolicy: z.enum(['none', 'screen-ao-node']).default('none'),
  /** `once` (the seed's single tone-map/output owner) or the mistake of the pipeline transforming the displayed frame `twice`. */
  outputTransform: z.enum(['once', 'twice']).default('once'),
  /** ... visibility read through each mesh's uv() instead of screenUV, ... */
  aoSampling: z.enum(['screen-uv', 'mesh-uv']).default('screen-uv'),
  /** ... and denoise() embedded in builtinAOContext instead of materialised once with rtt(). */
  denoisePlacement: z.enum(['materialized', 'inline']).default('materialized'),
  /**
   * How the reduced-scale visibility reaches full resolution with `denoise`: the materialised
   * depth+normal-aware `bilateral` reconstruction, or the mistake of taking the raw target's
   * ordinary `texture-filtering` for one (the seed: that is not bilateral reconstruction), or
   * `depth-weighted`: the seed's bilateral upsampling formula over the four nearest reduced-scale
   * texels, w = w_spatial * exp(-|z - z_c| / sigmaZ), materialised with rtt().
   */
  upsampling: z.enum(['bilateral', 'texture-filtering', 'depth-weighted']).default('bilateral'),
  /** sigma_z of `depth-weighted` upsampling, in metres (converted to render units like radius). */
  sigmaZ: real(1e-4, 100).default(0.1),
  /**
   * Physics scale: the scene is authored in metres and presented at sRender = 1 / metersPerWorldUnit
   * render units per metre (geometry, camera and clip planes scaled). `radius` and `thickness` are
   * metres converted to render units (`meters`, the seed's rule), or the mistake of applying them
   * as `scene` units unchanged.
   */
  metersPerWorldUnit: real(1e-3, 1e3).default(1),
  distanceUnits: z.enum(['meters', 'scene']).default('meters'),
  /** An origin rebase: scene content moved by this many render units along x and z; `compensated` moves the camera with it, `uncompensated` is the mistake that does not. */
  originOffset: real(-1e5, 1e5).default(0),
  rebase: z.enum(['compensated', 'uncompensated']).default('compensated'),
  /**
   * Presented motion (with `velocity-mrt`): the box moves along +x at `boxSpeed` m/s, simulated in
   * fixed steps of 1 / `physicsStepHz` s and presented every 1 / `presentHz` s at the pose
   * interpolated between the step states around that time. The velocity probe draws its two frames
   * at adjacent `presented` poses (the seed's rule) or at the `step-endpoints` the presented pose
   * interpolates (the mistake).
   */
  boxSpeed: real(0, 100).default(0),
  physicsStepHz: real(1, 1000).default(50),
  presentHz: real(1, 1000).default(60),
  velocityPoses: z.enum(['presented', 'step-endpoints']).default('presented'),
});
