import { memoized } from '../memo.js';
import type { ReadbackView } from './types.js';

/**
 * `views` with `wrap` applied once per distinct draw: views that shared a draw (one render into a
 * target of several textures) still share one, so a redraw of the views draws it once. Views `keep`
 * picks are left as they are.
 */
export function wrapDraws(
  views: readonly ReadbackView[],
  wrap: (draw: () => void) => () => void,
  keep: (view: ReadbackView) => boolean = () => false,
): ReadbackView[] {
  const wrapped = memoized(wrap);
  return views.map((v) => (keep(v) ? v : { ...v, draw: wrapped(v.draw) }));
}
