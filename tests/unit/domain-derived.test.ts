import { describe, expect, it } from 'vitest';
import {
  angleBetween,
  densityProbePoint,
  elevationDeg,
  filamentDensity,
  octaveBase,
  probeDirection,
  slabInterval,
  twoColourFit,
  warpedCoordinate,
} from '../../mechanisms/aurora-slab/derived.js';
import { tierViolations } from '../../mechanisms/gtao/tiers.js';
import { eulerXY, glitchGate, handoverSequenceTimes, handoverState, sharedSweepRange } from '../../mechanisms/hologram/derived.js';
import {
  beyondFrame,
  bilinear,
  detectHdrSun,
  distanceToLine,
  ellipseDistanceOf,
  fieldCos,
  ghostCentre,
  hotOf,
  imageGhostT,
  projectSource,
  pupilAxisRatio,
  starOf,
  visibilityOf,
} from '../../mechanisms/lens-flare/derived.js';
import {
  band,
  ellipsoidSupport,
  facingMask,
  hierarchyViolations,
  normalize,
  shellNoise,
  tessellatedSupportShortfall,
  wakeFrame,
  wakeVertex,
} from '../../mechanisms/reentry/derived.js';
import {
  colorAttachmentBytesPerSample,
  halfSpacing,
  schlick,
  srgbDecode,
  srgbEncode,
  transformCount,
  waterColumnDepth,
} from '../../mechanisms/shared/material-formulas.js';
import { smoothstep } from '../../mechanisms/shared/shader-math.js';
import { derivativeSites, materialSamples, wgslLedger } from '../../mechanisms/shared/wgsl-ledger.js';

describe('material formulas', () => {
  it('Schlick: F0 at normal incidence, 1 at grazing, F0 + (1-F0)/32 at cos 0.5', () => {
    expect(schlick(0.04, 1)).toBe(0.04);
    expect(schlick(0.04, 0)).toBe(1);
    expect(schlick(0.04, 0.5)).toBeCloseTo(0.04 + 0.96 / 32, 12);
    expect(() => schlick(0.04, 1.5)).toThrow(RangeError);
    expect(() => schlick(0.04, NaN)).toThrow(RangeError);
  });
  it('sRGB transfer: the linear segment, 0.5 -> 0.7353569, round trips, NaN refused', () => {
    expect(srgbEncode(0.002)).toBeCloseTo(0.02584, 12);
    expect(srgbEncode(0.5)).toBeCloseTo(0.7353569, 6);
    expect(srgbDecode(188 / 255)).toBeCloseTo(0.5028864, 6);
    for (const x of [0, 0.001, 0.18, 0.5, 1]) expect(srgbDecode(srgbEncode(x))).toBeCloseTo(x, 12);
    expect(() => srgbEncode(NaN)).toThrow(RangeError);
  });
  it('counts the output transforms that explain a value, with the margin to the next count', () => {
    expect(transformCount(0.18, 0.18).n).toBe(0);
    expect(transformCount(0.18, srgbEncode(0.18)).n).toBe(1);
    const twice = transformCount(0.18, srgbEncode(srgbEncode(0.18)));
    expect(twice.n).toBe(2);
    expect(twice.residual).toBe(0);
    expect(twice.margin).toBeGreaterThan(0.05);
    // 1 is a fixed point of the encoding: no count can be told apart.
    expect(transformCount(1, 1).margin).toBeCloseTo(0, 12);
  });
  it('colour-attachment bytes per sample with component alignment (WebGPU table)', () => {
    const h = { format: 'RGBAFormat', type: 'HalfFloatType' };
    expect(colorAttachmentBytesPerSample([h])).toBe(8);
    expect(colorAttachmentBytesPerSample([h, h, h, h])).toBe(32);
    // r8 (1 byte) then rgba32float aligns to 4: 4 + 16 = 20.
    expect(
      colorAttachmentBytesPerSample([
        { format: 'RedFormat', type: 'UnsignedByteType' },
        { format: 'RGBAFormat', type: 'FloatType' },
      ]),
    ).toBe(20);
    expect(colorAttachmentBytesPerSample([])).toBe(0);
    expect(() => colorAttachmentBytesPerSample([{ format: 'RGBFormat', type: 'HalfFloatType' }])).toThrow(/no render-target byte cost/);
  });
  it('water-column depth is clamped at the shore; half-float spacing', () => {
    expect(waterColumnDepth(0, -3.5)).toBe(3.5);
    expect(waterColumnDepth(0, 2)).toBe(0);
    expect(() => waterColumnDepth(NaN, 0)).toThrow(RangeError);
    expect(halfSpacing(1)).toBe(2 ** -10);
    expect(halfSpacing(1000)).toBe(0.5);
    expect(halfSpacing(0)).toBe(2 ** -24);
  });
});

