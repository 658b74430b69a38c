import { describe, expect, it } from 'vitest';
import type { ProbeReadback } from '../../schemas/device-loss.js';
import { maxQuantumDifference, quantum, recordMismatches } from '../../server/metrics/device-loss.js';

const view = (values: number[], texelType: ProbeReadback['texelType'] = 'float32'): ProbeReadback => {
  const data = new Float32Array(64);
  data.set(values);
  return {
    view: 'hdr',
    generation: 1,
    width: 16,
    height: 1,
    texelType,
    bytesPerRow: 256,
    base64: Buffer.from(data.buffer).toString('base64'),
  };
};

describe('device-loss metrics', () => {
  it('gives a texel type one rounding step at a value', () => {
    expect(quantum('float16', 1)).toBe(2 ** -10);
    expect(quantum('float16', 0.75)).toBe(2 ** -11);
    expect(quantum('float16', 0)).toBe(2 ** -24);
    expect(quantum('uint8', 0.3)).toBe(1 / 255);
  });

  it('measures the largest difference in quanta, Infinity on a size change or NaN', () => {
    expect(maxQuantumDifference(view([1, 0.5]), view([1, 0.5]))).toBe(0);
    expect(maxQuantumDifference(view([1]), view([1 + 3 * 2 ** -23]))).toBeCloseTo(3, 6);
    expect(maxQuantumDifference(view([1]), { ...view([1]), width: 8, bytesPerRow: 128 })).toBe(Infinity);
    expect(maxQuantumDifference(view([1]), view([Number.NaN]))).toBe(Infinity);
  });

  it('names each FrameExecutionRecord field a loss must carry and this record lacks', () => {
    const good = {
      generation: 1,
      overallStatus: 'device-lost' as const,
      targetStatusById: { hdr: 'device-lost' as const },
      cancelledActions: ['readback:hdr'],
      leaseDispositionById: { 'target:hdr': 'lost-generation' as const },
      lostReason: 'destroyed',
      lostMessage: '',
    };
    expect(recordMismatches(good, ['hdr'])).toEqual([]);
    expect(recordMismatches(null, ['hdr'])).toEqual(['no record']);
    expect(
      recordMismatches({ ...good, overallStatus: 'complete', cancelledActions: [], leaseDispositionById: {}, lostReason: null }, [
        'hdr',
        'ao',
      ]),
    ).toEqual([
      'overallStatus complete',
      'a target not device-lost',
      'no cancelled dependent action',
      'a lease not lost-generation',
      'no lost reason from GPUDeviceLostInfo',
    ]);
  });
});
