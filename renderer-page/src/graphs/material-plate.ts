import * as THREE from 'three/webgpu';
import { bumpMap, color, dFdx, dFdy, float, fwidth, mix, mx_noise_float, normalView, positionLocal, positionWorld, smoothstep, sqrt, uv, vec2, vec4 } from 'three/tsl';
import type { ArmBuilder, ReadbackView } from './types.js';
import { describeTarget, hdrTarget } from './targets.js';

/**
 * A flat plate carrying the antique-gold / walnut cause graph:
 * stable coordinates -> structural fields -> identity weights -> causal modifiers
 * -> derivative normals and specular AA -> NodeMaterial slots.
 * Plus three probe plates under uniform radiance that measure dielectric F0.
 */
export const buildMaterialPlate: ArmBuilder<'material-plate'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
  camera.position.set(0, 0, 2);

  // Stable coordinates, in metres, from the declared projection.
  const coordinates = {
    uv: uv().mul(2),
    object: positionLocal.xy,
    world: positionWorld.xy,
  }[graph.projection];
  const p = coordinates.mul(float(1 / graph.textureScaleMeters));

  // Structural fields shared by every channel.
  const grain = mx_noise_float(p.mul(vec2(1, 12)));
  const rings = smoothstep(0.35, 0.65, grain.mul(0.5).add(0.5));
  const tarnishField = mx_noise_float(p.mul(0.6).add(7.1));

  // Identity weights, filtered only across their projected footprint.
  const split = uv().x.sub(0.5);
  const both = graph.identities.length === 2;
  const first = graph.identities[0];
  const goldWeight = both ? smoothstep(fwidth(split).negate(), fwidth(split), split) : float(first === 'antique-gold' ? 1 : 0);
  const tarnishWidth = fwidth(tarnishField);
  const tarnish = smoothstep(float(0.45).sub(tarnishWidth), float(0.45).add(tarnishWidth), tarnishField);

  // Gold is a conductor; tarnish is a separate dielectric identity, not fractional metalness.
  const goldMetal = goldWeight.mul(tarnish.oneMinus());
  const walnutColor = mix(color(0.12, 0.055, 0.025), color(0.2, 0.1, 0.045), rings);
  const goldColor = mix(color(0.95, 0.7, 0.32), color(0.12, 0.1, 0.07), tarnish);
  const baseColor = mix(walnutColor, goldColor, goldWeight);
  const baseRoughness = mix(float(0.5).add(rings.mul(0.15)), mix(float(0.28), float(0.65), tarnish), goldWeight);

  // One height evaluation drives the normal and the removed-slope variance.
  const heightMeters = mix(rings, grain.mul(0.5).add(0.5), goldWeight).mul(graph.heightScaleMeters / graph.metersPerWorldUnit);
  const normal = bumpMap(heightMeters, float(1));
  const dn = dFdx(normalView).dot(dFdx(normalView)).add(dFdy(normalView).dot(dFdy(normalView)));
  // Box-filter variance of material detail only (r185 adds the geometric term itself).
  const alpha = baseRoughness.mul(baseRoughness).add(dn.div(12).min(0.18));
  const roughness = sqrt(alpha).min(1);

  const material = new THREE.MeshPhysicalNodeMaterial();
  material.colorNode = baseColor;
  material.metalnessNode = goldMetal;
  material.roughnessNode = roughness;
  material.normalNode = normal;
  material.envNode = UNIFORM_RADIANCE;

  const plate = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), material);
  const scene = new THREE.Scene();
  scene.add(plate);
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(0.5).translateZ(1));

  const metalnessScene = new THREE.Scene();
  const metalnessView = new THREE.MeshBasicNodeMaterial();
  metalnessView.colorNode = vec4(goldMetal, goldMetal, goldMetal, 1);
  metalnessScene.add(new THREE.Mesh(plate.geometry, metalnessView));

  const hdr = hdrTarget(width, height, 'plate-hdr');
  const metalnessTarget = hdrTarget(width, height, 'metalness-channel');
  const draw = (target: THREE.RenderTarget, s: THREE.Scene) => () => {
    renderer.setRenderTarget(target);
    renderer.render(s, camera);
  };

  const probes = f0Probes(graph.f0ProbeIor, plate.geometry);
  const probeTargets = probes.map((probe) => ({ ...probe, target: hdrTarget(width, height, `f0-${probe.name}`) }));

  const views: ReadbackView[] = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw: draw(hdr, scene) },
    { name: 'metalness', role: 'channel.metalness', target: metalnessTarget, texelType: 'float16', draw: draw(metalnessTarget, metalnessScene) },
    ...probeTargets.map((p) => ({ name: `f0-${p.name}`, role: `probe.${p.name}`, target: p.target, texelType: 'float16' as const, draw: draw(p.target, p.scene) })),
  ];

  return {
    draw: draw(hdr, scene),
    views,
    passes: () => [{ name: 'forward', kind: 'scene', attachments: describeTarget(hdr, () => ['output']) }],
    nodeCounts: () => ({}),
    facts: {
      'built.dielectric-probe-ior': probes[0]!.material.ior,
      'built.identity-count': graph.identities.length,
    },
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      metalnessView.dispose();
      for (const p of probes) p.material.dispose();
      plate.geometry.dispose();
    },
  };
};

/** Radiance 1 from every direction: a non-texture envNode is used as the radiance itself, no PMREM. */
const UNIFORM_RADIANCE = color(1, 1, 1);

/**
 * Mirror plates at normal incidence: a black dielectric of the probe ior and black / white
 * conductors. Reflected radiance is F0*A + B for the same A, B at equal roughness and N.V, so
 * F0 = (L_dielectric - L_black) / (L_white - L_black) is measured without knowing A or B.
 */
function f0Probes(ior: number, geometry: THREE.BufferGeometry) {
  const specs = [
    { name: 'dielectric', colour: 0, metalness: 0 },
    { name: 'conductor-black', colour: 0, metalness: 1 },
    { name: 'conductor-white', colour: 1, metalness: 1 },
  ];
  return specs.map((s) => {
    const material = new THREE.MeshPhysicalNodeMaterial({ color: new THREE.Color(s.colour, s.colour, s.colour), metalness: s.metalness, roughness: 0, ior });
    material.envNode = UNIFORM_RADIANCE;
    const scene = new THREE.Scene();
    scene.add(new THREE.Mesh(geometry, material));
    return { name: s.name, material, scene };
  });
}
