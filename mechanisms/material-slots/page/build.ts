import { color, float, vec3 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { drawCovered, drawWithShadows, plateCamera } from '../../shared/page/material-views.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';

type Slots = 'stock' | 'nodes';
interface Variant {
  slots: Slots;
  /** The body's clearcoat, sheen and anisotropy as authored, or off (the stock reference that locates the lobes). */
  lobes: boolean;
  shadows: boolean;
}

/**
 * Four renders of one scene: the stock materials (the reference), the node-slot materials, and two
 * stock diagnostics that locate where the shadow and the physical lobes act (the stock scene with
 * the light casting no shadow, and with clearcoat, sheen and anisotropy off). The node-slot body sets only its
 * material causes (colorNode, roughnessNode, metalnessNode) and keeps the lobes as properties.
 */
export const buildMaterialSlots: ArmBuilder<'material-slots'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = plateCamera();
  const disposables: { dispose(): void }[] = [];
  const own = <T extends { dispose(): void }>(x: T): T => {
    disposables.push(x);
    return x;
  };
  const sphere = own(new THREE.SphereGeometry(0.5, 48, 24));
  const plane = own(new THREE.PlaneGeometry(2, 2));
  const [r, g, b] = graph.baseColor;

  const bodyMaterial = (v: Variant): THREE.Material => {
    const lobes = {
      clearcoat: v.lobes ? graph.clearcoat : 0,
      clearcoatRoughness: graph.clearcoatRoughness,
      sheen: v.lobes ? graph.sheen : 0,
      sheenRoughness: graph.sheenRoughness,
      sheenColor: new THREE.Color(1, 1, 1),
      anisotropy: v.lobes ? graph.anisotropy : 0,
    };
    if (v.slots === 'stock')
      return own(
        new THREE.MeshPhysicalMaterial({
          color: new THREE.Color(r, g, b),
          roughness: graph.roughness,
          metalness: graph.metalness,
          ...lobes,
        }),
      );
    const m = own(graph.slotMaterial === 'physical' ? new THREE.MeshPhysicalNodeMaterial(lobes) : new THREE.MeshStandardNodeMaterial());
    m.colorNode = color(r, g, b);
    m.roughnessNode = float(graph.roughness);
    m.metalnessNode = float(graph.metalness);
    return m;
  };
  const receiverMaterial = (v: Variant): THREE.Material => {
    if (v.slots === 'stock')
      return own(new THREE.MeshStandardMaterial({ color: new THREE.Color(0.8, 0.8, 0.8), roughness: 0.9, metalness: 0 }));
    const m = own(new THREE.MeshStandardNodeMaterial());
    m.colorNode = color(0.8, 0.8, 0.8);
    m.roughnessNode = float(0.9);
    m.metalnessNode = float(0);
    return m;
  };

  const sceneOf = (v: Variant): THREE.Scene => {
    const scene = new THREE.Scene();
    scene.environmentNode = vec3(graph.environment, graph.environment, graph.environment);
    const body = new THREE.Mesh(sphere, bodyMaterial(v));
    body.position.set(-0.2, 0.2, 0);
    body.castShadow = true;
    const receiver = new THREE.Mesh(plane, receiverMaterial(v));
    receiver.position.z = -0.6;
    receiver.receiveShadow = true;
    const light = own(new THREE.DirectionalLight(0xffffff, 2));
    light.position.set(-1, 1, 2);
    light.castShadow = v.shadows;
    Object.assign(light.shadow.camera, { left: -1.5, right: 1.5, top: 1.5, bottom: -1.5, near: 0.1, far: 6 });
    light.shadow.camera.updateProjectionMatrix();
    light.shadow.mapSize.set(256, 256);
    scene.add(body, receiver, light, light.target);
    return scene;
  };

  const view = (name: string, role: string, v: Variant): ReadbackView => {
    const scene = sceneOf(v);
    const target = own(hdrTarget(width, height, `slots-${name}`));
    return {
      name,
      role,
      target,
      texelType: 'float16',
      draw: () => drawWithShadows(renderer, () => drawCovered(renderer, target, () => renderer.render(scene, camera))),
    };
  };
  const views = [
    view('hdr', 'final-hdr', { slots: 'nodes', lobes: true, shadows: true }),
    view('stock', 'reference.stock-material', { slots: 'stock', lobes: true, shadows: true }),
    view('stock-unshadowed', 'reference.stock-unshadowed', { slots: 'stock', lobes: true, shadows: false }),
    view('stock-no-lobes', 'reference.stock-no-lobes', { slots: 'stock', lobes: false, shadows: true }),
  ];

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [scenePass('forward', views[0]!.target)],
    nodeCounts: () => ({}),
    facts: {},
    dispose() {
      for (const d of disposables) d.dispose();
    },
  };
};
