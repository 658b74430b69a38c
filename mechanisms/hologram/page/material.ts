import {
  abs,
  cameraProjectionMatrix,
  cameraViewMatrix,
  Discard,
  dot,
  Fn,
  float,
  fract,
  fwidth,
  If,
  mix,
  modelWorldMatrix,
  normalize,
  normalLocal,
  normalViewGeometry,
  positionLocal,
  pow,
  sin,
  smoothstep,
  varying,
  vec2,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';

/**
 * The holographic projection shell (procedural-vfx seed, procedural-vfx-system reference):
 * squared Fresnel incidence with grazing falloff, world-height scanlines filtered by footprint
 * and faded to the band mean, a gated glitch band in world XZ, and index-gated participation in
 * a shared sweep range with complementary discards.
 */

type F = THREE.Node<'float'>;

export const BAND_MEAN = 0.25;
export const SCAN = { frequency: 20, speed: 0.2, keep: [0.25, 0.5] } as const;
export const TINT = [0.3, 0.85, 1.0] as const;

/** Shared per-frame state every shell of a set reads. */
export interface HandoverUniforms {
  time: THREE.UniformNode<'float', number>;
  current: THREE.UniformNode<'int', number>;
  next: THREE.UniformNode<'int', number>;
  progress: THREE.UniformNode<'float', number>;
}

export interface ShellOptions {
  /** What the fragment writes: the additive shell, or one diagnostic (opaque, coverage in alpha). */
  output: 'additive' | 'density' | 'fresnel' | 'height' | 'terms' | 'phase';
  /** Index-gated participation with this shape index and sweep range, or none. */
  handover: { index: number; minY: F; maxY: F } | null;
  glitch: boolean;
  scanlineFade: 'band-mean' | 'zero';
  scanlineFilter: 'footprint' | 'none';
  rimNormal: 'inverse-transpose' | 'model-basis';
  fresnelIncidence: 'abs' | 'signed';
}

const random = (p: THREE.Node<'vec2'>) => fract(sin(dot(p, vec2(12.9898, 78.233))).mul(43758.5453));

/**
 * The gated glitch band at a world position: glitchTime = time - worldY, gate = smoothstep(0.5,
 * 1, (sin(gt) sin(3.45 gt) + sin(8.76 gt)) / 3), and world XZ offset by (random(worldXZ + time) -
 * 0.5) * gate * 2.
 */
export function glitched(worldBase: THREE.Node<'vec3'>, time: F) {
  const gt = time.sub(worldBase.y);
  const gate = smoothstep(
    0.5,
    1,
    sin(gt)
      .mul(sin(gt.mul(3.45)))
      .add(sin(gt.mul(8.76)))
      .div(3),
  );
  const offset = random(worldBase.xz.add(time)).sub(0.5).mul(gate).mul(2);
  return { gate, world: vec3(worldBase.x.add(offset), worldBase.y, worldBase.z.add(offset)) };
}

export function shellMaterial(u: HandoverUniforms, o: ShellOptions): THREE.NodeMaterial {
  const m = new THREE.NodeMaterial();
  m.side = THREE.FrontSide;
  if (o.output === 'additive') {
    m.transparent = true;
    m.blending = THREE.AdditiveBlending;
    m.depthWrite = false;
  }

  // Vertex: world position, then the gated glitch band offsets world XZ.
  const worldBase = modelWorldMatrix.mul(vec4(positionLocal, 1)).xyz;
  const world = o.glitch ? glitched(worldBase, u.time).world : worldBase;
  const view = cameraViewMatrix.mul(vec4(world, 1));
  m.vertexNode = cameraProjectionMatrix.mul(view);
  const vWorld = varying(world, 'v_holoWorld');
  const vView = varying(view.xyz, 'v_holoView');
  // Incidence in view space: the inverse-transpose normalMatrix (three's normalViewGeometry), or
  // the known mistake of the bare model basis, which skews on a non-uniformly scaled instance.
  const normal =
    o.rimNormal === 'model-basis'
      ? normalize(varying(cameraViewMatrix.mul(modelWorldMatrix.mul(vec4(normalLocal, 0))).xyz, 'v_holoBasisNormal'))
      : normalViewGeometry;

  m.fragmentNode = Fn(() => {
    const y = vWorld.y;
    if (o.handover) {
      const { index, minY, maxY } = o.handover;
      const n = y.sub(minY).div(maxY.sub(minY));
      If(u.current.notEqual(index).and(u.next.notEqual(index)), () => Discard());
      If(u.current.equal(index).and(n.lessThan(u.progress)), () => Discard());
      If(u.next.equal(index).and(n.greaterThan(u.progress)), () => Discard());
    }
    const cycle = y.sub(u.time.mul(SCAN.speed)).mul(SCAN.frequency);
    const band = pow(fract(cycle), 3);
    // Periods crossed per pixel; fade the keep out between two samples per period and one.
    const keep = o.scanlineFilter === 'none' ? float(1) : float(1).sub(smoothstep(SCAN.keep[0], SCAN.keep[1], fwidth(cycle)));
    const density = mix(float(o.scanlineFade === 'zero' ? 0 : BAND_MEAN), band, keep);
    const v = normalize(vView.negate());
    // abs(): along a silhouette the interpolated normal faces away from the eye on some pixels;
    // a signed dot makes F > 1 there and the falloff blanks them.
    const facing = dot(normalize(normal), v);
    const fresnel = pow(float(1).sub(o.fresnelIncidence === 'signed' ? facing : abs(facing)), 2);
    const falloff = smoothstep(0.8, 0, fresnel);
    const alpha = density.mul(fresnel).add(fresnel.mul(1.25)).mul(falloff);
    if (o.output === 'density') return vec4(density, keep, 0, 1);
    // The scanline phase's input and the band before the keep, for a float32 view.
    if (o.output === 'phase') return vec4(y, band, keep, 1);
    if (o.output === 'fresnel') return vec4(fresnel, falloff, 0, 1);
    // Coverage is not in alpha here: the three terms and the alpha they make, on a covered pixel alpha > 0 or F = 0.
    if (o.output === 'terms') return vec4(density, fresnel, falloff, alpha);
    if (o.output === 'height') {
      const n = o.handover ? y.sub(o.handover.minY).div(o.handover.maxY.sub(o.handover.minY)) : float(0);
      return vec4(y, n, 0, 1);
    }
    return vec4(vec3(...TINT), alpha);
  })();
  return m;
}