describe('WGSL sample ledger', () => {
  const wgsl = `
    @group(0) @binding(0) var colourMap : texture_2d<f32>;
    @group(0) @binding(1) var colourSampler : sampler;
    @group(0) @binding(2) var depthMap : texture_depth_2d;
    @group(0) @binding(3) var out : texture_storage_2d<rgba8unorm, write>;
    @group(0) @binding(4) var<storage, read> instances : array<vec4<f32>>;
    fn main() {
      let a = textureSample( colourMap, colourSampler, uv );
      let b = textureSampleLevel(depthMap, colourSampler, uv, 0.0);
      let c = textureGather(0, colourMap, colourSampler, uv);
      // let d = textureSample(colourMap, colourSampler, uv);
      /* textureLoad(colourMap, vec2i(0), 0) */
    }`;
  it('counts each sampling call site once, bindings by kind, comments ignored', () => {
    expect(wgslLedger(wgsl, new Set(['colourMap']))).toEqual({
      sampleOps: 3,
      ownSampleOps: 2,
      sampledTextures: 2,
      ownSampledTextures: 1,
      samplers: 1,
      storageTextures: 1,
      storageBuffers: 1,
    });
    expect(wgslLedger('')).toEqual({
      sampleOps: 0,
      ownSampleOps: 0,
      sampledTextures: 0,
      ownSampledTextures: 0,
      samplers: 0,
      storageTextures: 0,
      storageBuffers: 0,
    });
  });
  it('Derived samples: triplanar colour + data = 6, plus a normal texture = 9', () => {
    expect(materialSamples([{ projections: 3, lookups: 2, taps: 1 }])).toBe(6);
    expect(materialSamples([{ projections: 3, lookups: 3, taps: 1 }])).toBe(9);
    expect(materialSamples([])).toBe(0);
    expect(() => materialSamples([{ projections: 1.5, lookups: 1, taps: 1 }])).toThrow(/projections/);
  });
});

