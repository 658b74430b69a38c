/**
 * The plate's layer masks on its [-1, 1]^2 coordinates (the page builds them in TSL; the metrics
 * read them back): oxide patches where sin(6x + 1) sin(5y) >= 0.35, a dirt band at y <= -0.55, the
 * coating on the left half (x <= 0). The layers in their order of precedence, lowest first.
 */
export const OXIDE = { fx: 6, phase: 1, fy: 5, threshold: 0.35 } as const;
export const DIRT_BELOW_Y = -0.55;
export const COATING_BELOW_X = 0;

export type Layer = 'substrate' | 'oxide' | 'dirt';
export const LAYERS: readonly Layer[] = ['substrate', 'oxide', 'dirt'];
