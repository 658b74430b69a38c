import { quantile } from '../stats/statistics.js';
import type { FloatImage } from './image.js';

/**
 * Statistics of one channel of a view over a region, for gates that need no mechanism code. Pure.
 * Non-finite values are left out and counted, as in the error metrics.
 */

export type ViewChannel = 'r' | 'g' | 'b' | 'a' | 'luminance';
export type ViewStatistic = 'mean' | 'min' | 'max' | { quantile: number };

/** Where to take the statistic: the whole view, the texels of a mask view whose red channel exceeds 0.5, or a pixel rectangle. */
export type ViewRegion =
  | { kind: 'image' }
  | { kind: 'mask'; mask: FloatImage }
  | { kind: 'rect'; x: number; y: number; width: number; height: number };

export interface ViewStatisticResult {
  value: number;
  pixels: number;
  excludedNonFinite: number;
}

const CHANNEL_INDEX = { r: 0, g: 1, b: 2, a: 3 } as const;

/** Rec. 709 luminance (ITU-R BT.709) of linear RGB; a one-channel view is its own luminance. */
function valueAt(img: FloatImage, i: number, channel: ViewChannel): number {
  const o = i * img.channels;
  if (channel === 'luminance')
    return img.channels < 3 ? img.data[o]! : 0.2126 * img.data[o]! + 0.7152 * img.data[o + 1]! + 0.0722 * img.data[o + 2]!;
  const c = CHANNEL_INDEX[channel];
  if (c >= img.channels) throw new RangeError(`the view has ${img.channels} channels, no ${channel}`);
  return img.data[o + c]!;
}

function inRegion(img: FloatImage, region: ViewRegion): (i: number) => boolean {
  switch (region.kind) {
    case 'image':
      return () => true;
    case 'mask': {
      const m = region.mask;
      if (m.width !== img.width || m.height !== img.height)
        throw new RangeError(`the mask is ${m.width}x${m.height}, the view ${img.width}x${img.height}`);
      return (i) => m.data[i * m.channels]! > 0.5;
    }
    case 'rect': {
      const { x, y, width, height } = region;
      if (x + width > img.width || y + height > img.height)
        throw new RangeError(`rectangle ${x},${y} ${width}x${height} lies outside the ${img.width}x${img.height} view`);
      return (i) => {
        const px = i % img.width;
        const py = Math.floor(i / img.width);
        return px >= x && px < x + width && py >= y && py < y + height;
      };
    }
  }
}

/** The statistic over the region's finite values; NaN with pixels 0 when none is left. */
export function viewStatistic(
  img: FloatImage,
  channel: ViewChannel,
  statistic: ViewStatistic,
  region: ViewRegion = { kind: 'image' },
): ViewStatisticResult {
  const inside = inRegion(img, region);
  const values: number[] = [];
  let excludedNonFinite = 0;
  for (let i = 0; i < img.width * img.height; i++) {
    if (!inside(i)) continue;
    const v = valueAt(img, i, channel);
    if (Number.isFinite(v)) values.push(v);
    else excludedNonFinite++;
  }
  const done = (value: number) => ({ value: values.length === 0 ? NaN : value, pixels: values.length, excludedNonFinite });
  if (statistic === 'mean') return done(values.reduce((s, v) => s + v, 0) / values.length);
  if (statistic === 'min') return done(values.reduce((m, v) => Math.min(m, v), Infinity));
  if (statistic === 'max') return done(values.reduce((m, v) => Math.max(m, v), -Infinity));
  return done(quantile(values, statistic.quantile));
}