describe('lens-flare geometry', () => {
  const right: [number, number, number] = [1, 0, 0];
  const up: [number, number, number] = [0, 1, 0];
  const fwd: [number, number, number] = [0, 0, -1];
  it('projects the optical axis to the centre and a 45-degree source at 90 degrees FOV to the edge', () => {
    expect(projectSource([0, 0, -1], right, up, fwd, 1, Math.PI / 2)).toEqual([0.5, 0.5]);
    const p = projectSource([1, 0, -1], right, up, fwd, 1, Math.PI / 2);
    expect(p[0]).toBeCloseTo(1, 12);
    expect(p[1]).toBeCloseTo(0.5, 12);
    expect(() => projectSource([0, 0, -1], right, up, fwd, 0, 1)).toThrow(RangeError);
  });
  it('ghost centres lie on the line from the source through the centre', () => {
    expect(ghostCentre([0.9, 0.1], 0)).toEqual([0.9, 0.1]);
    expect(ghostCentre([0.9, 0.1], 1)).toEqual([0.5, 0.5]);
    const g = ghostCentre([0.9, 0.1], 1.7);
    expect(distanceToLine(g, [0.9, 0.1], [0.5, 0.5])).toBeCloseTo(0, 12);
    expect(imageGhostT(-0.5)).toBe(1.5);
    expect(() => imageGhostT(0)).toThrow(RangeError);
    expect(distanceToLine([3, 4], [0, 0], [0, 0])).toBe(5);
  });
  it('field cosine and the pupil axis ratio floor of 0.34', () => {
    expect(fieldCos([0, 0, -1], fwd)).toBe(1);
    expect(fieldCos([0, 0, 1], fwd)).toBe(0);
    expect(fieldCos([1, 0, -1], fwd)).toBeCloseTo(Math.SQRT1_2, 12);
    expect(pupilAxisRatio(0.9)).toBe(0.9);
    expect(pupilAxisRatio(0.1)).toBe(0.34);
  });
  it('hot response: 0 below 4, (L/14 + 0.18) above 18, capped at 4 + 0.18', () => {
    const c = [4, 18, 14, 4, 0.18];
    expect(hotOf(3.9, c)).toBe(0);
    expect(hotOf(28, c)).toBeCloseTo(2.18, 12);
    expect(hotOf(100, c)).toBeCloseTo(4.18, 12);
    expect(hotOf(11, c)).toBeCloseTo(0.5 * (11 / 14 + 0.18), 12);
  });
  it('visibility: facing smoothstep times the linear off-frame fade', () => {
    expect(beyondFrame([0.5, 0.5])).toBe(0);
    expect(beyondFrame([1.18, 0.5])).toBeCloseTo(0.18, 12);
    expect(visibilityOf(1, [1.18, 0.5], 0.015, 0.12, 0.36)).toBeCloseTo(0.5, 12);
    expect(visibilityOf(0.0675, [0.5, 0.5], 0.015, 0.12, 0.36)).toBeCloseTo(0.5, 12);
    expect(visibilityOf(1, [-0.5, 0.5], 0.015, 0.12, 0.36)).toBe(0);
  });
  it('elliptical distance in the radial/tangential basis', () => {
    expect(ellipseDistanceOf([0.5, 0], [1, 0], 0.5, 1)).toBeCloseTo(1, 12);
    expect(ellipseDistanceOf([0, 1], [1, 0], 0.5, 1)).toBeCloseTo(1, 12);
    expect(ellipseDistanceOf([0, 0.5], [0, 1], 0.5, 1)).toBeCloseTo(1, 12);
  });
  it('star: one horizontal ray, gain applied, mirrored pairs counted twice', () => {
    const h = [{ angleDeg: 0, mirrored: false, cross: 100, along: 2 }];
    expect(starOf([0, 0], h, 0.34)).toBeCloseTo(0.34, 12);
    expect(starOf([0.5, 0], h, 1)).toBeCloseTo(Math.exp(-1), 12);
    expect(starOf([0, 0.1], h, 1)).toBeCloseTo(Math.exp(-1), 12);
    expect(starOf([0, 0], [{ angleDeg: 20, mirrored: true, cross: 1, along: 1 }], 1)).toBeCloseTo(2, 12);
  });
  it('detectHdrSun: weighted centroid above 22% of the peak within max(5, floor(0.018 min)) px', () => {
    const w = 20;
    const l = new Float64Array(w * w);
    l[5 * w + 5] = 10;
    l[5 * w + 6] = 10;
    l[5 * w + 7] = 2; // below 22% of 10: left out
    l[15 * w + 15] = 9; // bright but beyond the radius
    const s = detectHdrSun(l, w, w, 5, 0.018, 0.22)!;
    expect(s.radius).toBe(5);
    expect(s.x).toBeCloseTo(5.5, 12);
    expect(s.y).toBeCloseTo(5, 12);
    expect(detectHdrSun(new Float64Array(4), 2, 2, 5, 0.018, 0.22)).toBeNull();
    expect(detectHdrSun(new Float64Array(1000 * 400), 1000, 400, 5, 0.018, 0.22)).toBeNull();
    expect(() => detectHdrSun(l, 3, 3, 5, 0.018, 0.22)).toThrow(RangeError);
  });
  it('bilinear filtering at texel centres, between them and clamped to the edge', () => {
    const data = [0, 10, 20, 30]; // 2 x 2, one channel
    expect(bilinear(data, 2, 2, 1, 0, [0.25, 0.25])).toBe(0);
    expect(bilinear(data, 2, 2, 1, 0, [0.5, 0.25])).toBeCloseTo(5, 12);
    expect(bilinear(data, 2, 2, 1, 0, [0.5, 0.5])).toBeCloseTo(15, 12);
    expect(bilinear(data, 2, 2, 1, 0, [0, 0])).toBe(0);
    expect(bilinear(data, 2, 2, 1, 0, [1, 1])).toBe(30);
  });
});

