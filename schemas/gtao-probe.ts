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
  /** Visibility with the foreground slats hidden: the no-halo reference for the same view. */
  visibilityNoForeground: 'visibility-no-foreground',
  /** The first frame after a camera cut, and the same camera rendered with no history. */
  afterCut: 'hdr-after-cut',
  freshAtCut: 'hdr-fresh-at-cut',
} as const;
