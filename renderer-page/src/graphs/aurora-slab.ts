import * as THREE from 'three/webgpu';
import { Fn, If, Loop, abs, cos, dot, float, floor, fract, int, length, max, min, mix, normalize, pow, screenCoordinate, sin, step, tan, uniform, vec2, vec3, vec4 } from 'three/tsl';
import type { ArmBuilder, ReadbackView } from './types.js';
import { describeTarget, hdrTarget } from './targets.js';

type F = THREE.Node<'float'>;
type V2 = THREE.Node<'vec2'>;
type V3 = THREE.Node<'vec3'>;

/** The seed's calibrated curtain constants (volumetric-aurora-curtains reference). */
const SLAB = { lower: [-250, 50, -500], upper: [250, 125, 500], floor: 50, depth: 75 } as const;
const OBSERVER = [0, 10, 0] as const;
const SEED = 19.6;
const RADIANCE_MULTIPLIER = 0.05;

const hash3 = (p: V3) => fract(sin(dot(p, vec3(127.1, 311.7, 74.7))).mul(43758.5453));
const hash1 = (x: F) => fract(sin(x.mul(91.3458)).mul(47453.5453));
const hash2 = (p: V2) => fract(sin(dot(p, vec2(12.9898, 78.233))).mul(43758.5453));

/** Trilinearly interpolated value noise. */
const valueNoise = Fn(([p]: [V3]) => {
  const i = floor(p);
  const f = fract(p);
  const u = f.mul(f).mul(f.mul(-2).add(3));
  const corner = (x: number, y: number, z: number) => hash3(i.add(vec3(x, y, z)));
  const x00 = mix(corner(0, 0, 0), corner(1, 0, 0), u.x);
  const x10 = mix(corner(0, 1, 0), corner(1, 1, 0), u.x);
  const x01 = mix(corner(0, 0, 1), corner(1, 0, 1), u.x);
  const x11 = mix(corner(0, 1, 1), corner(1, 1, 1), u.x);
  return mix(mix(x00, x10, u.y), mix(x01, x11, u.y), u.z);
});

const lineNoise = Fn(([x]: [F]) => {
  const i = floor(x);
  const f = fract(x);
  return mix(hash1(i), hash1(i.add(1)), f.mul(f).mul(f.mul(-2).add(3)));
});

/** Warped curtain density at world point p (seed equations, exact constants). */
const curtainDensity = Fn(([p, timeFlow]: [V3, F]) => {
  const h = p.y.sub(SLAB.floor).div(SLAB.depth);
  const q = vec3(p.x, timeFlow.mul(2), p.z.mul(0.225).add(timeFlow.mul(0.5))).mul(0.04).toVar();
  q.x.addAssign(SEED * 17.3);
  q.z.addAssign(SEED * 29.1);
  q.x.addAssign(h.mul(0.3).add(cos(p.z.mul(0.005)).mul(5.5)));
  q.x.addAssign(lineNoise(p.z.mul(0.1).add(timeFlow.mul(2))).mul(0.02));
  const base = valueNoise(q).oneMinus().mul(1)
    .add(valueNoise(q.mul(2)).oneMinus().mul(0.5))
    .add(valueNoise(q.mul(4)).oneMinus().mul(0.25))
    .div(1.75);
  const shape = vec3(base, p.y.sub(SLAB.floor), base).mul(vec3(1, 0.006, 1)).toVar();
  shape.y.addAssign(0.48);
  shape.y.addAssign(lineNoise(timeFlow.add(q.z)).mul(0.015));
  shape.y.addAssign(lineNoise(timeFlow.mul(-2).add(q.z)).mul(0.015));
  return max(0, pow(float(0.55).div(max(length(shape), 1e-7)), 12).mul(cos(q.x.mul(0.13))));
});

/**
 * Finite emissive slab, uniform ray steps, start jitter of a quarter step, step-length-weighted
 * accumulation without extinction. The screen material reconstructs the raster ray from the
 * drawing-buffer size, vertical FOV and camera basis.
 */