describe('aurora slab and probe geometry', () => {
  const lower: [number, number, number] = [-250, 50, -500];
  const upper: [number, number, number] = [250, 125, 500];
  it('intersects the slab from below, rejects rays that miss, enters at 1e-4 from inside', () => {
    const up = slabInterval([0, 10, 0], [0, 1, 0], lower, upper);
    expect(up).toEqual({ entry: 40, exit: 115, hit: true });
    expect(slabInterval([0, 10, 0], [0, -1, 0], lower, upper).hit).toBe(false);
    expect(slabInterval([0, 10, 0], [1, 0, 0], lower, upper).hit).toBe(false);
    expect(slabInterval([0, 60, 0], [0, 1, 0], lower, upper)).toEqual({ entry: 0.0001, exit: 65, hit: true });
  });
  it('maps probe texels to azimuth and elevation', () => {
    const d = probeDirection(0, 15, 32, 16, Math.PI / 2, [-0.5, 0.5]);
    expect(elevationDeg(d)).toBeCloseTo(0, 9);
    expect(elevationDeg(probeDirection(0, 0, 32, 16, Math.PI / 2, [0, -0.5]))).toBeCloseTo(90, 9);
  });
  it('density diagnostic points span the slab, heights cycling through 8 levels', () => {
    expect(densityProbePoint(0, 0, 100, 50, lower, upper)).toEqual([-247.5, 50 + 75 / 16, -490]);
    expect(densityProbePoint(99, 49, 100, 50, lower, upper)[0]).toBeCloseTo(247.5, 12);
    expect(densityProbePoint(3, 4, 100, 50, lower, upper)[1]).toBeCloseTo(50 + 75 * (7.5 / 8), 12);
  });
  it("the seed's warped coordinate, octave base and filament density", () => {
    const c = {
      scale: 0.04,
      timeY: 2,
      zScale: 0.225,
      timeZ: 0.5,
      seed: 19.6,
      seedX: 17.3,
      seedZ: 29.1,
      heightX: 0.3,
      cosAmplitude: 5.5,
      cosFrequency: 0.005,
      noiseX: 0.02,
    };
    const q = warpedCoordinate([100, 125, 0], 1, 0.5, 50, 75, c);
    expect(q[0]).toBeCloseTo(4 + 19.6 * 17.3 + 0.3 + 5.5 + 0.01, 9);
    expect(q[1]).toBeCloseTo(0.08, 12);
    expect(q[2]).toBeCloseTo(0.02 + 19.6 * 29.1, 9);
    expect(octaveBase([0, 0, 0], [1, 0.5, 0.25])).toBe(1);
    expect(octaveBase([1, 0, 1], [1, 0.5, 0.25])).toBeCloseTo(0.5 / 1.75, 12);
    expect(() => octaveBase([0], [1, 2])).toThrow(RangeError);
    const f = { heightScale: 0.006, offset: 0.48, noiseY: 0.015, numerator: 0.55, power: 12, cosFrequency: 0.13 };
    // base 0, at the floor, no noise: |shape| = 0.48, envelope (0.55 / 0.48)^12; cos(0) = 1.
    const d = filamentDensity(0, 0, 0, 0, f);
    expect(d.envelope).toBeCloseTo((0.55 / 0.48) ** 12, 9);
    expect(d.density).toBeCloseTo(d.envelope, 9);
    expect(filamentDensity(0, 0, 0, Math.PI / 0.13, f).density).toBe(0);
  });
  it('two-colour fit: exact on the plane, a residual and negative weights off it', () => {
    const a: [number, number, number] = [0.35, 1, 0.01];
    const b: [number, number, number] = [0, 0.67, 1];
    const on = twoColourFit([0.7, 2.67, 1.02], a, b);
    expect(on.a).toBeCloseTo(2, 9);
    expect(on.b).toBeCloseTo(1, 9);
    expect(on.residual).toBeCloseTo(0, 9);
    expect(twoColourFit([1, 0, 0], a, b).residual).toBeGreaterThan(0.5);
    expect(() => twoColourFit([1, 1, 1], a, a)).toThrow(RangeError);
    expect(angleBetween([1, 0, 0], [0, 2, 0])).toBeCloseTo(Math.PI / 2, 12);
  });
});

