import { bool, color, float, instancedBufferAttribute, mx_noise_float, positionGeometry, uniform, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { deviceLimitFacts, drawCovered, drawWithShadows, renderObjectOf } from '../../shared/page/material-views.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { MATERIAL_INSTANCES_FACTS } from '../facts.js';

/**
 * N quads with per-instance dissolve: one InstancedMesh, one material, the threshold an instance
 * attribute read by maskNode (r185 reuses maskNode for the shadow pass when maskShadowNode is
 * null). A directional light straight down casts an unfiltered (BasicShadowMap) shadow onto a
 * receiver below; the casters sit on layer 1, which only the shadow camera and the mask camera see.
 * - `visible-mask`: the casters through a camera equal to the shadow camera (alpha = coverage);
 * - `shadow-mask`: the lit receiver through the same projection (layer 0 only; its radiance is 0
 *   where shadowed), so pixel (x, y) of both views is the same shadow-map texel.
 */
export const buildMaterialInstances: ArmBuilder<'material-instances'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const n = graph.instances;
  const cols = Math.ceil(Math.sqrt(n));
  const rows = Math.ceil(n / cols);
  const cell = 2 / Math.max(cols, rows);
  const quad = new THREE.PlaneGeometry(cell * 0.8, cell * 0.8, 1, 1);
  const thresholds = Array.from({ length: n }, (_, i) => {
    const h = (i * 0.6180339887) % 1;
    return Math.min(1, Math.max(0, graph.dissolveThreshold + graph.dissolveSpread * (h - 0.5)));
  });
  const at = (i: number) => new THREE.Vector3(-1 + cell * ((i % cols) + 0.5), 1 - cell * (Math.floor(i / cols) + 0.5), 0);

  // The dissolve field (one for every instance) in [0, 0.999]: threshold 0 keeps all, 1 keeps none.
  const field = mx_noise_float(positionGeometry.mul(6)).mul(0.5).add(0.5).clamp(0, 0.999);
  const casterMaterial = (threshold: Parameters<typeof field.greaterThanEqual>[0]) => {
    const m = new THREE.MeshStandardNodeMaterial({ roughness: 0.6, metalness: 0 });
    m.colorNode = vec4(color(0.6, 0.5, 0.4), 1);
    m.maskNode = field.greaterThanEqual(threshold);
    // Known mistake `ignores-dissolve`: the shadow pass keeps every fragment.
    if (graph.shadowMask === 'ignores-dissolve') m.maskShadowNode = bool(true);
    m.envNode = UNIFORM_RADIANCE.mul(0.3);
    // A FrontSide material casts from its back faces by default; a single-sided quad needs both.
    m.shadowSide = THREE.DoubleSide;
    return m;
  };

  const scene = new THREE.Scene();
  const casters: THREE.Mesh[] = [];
  const materials: THREE.Material[] = [];
  if (graph.perInstanceState === 'instance-attribute') {
    const attr = new THREE.InstancedBufferAttribute(new Float32Array(thresholds), 1);
    const material = casterMaterial(instancedBufferAttribute(attr));
    const mesh = new THREE.InstancedMesh(quad, material, n);
    for (let i = 0; i < n; i++) mesh.setMatrixAt(i, new THREE.Matrix4().makeTranslation(at(i)));
    mesh.instanceMatrix.needsUpdate = true;
    casters.push(mesh);
    materials.push(material);
  } else {
    // Known mistake `cloned-material`: per-instance state as one cloned material per object.
    const base = casterMaterial(float(0));
    materials.push(base);
    for (let i = 0; i < n; i++) {
      const m = base.clone();
      m.maskNode = field.greaterThanEqual(uniform(thresholds[i]!));
      if (graph.shadowMask === 'ignores-dissolve') m.maskShadowNode = bool(true);
      const mesh = new THREE.Mesh(quad, m);
      mesh.position.copy(at(i));
      casters.push(mesh);
      materials.push(m);
    }
  }
  for (const c of casters) {
    c.castShadow = true;
    c.receiveShadow = false;
    c.layers.set(1);
    // Instanced bounds would need computeBoundingSphere over instances; the view always holds them.
    c.frustumCulled = false;
    scene.add(c);
  }

  const light = new THREE.DirectionalLight(0xffffff, 2);
  light.position.set(0, 0, 5);
  light.target.position.set(0, 0, 0);
  light.castShadow = true;
  const shadowCamera = light.shadow.camera as THREE.OrthographicCamera;
  Object.assign(shadowCamera, { left: -1, right: 1, top: 1, bottom: -1, near: 0.1, far: 10 });
  shadowCamera.updateProjectionMatrix();
  shadowCamera.layers.set(1);
  light.shadow.mapSize.set(width, height);
  light.shadow.bias = 0;
  scene.add(light, light.target);

  // A white receiver one world unit below the casters, lit only by the light: shadowed pixels are 0.
  const receiverMaterial = new THREE.MeshStandardNodeMaterial({ color: 0xffffff, roughness: 1, metalness: 0 });
  const receiver = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), receiverMaterial);
  receiver.position.z = -1;
  receiver.receiveShadow = true;
  scene.add(receiver);

  const camera = (layers: number[]) => {
    const c = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
    c.position.copy(light.position);
    c.lookAt(light.target.position);
    c.layers.disableAll();
    for (const l of layers) c.layers.enable(l);
    return c;
  };
  const maskCamera = camera([1]);
  const receiverCamera = camera([0]);
  const hdrCamera = camera([0, 1]);

  const facts: Record<string, number> = {
    [MATERIAL_INSTANCES_FACTS.instances]: n,
    [MATERIAL_INSTANCES_FACTS.casterObjects]: casters.length,
    [MATERIAL_INSTANCES_FACTS.casterMaterials]: new Set(casters.map((c) => c.material)).size,
    'built.dissolve-threshold': graph.dissolveThreshold,
    ...deviceLimitFacts(renderer),
  };

  const target = (name: string) => hdrTarget(width, height, name);
  const visible = target('visible-mask');
  const shadowMask = target('shadow-mask');
  const hdr = target('instances-hdr');
  const views: ReadbackView[] = [
    {
      name: 'hdr',
      role: 'final-hdr',
      target: hdr,
      texelType: 'float16',
      draw: () => drawWithShadows(renderer, () => drawCovered(renderer, hdr, () => renderer.render(scene, hdrCamera))),
    },
    {
      name: 'visible-mask',
      role: 'mask.visible',
      target: visible,
      texelType: 'float16',
      draw: () =>
        drawWithShadows(renderer, () =>
          drawCovered(renderer, visible, () => {
            const before = renderer.info.render.drawCalls;
            renderer.render(scene, maskCamera);
            // What this render of the casters cost: draw calls and the pipelines their render objects use.
            facts[MATERIAL_INSTANCES_FACTS.casterDrawCalls] = renderer.info.render.drawCalls - before;
            facts[MATERIAL_INSTANCES_FACTS.casterPipelines] = new Set(
              casters.map((c) => renderObjectOf(renderer, scene, maskCamera, visible, c).pipeline),
            ).size;
          }),
        ),
    },
    {
      name: 'shadow-mask',
      role: 'mask.shadow',
      target: shadowMask,
      texelType: 'float16',
      draw: () => drawWithShadows(renderer, () => drawCovered(renderer, shadowMask, () => renderer.render(scene, receiverCamera))),
    },
  ];

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [scenePass('forward', hdr)],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      for (const m of materials) m.dispose();
      receiverMaterial.dispose();
      receiver.geometry.dispose();
      quad.dispose();
      light.dispose();
    },
  };
};
