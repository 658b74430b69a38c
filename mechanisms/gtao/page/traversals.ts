import type * as THREE from 'three/webgpu';
import { GTAO_FACTS } from '../facts.js';

/**
 * `draw` with the times the renderer draws `mesh` counted (three calls onBeforeRender once per
 * draw of an object): the scene traversals of the latest frame of the graph, kept in
 * `facts[GTAO_FACTS.sceneTraversals]`.
 */
export function countTraversals(mesh: THREE.Object3D, draw: () => void, facts: Record<string, number>): () => void {
  return () => {
    const original = mesh.onBeforeRender;
    let calls = 0;
    mesh.onBeforeRender = function (...args: Parameters<THREE.Object3D['onBeforeRender']>) {
      calls++;
      original.apply(this, args);
    };
    try {
      draw();
    } finally {
      mesh.onBeforeRender = original;
    }
    facts[GTAO_FACTS.sceneTraversals] = calls;
  };
}