describe('hologram handover', () => {
  it('reads cycle, shapes and progress from absolute time', () => {
    expect(handoverState(0, 3)).toEqual({ cycle: 0, current: 0, next: 1, progress: 0 });
    const s = handoverState(8.75, 3);
    expect(s.cycle).toBe(2);
    expect([s.current, s.next]).toEqual([2, 0]);
    expect(s.progress).toBeCloseTo(0.5, 12);
    expect(handoverState(11, 3).progress).toBe(1);
    expect(() => handoverState(-1, 3)).toThrow(RangeError);
    expect(() => handoverState(1, 0)).toThrow(RangeError);
  });
  it('glitch gate: exactly 0 below the 0.5 edge, 1 at the seed sum 1, smoothstep between', () => {
    const seed = [3.45, 8.76, 0.5, 1];
    expect(glitchGate(0, seed)).toBe(0);
    // gt = pi/2: (1 * sin(3.45 pi/2) + sin(8.76 pi/2)) / 3, by hand.
    const x = (Math.sin((3.45 * Math.PI) / 2) + Math.sin((8.76 * Math.PI) / 2)) / 3;
    const u = Math.min(Math.max((x - 0.5) / 0.5, 0), 1);
    expect(glitchGate(Math.PI / 2, seed)).toBeCloseTo(u * u * (3 - 2 * u), 12);
    expect(glitchGate(1, [0, 0, -1, 0])).toBeCloseTo(1, 12);
  });
  it("Euler(x, y, 0) in three's XYZ order; the handover frames end at the time and stay non-negative", () => {
    eulerXY(0, 0).forEach((row, r) => row.forEach((v, c) => expect(v).toBeCloseTo(r === c ? 1 : 0, 15)));
    const r = eulerXY(Math.PI / 2, 0);
    expect(r[1]![2]).toBeCloseTo(-1, 12);
    expect(r[2]![1]).toBeCloseTo(1, 12);
    expect(eulerXY(0, Math.PI / 2)[0]![2]).toBeCloseTo(1, 12);
    expect(handoverSequenceTimes(8.675).at(-1)).toBe(8.675);
    expect(handoverSequenceTimes(8.675)[0]).toBeCloseTo(4.175, 12);
    expect(Math.min(...handoverSequenceTimes(1))).toBe(0);
  });
  it('shares one sweep range over the union of the shapes', () => {
    expect(
      sharedSweepRange(
        [
          { minY: -1, maxY: 1 },
          { minY: -0.5, maxY: 2 },
        ],
        3,
      ),
    ).toEqual({ min: 1.9, max: 5.1 });
    expect(() => sharedSweepRange([], 0)).toThrow(RangeError);
  });
});

describe('reentry shell and wake', () => {
  it('facing mask: smoothstep(0.18, 0.96) of saturate(N . -fall); the midpoint edge is 1/2', () => {
    expect(smoothstep(0.18, 0.96, 0.57)).toBeCloseTo(0.5, 12);
    expect(facingMask([0, 0, 2], [0, 0, -1], 0.18, 0.96)).toBe(1);
    expect(facingMask([0, 0, 1], [0, 0, 1], 0.18, 0.96)).toBe(0);
    expect(() => facingMask([0, 0, 0], [0, 0, 1], 0.18, 0.96)).toThrow(RangeError);
  });
  it('shell bands: at p . fall = 0 and no flow every band is band(0) = 0.5 + 0.25 sin 1.3', () => {
    expect(band(0)).toBeCloseTo(0.5 + 0.25 * 0.963558185417193, 12);
    const c = {
      coarseFrequency: 3.6,
      fineFrequency: 11.2,
      coarseMix: 0.62,
      fineMix: 0.38,
      filamentExponent: 3.1,
      timeSpeed: 5.4,
      flowSpeed: 0.08,
    };
    const n = shellNoise([0, 1, 0], [1, 0, 0], 0, 0, c);
    expect(n.coarse).toBeCloseTo(0.740889546, 8);
    expect(n.noise).toBeCloseTo(0.62 * 0.740889546 + 0.38 * 0.740889546 ** 3.1, 8);
    // 1 s of time and 10 of external flow shift every band's phase by -(5.4 + 0.8)
    expect(shellNoise([0, 0, 0], [1, 0, 0], 1, 10, c).coarse).toBeCloseTo(band(-6.2), 12);
    expect(shellNoise([0.5, 0, 0], [1, 0, 0], 0, 0, c).fine).toBeCloseTo(band(5.6), 12);
  });
  it('capsule profile: the front ring starts at half the profile length; the tail ring spread by hand', () => {
    const w = { profileLength: 1.11, profileRadius: 0.102, trailLength: 2.325, expansion: 1.9 };
    const front = wakeVertex(w, 0, 0, 52, 26);
    expect(front[0]).toBeCloseTo(0.555, 12);
    expect(front[1]).toBe(0);
    expect(front[2]).toBe(-0);
    // t = 1: turbulence 1 + sin(8.7) 0.1 = 1.066296923, (0.453 * 1.1 + 0.102 * 2.9) * turbulence
    const tail = wakeVertex(w, 0, 26, 52, 26);
    expect(tail[0]).toBeCloseTo(0.846746, 6);
    expect(tail[2]).toBeCloseTo(-2.325, 12);
    // a quarter turn lies on the straight top of the stadium's +x cap at height radius
    expect(wakeVertex(w, 13, 0, 52, 26)[1]).toBeCloseTo(0.102, 12);
  });
  it('wake frame: projected up, right = up x forward, local right when up is parallel', () => {
    expect(wakeFrame([2, 0, 0])).toEqual({ forward: [1, 0, 0], up: [0, 1, 0], right: [0, 0, -1] });
    const parallel = wakeFrame([0, -1, 0]);
    expect(parallel.up).toEqual([1, 0, 0]);
    expect(parallel.right.map((v) => v + 0)).toEqual([0, 0, -1]);
    expect(() => normalize([0, 0, 0])).toThrow(RangeError);
  });
  it('support of an ellipsoid and the shortfall of a 128 x 64 tessellation', () => {
    expect(ellipsoidSupport([0.75, 0.16, 0.32], [1, 0, 0])).toBe(0.75);
    expect(ellipsoidSupport([3, 4, 1], [Math.SQRT1_2, Math.SQRT1_2, 0])).toBeCloseTo(5 * Math.SQRT1_2, 12);
    expect(tessellatedSupportShortfall(128, 64)).toBeCloseTo(1 - Math.cos((Math.SQRT2 * Math.PI) / 128), 15);
    expect(tessellatedSupportShortfall(128, 64)).toBeCloseTo(6.0236e-4, 7);
  });
  it('colour hierarchy: channel orders per term', () => {
    const good = { core: [1, 0.6, 0.2], envelope: [0.7, 0.1, 0.9], sheath: [0.3, 0.5, 1], shock: [0.6, 0.7, 1] } as const;
    expect(hierarchyViolations({ ...good } as never)).toEqual([]);
    expect(hierarchyViolations({ ...good, core: [0.2, 0.6, 1], shock: [1, 1, 0.2] } as never)).toEqual(['core', 'shock']);
  });
});

