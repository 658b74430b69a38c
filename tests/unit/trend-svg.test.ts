import { describe, expect, it } from 'vitest';
import { keyGate, seriesOf, trendSvg } from '../../server/dashboard/trend-svg.js';

const gp = (id: string, value: number | null, verdict: 'PASS' | 'FAIL', ci?: [number, number]) => ({
  id,
  metric: `m.${id}`,
  unit: 'ms',
  label: 'Measured',
  comparison: '<=' as const,
  value,
  verdict,
  ...(ci ? { low: ci[0], high: ci[1] } : {}),
});

describe('trend SVG', () => {
  it('draws the line, the CI band and a marker where the verdict flips', () => {
    const svg = trendSvg(
      [
        { value: 1, low: 0.5, high: 1.5, verdict: 'PASS' },
        { value: 2, low: 1.5, high: 2.5, verdict: 'PASS' },
        { value: 3, low: 2.5, high: 3.5, verdict: 'FAIL' },
      ],
      { width: 100, height: 20, label: 'delta' },
    ).html;
    expect(svg).toContain('<polygon');
    expect(svg.match(/<polyline/g)).toHaveLength(1);
    expect(svg.match(/class="flip"/g)).toHaveLength(1);
    expect(svg).toContain('verdict changed 1 time(s)');
    // Lowest value at the bottom (y = height - pad), highest CI bound at the top.
    expect(svg).toContain('3.0,17.0');
  });
  it('leaves a gap for a missing value, handles one point and constant series, never NaN', () => {
    const gap = trendSvg([{ value: 1 }, { value: null }, { value: 2 }], { width: 50, height: 10, label: 'x' }).html;
    expect(gap.match(/<polyline/g)).toHaveLength(2);
    const one = trendSvg([{ value: 5 }], { width: 50, height: 10, label: 'x' }).html;
    expect(one).toContain('cx="25.0"');
    expect(trendSvg([{ value: 0 }, { value: 0 }], { width: 50, height: 10, label: 'x' }).html).not.toContain('NaN');
    expect(trendSvg([{ value: null }], { width: 50, height: 10, label: 'x' }).html).toContain('no measured values');
  });
  it('trends a workload by its first gate with a CI, and orders a series oldest first', () => {
    const history = [
      { gatePoints: [gp('finite', 0, 'PASS'), gp('delta', 7, 'PASS', [6, 8])] },
      { gatePoints: [gp('finite', 0, 'PASS'), gp('delta', 5, 'FAIL', [4, 6])] },
    ];
    expect(keyGate(history)).toBe('delta');
    expect(seriesOf(history, 'delta').map((p) => p.value)).toEqual([5, 7]);
    expect(seriesOf([{ gatePoints: [] }], 'delta')).toEqual([{ value: null }]);
  });
});
