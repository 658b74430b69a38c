import { GTAO_FACTS } from './facts.js';
import type { AoHistoryEvent } from './params.js';

/**
 * What the GTAO page's probe views encode, shared by the page that writes them and the mechanism
 * that reads them. The `geometry` view holds, per pixel: R = surface region (below), G = world
 * distance from a receiver point to the nearest opaque occluder (-1 elsewhere), B = world x,
 * A = world z. Sky is the cleared value 0 in every channel.
 */
export const AO_REGION = {
  sky: 0,
  /** Surfaces that receive contact occlusion (floor, open plane, background wall). */
  receiver: 1,
  /** Opaque occluders (walls, boxes). */
  occluder: 2,
  /** Materials with transparent = true: builtinAOContext() skips them. */
  transparent: 3,
  /** Thin foreground slats far in front of the receivers (depth-edge tests). */
  foreground: 4,
  /** Smooth-shaded curved occluders whose depth is faceted (normal-source tests). */
  curved: 5,
} as const;
export type AoRegion = (typeof AO_REGION)[keyof typeof AO_REGION];

/** Readback views of a GTAO arm. */
export const AO_VIEW = {
  hdr: 'hdr',
  /** The scalar visibility each pixel's material receives, copied into a float16 target. */
  visibility: 'visibility',
  /** GTAO's own target sampled with screenUV, before any reconstruction. */
  rawVisibility: 'raw-visibility',
  geometry: 'geometry',
  /** The final image with every mesh's uv attribute scrambled. */
  hdrScrambledUv: 'hdr-scrambled-uv',
  /** With `depth-weighted` upsampling: GTAO's reduced-scale target texel for texel, float32. */
  reducedVisibility: 'reduced-visibility',
  /** With `depth-weighted` upsampling: each pixel's positive view distance from its depth texel, float32. */
  viewDistance: 'view-distance',
  /** Visibility with the foreground slats hidden: the no-halo reference for the same view. */
  visibilityNoForeground: 'visibility-no-foreground',
  /** The raw GTAO target with the foreground slats hidden: the no-halo reference of `raw-visibility`. */
  rawVisibilityNoForeground: 'raw-visibility-no-foreground',
  /** The first frame after a camera cut, and the same camera rendered with no history. */
  afterCut: 'hdr-after-cut',
  /** With TRAA: the second frame drawn at a half-size drawing buffer by the TRAANode that drew the history. */
  afterResize: 'hdr-after-resize',
  /** With a display output: the lit HDR frame before the output transform (the `hdr` view is then display-referred). */
  litHdr: 'lit-hdr',
  freshAtCut: 'hdr-fresh-at-cut',
  /** With the `screen-edge` camera: the visibility with the window moved right by half its width (the box out of view). */
  visibilityEdge: 'visibility-edge',
  /** The visibility with the box lifted 2 m off the floor: where its contact was, nothing occludes now. */
  visibilityLifted: 'visibility-occluder-lifted',
  /** With presented motion: the scene pass's velocity attachment (NDC offset in R, G) of the second of two frames. */
  velocity: 'velocity',
  /** With presented motion: the geometry view at the previous presented pose (the `geometry` view is the current one). */
  geometryPrevious: 'geometry-previous',
} as const;

/**
 * The UI overlay of a display output: opaque rows of constant colour, `rows` of every `period`
 * device-pixel rows counted from the top, so the overlay crosses occluded and open pixels alike.
 */
/** An axis-aligned box in metres: its centre and full size. */
export interface SceneBox {
  center: readonly [number, number, number];
  size: readonly [number, number, number];
}

/**
 * Wall-receiver scene constants (metres): the floor (y = 0), the wall and the box standing on it
 * (the page builds them from these; the ground-truth visibility ray-casts the same boxes), the x
 * of the box's right face (the `screen-edge` eye stands in its plane) and the z of the wall's front face.
 */
export const AO_SCENE = {
  floorSize: 8,
  wall: { center: [0, 1.5, -1.1], size: [8, 3, 0.2] } satisfies SceneBox,
  box: { center: [0.4, 0.5, -0.5], size: [1, 1, 1] } satisfies SceneBox,
  boxRightX: 0.9,
  wallFrontZ: -1,
} as const;

export const AO_UI = { period: 8, rows: 2, color: [0.9, 0.2, 0.6] } as const;
export const isUiRow = (y: number) => y % AO_UI.period < AO_UI.rows;

/**
 * The readbacks and built facts of one history event of a temporal graph: the first frame after the
 * event, the same state drawn by a TRAANode that never drew, the visibility after the event (at the
 * GTAO rotation phase of the `visibility` view), and the ids of the output nodes that drew the
 * history and the first frame after it. The camera cut keeps its original names.
 */
export function historyKeys(e: AoHistoryEvent) {
  if (e === 'camera-cut')
    return {
      after: AO_VIEW.afterCut,
      fresh: AO_VIEW.freshAtCut,
      visibilityAfter: 'visibility-after-cut',
      historyNode: GTAO_FACTS.traaHistoryNodeId,
      afterNode: GTAO_FACTS.traaAfterCutNodeId,
    };
  return {
    after: `hdr-after-${e}`,
    fresh: `hdr-fresh-${e}`,
    visibilityAfter: `visibility-after-${e}`,
    historyNode: `built.history.${e}.history-node-id`,
    afterNode: `built.history.${e}.after-node-id`,
  };
}