export const buildAuroraSlab: ArmBuilder<'aurora-slab'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const steps = uniform(graph.steps, 'int');
  const time = uniform(graph.timeSeconds);
  const intensity = uniform(graph.intensity);
  const resolution = uniform(new THREE.Vector2(width, height));
  const fov = uniform((graph.fovDeg * Math.PI) / 180);
  const camera = new THREE.PerspectiveCamera(graph.fovDeg, width / height, 0.1, 5000);
  camera.position.set(...OBSERVER);
  camera.rotation.set((graph.pitchDeg * Math.PI) / 180, 0, 0, 'YXZ');
  camera.updateMatrixWorld();
  const basis = uniform(new THREE.Matrix3().setFromMatrix4(camera.matrixWorld));

  const radiance = Fn(() => {
    // WebGPU fragment y grows downward; the camera's y grows upward.
    const screen = vec2(screenCoordinate.x.sub(resolution.x.mul(0.5)), resolution.y.mul(0.5).sub(screenCoordinate.y));
    const focal = resolution.y.mul(0.5).div(tan(fov.mul(0.5)));
    const dir = normalize(basis.mul(vec3(screen.x, screen.y, focal.negate())));
    const origin = vec3(...OBSERVER);
    const signs = step(0, dir).mul(2).sub(1);
    const inv = vec3(1).div(signs.mul(max(abs(dir), 1e-8)));
    const t0 = vec3(...SLAB.lower).sub(origin).mul(inv);
    const t1 = vec3(...SLAB.upper).sub(origin).mul(inv);
    const tNear = min(t0, t1);
    const tFar = max(t0, t1);
    const entryRaw = max(max(tNear.x, tNear.y), tNear.z);
    const exit = min(min(tFar.x, tFar.y), tFar.z);
    // A ray that starts inside the box enters at 0.0001 world units.
    const entry = entryRaw.lessThanEqual(0).select(float(0.0001), entryRaw);
    const sum = vec3(0).toVar();
    If(entry.lessThan(exit).and(exit.greaterThan(0)), () => {
      const stepLength = exit.sub(entry).div(float(steps));
      const jitter = hash2(screenCoordinate.xy.add(vec2(time.mul(13), time.mul(27))));
      const t = entry.add(stepLength.mul(jitter).mul(0.25)).toVar();
      const timeFlow = time.mul(0.65);
      Loop({ start: int(0), end: steps }, () => {
        const p = origin.add(dir.mul(t));
        const tint = mix(vec3(0x59 / 255, 1, 0x03 / 255), vec3(0, 0xaa / 255, 1), p.y.sub(SLAB.floor).div(SLAB.depth).clamp(0, 1));
        sum.addAssign(tint.mul(curtainDensity(p, timeFlow)).mul(stepLength));
        t.addAssign(stepLength);
      });
    });
    return vec4(sum.mul(intensity).mul(RADIANCE_MULTIPLIER), 1);
  });

  const material = new THREE.NodeMaterial();
  material.fragmentNode = radiance();
  material.depthTest = false;
  material.depthWrite = false;
  const quad = new THREE.QuadMesh(material);
  const hdr = hdrTarget(width, height, 'aurora-hdr');
  const drawAt = (target: THREE.RenderTarget, n: number) => () => {
    steps.value = n;
    renderer.setRenderTarget(target);
    quad.render(renderer);
  };

  const stepViews: ReadbackView[] = graph.referenceSteps.map((n) => {
    const target = hdrTarget(width, height, `aurora-hdr-steps-${n}`);
    return { name: `hdr-steps-${n}`, role: `steps.${n}`, target, texelType: 'float16', draw: drawAt(target, n) };
  });
  const views: ReadbackView[] = [{ name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw: drawAt(hdr, graph.steps) }, ...stepViews];

  return {
    draw: drawAt(hdr, graph.steps),
    views,
    passes: () => [{ name: 'aurora-raymarch', kind: 'fullscreen', attachments: describeTarget(hdr, () => ['output']) }],
    nodeCounts: () => ({}),
    facts: { 'built.aurora-steps': graph.steps },
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
    },
  };
};
