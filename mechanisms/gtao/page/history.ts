import type * as THREE from 'three/webgpu';
import type { AoHistoryEvent } from '../params.js';
import { AO_REGION } from '../probe-views.js';
import type { AoChain } from './chain.js';
import type { AoScene } from './scenes.js';

/** The scene's box: the last opaque occluder buildAoScene adds (the wall comes first). */
export function boxOf(s: AoScene): THREE.Mesh {
  const box = s.meshes.filter((m) => m.region === AO_REGION.occluder).at(-1)?.mesh;
  if (!box) throw new Error('this scene has no occluder a geometry event could change');
  return box;
}

function needChain(chain: AoChain | null, e: AoHistoryEvent): AoChain {
  if (!chain) throw new Error(`history event '${e}' changes the GTAONode: the arm needs the 'ao' feature`);
  return chain;
}

/**
 * Apply one discontinuity to the built scene and AO chain (see AoHistoryEvent in the manifest
 * schema) and return its undo. Distances are in the scene's own (metre) units, so they act the
 * same at any presented world scale.
 */
export function applyHistoryEvent(e: AoHistoryEvent, s: AoScene, chain: AoChain | null): () => void {
  const { camera, scene } = s;
  const moved = (o: THREE.Object3D) => () => o.updateMatrixWorld(true);
  switch (e) {
    case 'camera-cut': {
      const [position, quaternion] = [camera.position.clone(), camera.quaternion.clone()];
      camera.position.copy(s.cutPose.position);
      camera.lookAt(s.cutPose.target);
      camera.updateMatrixWorld(true);
      return () => {
        camera.position.copy(position);
        camera.quaternion.copy(quaternion);
        camera.updateMatrixWorld(true);
      };
    }
    case 'geometry': {
      const box = boxOf(s);
      box.position.x += 0.6;
      moved(box)();
      return () => {
        box.position.x -= 0.6;
        moved(box)();
      };
    }
    case 'deformation': {
      // Shear the box's top face sideways: the same object, its vertices moved.
      const position = boxOf(s).geometry.getAttribute('position') as THREE.BufferAttribute;
      const saved = (position.array as Float32Array).slice();
      for (let i = 0; i < position.count; i++) if (position.getY(i) > 0) position.setX(i, position.getX(i) + 0.4);
      position.needsUpdate = true;
      return () => {
        (position.array as Float32Array).set(saved);
        position.needsUpdate = true;
      };
    }
    case 'coverage': {
      const box = boxOf(s);
      box.visible = false;
      return () => {
        box.visible = true;
      };
    }
    case 'ao-parameter': {
      const { radius, thickness } = needChain(chain, e).aoNode;
      const [r, t] = [radius.value as number, thickness.value as number];
      radius.value = r * 2;
      thickness.value = t * 2;
      return () => {
        radius.value = r;
        thickness.value = t;
      };
    }
    case 'quality': {
      const aoNode = needChain(chain, e).aoNode;
      const scale = aoNode.resolutionScale;
      aoNode.resolutionScale = scale < 1 ? 1 : 0.5;
      return () => {
        aoNode.resolutionScale = scale;
      };
    }
    case 'rebase': {
      // Uncompensated: the content moves by one render unit, the camera does not.
      scene.position.x += 1;
      moved(scene)();
      return () => {
        scene.position.x -= 1;
        moved(scene)();
      };
    }
    case 'scale': {
      // A visualisation rescale: twice the render units per metre, AO distances converted with it.
      const { radius, thickness } = needChain(chain, e).aoNode;
      const [r, t, k] = [radius.value as number, thickness.value as number, scene.scale.x];
      scene.scale.setScalar(k * 2);
      radius.value = r * 2;
      thickness.value = t * 2;
      moved(scene)();
      return () => {
        scene.scale.setScalar(k);
        radius.value = r;
        thickness.value = t;
        moved(scene)();
      };
    }
    case 'direct-light': {
      const suns: THREE.DirectionalLight[] = [];
      scene.traverse((o) => (o as THREE.DirectionalLight).isDirectionalLight && suns.push(o as THREE.DirectionalLight));
      if (suns.length === 0) throw new Error(`history event '${e}' dims the sun: this scene has none`);
      const saved = suns.map((l) => l.intensity);
      for (const l of suns) l.intensity *= 0.25;
      return () => {
        suns.forEach((l, i) => {
          l.intensity = saved[i]!;
        });
      };
    }
    case 'emissive': {
      const material = boxOf(s).material as THREE.MeshStandardNodeMaterial;
      const [color, intensity] = [material.emissive.clone(), material.emissiveIntensity];
      material.emissive.setRGB(0.8, 0.4, 0.1);
      material.emissiveIntensity = 1;
      return () => {
        material.emissive.copy(color);
        material.emissiveIntensity = intensity;
      };
    }
  }
}
