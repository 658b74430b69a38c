import { clearcoat, float, metalness, mix, positionLocal, roughness, sin, step, vec3 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { channelViews, drawCovered, packed, plateCamera, rgbView } from '../../shared/page/material-views.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { COATING_BELOW_X, DIRT_BELOW_Y, OXIDE } from '../masks.js';
import type { ResponseBundle } from '../params.js';

/**
 * A plate filling the plate camera's view: the substrate, oxide and dirt response bundles selected
 * by their own masks (dirt over oxide over substrate), so each pixel answers with one identity,
 * and a clearcoat coating whose mask is independent of them. Channel views of the lit material
 * read back the slots lighting used (metalness, roughness, clearcoat, base colour) and the masks.
 */
export const buildMaterialLayers: ArmBuilder<'material-layers'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = plateCamera();
  const p = positionLocal;
  const oxide = step(float(OXIDE.threshold), sin(p.x.mul(OXIDE.fx).add(OXIDE.phase)).mul(sin(p.y.mul(OXIDE.fy))));
  const dirt = step(p.y, float(DIRT_BELOW_Y));
  const coating = step(p.x, float(COATING_BELOW_X));
  const bundle = (b: ResponseBundle) => ({ color: vec3(...b.color), roughness: float(b.roughness), metalness: float(b.metalness) });
  const [s, o, d] = [bundle(graph.substrate), bundle(graph.oxide), bundle(graph.dirt)];
  // Separate bundles: each layer's mask selects its whole bundle. The known mistake: the substrate
  // tarnished by fractional metalness and blended colour, one identity doing the work of three.
  const layered = <T extends THREE.Node<'float'> | THREE.Node<'vec3'>>(sub: T, ox: T, di: T, weight: number) =>
    mix(mix(sub, ox, oxide.mul(weight)), di, dirt.mul(weight)) as unknown as T;
  const weight = graph.layering === 'separate-bundles' ? 1 : 0.6;
  const material = new THREE.MeshPhysicalNodeMaterial();
  material.colorNode = layered(s.color, o.color, d.color, weight);
  material.roughnessNode = layered(s.roughness, o.roughness, d.roughness, weight);
  material.metalnessNode = layered(s.metalness, o.metalness, d.metalness, weight);
  material.clearcoatNode = coating.mul(graph.coatingClearcoat);
  material.clearcoatRoughnessNode = float(0.1);
  material.envNode = UNIFORM_RADIANCE;

  const plate = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), material);
  const scene = new THREE.Scene();
  scene.add(plate);
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(0.3).translateZ(1));

  const hdr = hdrTarget(width, height, 'layers-hdr');
  const draw = () => drawCovered(renderer, hdr, () => renderer.render(scene, camera));
  const views: ReadbackView[] = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw },
    ...channelViews(
      renderer,
      scene,
      camera,
      [
        { name: 'response', role: 'channel.metalness-roughness-clearcoat', value: packed(metalness, roughness, clearcoat) },
        { name: 'base-colour', role: 'channel.base-colour', value: rgbView(material.colorNode as THREE.Node<'vec3'>) },
        { name: 'masks', role: 'channel.oxide-dirt-coating-masks', value: packed(oxide, dirt, coating) },
      ],
      width,
      height,
    ),
  ];
  return {
    draw,
    views,
    passes: () => [scenePass('forward', hdr)],
    nodeCounts: () => ({}),
    facts: {},
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      plate.geometry.dispose();
    },
  };
};
