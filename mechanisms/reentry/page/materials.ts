import {
  abs,
  cameraPosition,
  dot,
  Fn,
  float,
  mix,
  normalize,
  normalView,
  normalWorld,
  positionView,
  positionWorld,
  pow,
  saturate,
  sin,
  smoothstep,
  uniform,
  uv,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';

/**
 * Reentry shell and wake materials (procedural-vfx seed, procedural-vfx-system reference). The
 * shell's masks and noise follow the seed's formulas; the band shape, colour values and gains are
 * this graph's own (the seed names the colour hierarchy, not its values).
 */

type F = THREE.Node<'float'>;

/** Two incommensurate sines in [0, 1]: the band every noise term of the shell and wake reads. */
export const band = (u: F): F =>
  float(0.5)
    .add(sin(u.mul(2 * Math.PI)).mul(0.25))
    .add(sin(u.mul(2 * Math.PI * 1.618).add(1.3)).mul(0.25));

const C = {
  orange: [1.0, 0.42, 0.08],
  nearWhite: [1.0, 0.93, 0.82],
  magenta: [0.9, 0.08, 0.75],
  violet: [0.5, 0.12, 1.0],
  cyan: [0.1, 0.85, 1.0],
  white: [1.0, 1.0, 1.0],
  blue: [0.25, 0.45, 1.0],
} as const;
const colour = (c: readonly [number, number, number]) => vec3(...c);

export type ShellOutput = 'additive' | 'masks' | 'geometry' | 'normal' | 'core' | 'envelope' | 'sheath' | 'shock';

export interface ShellUniforms {
  /** Fall direction in world space (unit). */
  fall: THREE.UniformNode<'vec3', THREE.Vector3>;
  time: THREE.UniformNode<'float', number>;
  externalFlow: THREE.UniformNode<'float', number>;
}

/** The seed's pass state (`seed`) or three's default material state; diagnostics draw opaque with depth. */
function applyPassState(m: THREE.NodeMaterial, pass: 'seed' | 'default-material', layer: 'shell' | 'wake'): void {
  if (pass === 'default-material') return;
  m.transparent = true;
  m.blending = THREE.AdditiveBlending;
  m.depthWrite = false;
  m.side = THREE.DoubleSide;
  if (layer === 'shell') {
    // Pulled towards the camera so the shell wins against the hull it hugs at 1.005.
    m.polygonOffset = true;
    m.polygonOffsetFactor = -1;
    m.polygonOffsetUnits = -4;
  } else m.depthTest = false;
}

export function shellMaterial(
  u: ShellUniforms,
  o: { output: ShellOutput; facingLow: number; facingHigh: number; pass: 'seed' | 'default-material' },
): THREE.NodeMaterial {
  const m = new THREE.NodeMaterial();
  if (o.output === 'additive') applyPassState(m, o.pass, 'shell');
  else m.side = THREE.DoubleSide;
  m.fragmentNode = Fn(() => {
    const n = normalize(normalWorld);
    const p = positionWorld;
    const facing = saturate(dot(n, u.fall.negate()));
    const facingMask = smoothstep(o.facingLow, o.facingHigh, facing);
    // Two world-space bands moving along the fall direction.
    const flow = u.time.mul(5.4).add(u.externalFlow.mul(0.08));
    const along = dot(p, u.fall);
    const coarse = band(along.mul(3.6).sub(flow));
    const fine = band(along.mul(11.2).sub(flow));
    const filament = pow(fine, 3.1);
    const noise = coarse.mul(0.62).add(filament.mul(0.38));
    const fresnel = pow(float(1).sub(abs(dot(n, normalize(cameraPosition.sub(p))))), 2);
    // Core heat from flow-facing area; Fresnel envelope and outer sheath around the silhouette;
    // a shock band only where facing, rim and filaments coincide.
    const core = facingMask.mul(noise);
    const envelope = fresnel.mul(float(1).sub(facingMask.mul(0.5)));
    const sheath = smoothstep(0.35, 1, fresnel);
    const shock = smoothstep(0.6, 1, facing)
      .mul(smoothstep(0.05, 0.4, fresnel))
      .mul(filament);
    const terms = {
      core: mix(colour(C.orange), colour(C.nearWhite), core).mul(core).mul(2),
      envelope: mix(colour(C.magenta), colour(C.violet), fresnel).mul(envelope),
      sheath: mix(colour(C.violet), colour(C.cyan), sheath).mul(sheath).mul(0.5),
      shock: mix(colour(C.white), colour(C.blue), shock).mul(shock).mul(3),
    };
    if (o.output === 'masks') return vec4(facingMask, coarse, fine, noise);
    if (o.output === 'geometry') return vec4(p, 1);
    if (o.output === 'normal') return vec4(n, 1);
    if (o.output !== 'additive') return vec4(terms[o.output], 1);
    return vec4(terms.core.add(terms.envelope).add(terms.sheath).add(terms.shock), 1);
  })();
  return m;
}

export type WakeOutput = 'additive' | 'unit' | 'noise' | 'fades' | 'profile' | WakeColour;
/** The wake's separate colour terms, each alone (opaque) for the diagnostics. */
export type WakeColour = 'core-colour' | 'envelope-colour' | 'filament-colour';

/**
 * Wake shading: elliptical profile distance (how edge-on the tube is seen), a front gate, a tail
 * fade, coarse and fine longitudinal noise, Fresnel, and core / envelope / filament colours.
 * `unit` is the same shading without the layer's opacity; `noise` is (t, coarse, fine), `fades`
 * (t, front gate, tail fade), `profile` (t, profile term, Fresnel) and each colour term alone,
 * opaque, for the diagnostics.
 */
export function wakeMaterial(
  time: THREE.UniformNode<'float', number>,
  o: { output: WakeOutput; opacity: number; speed: number; scale: number; pass: 'seed' | 'default-material' },
): THREE.NodeMaterial {
  const m = new THREE.NodeMaterial();
  if (o.output === 'additive' || o.output === 'unit') applyPassState(m, o.pass, 'wake');
  else m.side = THREE.DoubleSide;
  const opacity = uniform(o.output === 'unit' ? 1 : o.opacity);
  m.fragmentNode = Fn(() => {
    const t = uv().y;
    const edgeOn = float(1).sub(abs(dot(normalize(normalView), normalize(positionView.negate()))));
    const profile = smoothstep(0, 1, float(1).sub(edgeOn));
    const frontGate = smoothstep(0, 0.06, t);
    const tailFade = float(1).sub(smoothstep(0.45, 1, t));
    const coarse = band(t.mul(4 * o.scale).sub(time.mul(o.speed)));
    const fine = band(t.mul(13 * o.scale).sub(time.mul(o.speed * 1.7)));
    if (o.output === 'noise') return vec4(t, coarse, fine, 1);
    if (o.output === 'fades') return vec4(t, frontGate, tailFade, 1);
    const fresnel = pow(edgeOn, 2);
    if (o.output === 'profile') return vec4(t, profile, fresnel, 1);
    const filament = pow(fine, 3.1);
    const noise = coarse.mul(0.62).add(filament.mul(0.38));
    // Core and envelope colours split by the Fresnel (together mix(orange, magenta, fresnel)), filaments in cyan.
    const terms: Record<WakeColour, THREE.Node<'vec3'>> = {
      'core-colour': colour(C.orange).mul(float(1).sub(fresnel)).mul(profile.add(0.25)),
      'envelope-colour': colour(C.magenta).mul(fresnel).mul(profile.add(0.25)),
      'filament-colour': colour(C.cyan).mul(filament).mul(0.4),
    };
    if (o.output !== 'additive' && o.output !== 'unit') return vec4(terms[o.output], 1);
    const rgb = terms['core-colour'].add(terms['envelope-colour']).add(terms['filament-colour']);
    return vec4(rgb.mul(frontGate).mul(tailFade).mul(noise).mul(opacity).mul(1.5), 1);
  })();
  return m;
}

/** View depth of the nearest surface, opaque: the occluder assumption is checked against it. */
export function depthMaterial(): THREE.NodeMaterial {
  const m = new THREE.NodeMaterial();
  m.side = THREE.DoubleSide;
  m.fragmentNode = vec4(positionView.z.negate(), 0, 0, 1);
  return m;
}