describe('GTAO tiers', () => {
  const full = {
    samples: 16,
    resolutionScale: 0.5,
    normalFromMrt: true,
    denoiseNodes: 1,
    inlineDenoiseNodes: 0,
    temporalFiltering: false,
    traaNodes: 0,
  };
  it('accepts the Full tier as authored and names each broken constraint', () => {
    expect(tierViolations('full', full)).toEqual([]);
    expect(tierViolations('full', { ...full, inlineDenoiseNodes: 1 })).toEqual([
      '1 inline DenoiseNode(s), the tier materialises denoise with rtt()',
    ]);
    expect(tierViolations('full', { ...full, samples: 8, normalFromMrt: false })).toHaveLength(2);
    expect(tierViolations('balanced', { ...full, samples: 12, temporalFiltering: true, traaNodes: 1 })).toEqual([
      'temporal rotation or TRAA present, the tier keeps no temporal history',
    ]);
    expect(tierViolations('constrained', { ...full, resolutionScale: 0.25, samples: 8, temporalFiltering: true })).toEqual([
      'temporal rotation without a TRAA resolve',
    ]);
  });
});

describe('derivative sites in WGSL', () => {
  it('counts derivatives and implicit-derivative samples, and those inside any branch or loop', () => {
    const code = `
      struct S { a : f32 };
      fn main(@location(0) uv : vec2<f32>) -> @location(0) vec4<f32> {
        let n = vec3<f32>(dpdx(uv.x), dpdyFine(uv.y), fwidth(uv.x));
        var c = textureSample(t, s, uv);
        if (uv.x > 0.5) {
          c = c + vec4<f32>(dpdx(uv.y));
        } else if (uv.y > 0.5) {
          for (var i = 0; i < 2; i++) { c = c + textureSampleBias(t, s, uv, 1.0); }
        }
        let l = textureSampleLevel(t, s, uv, 0.0); // dpdx(uv) in a comment
        return c;
      }`;
    expect(derivativeSites(code)).toEqual({ total: 6, inControlFlow: 2 });
    expect(derivativeSites('')).toEqual({ total: 0, inControlFlow: 0 });
  });
});
