import { float, sin, texture, uniform, uv, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { drawCovered, plateCamera } from '../../shared/page/material-views.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';

/**
 * Two generations of a cause map: generation 0 into target A, which the material then holds
 * leased, and generation 1 into target B (`ping-pong`) or, the known mistake, into A itself
 * (`in-place`). Each view replays the sequence and copies one texture out: the leased map before
 * and after the next generation, and the next generation's map. The fact the page reads from its
 * own objects is whether the next generation's render target is the leased one.
 */
export const buildMaterialLeases: ArmBuilder<'material-leases'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = plateCamera();
  const generation = uniform(0);
  const producer = new THREE.MeshBasicNodeMaterial();
  const u = uv().x;
  const value = float(graph.base)
    .add(generation.mul(graph.step))
    .add(sin(u.mul(2 * Math.PI * graph.frequency)).mul(graph.amplitude));
  producer.colorNode = vec4(value, value, value, 1);
  const quad = new THREE.PlaneGeometry(2, 2);
  const producerScene = new THREE.Scene();
  producerScene.add(new THREE.Mesh(quad, producer));

  const leased = hdrTarget(width, height, 'cause-map-a');
  const other = hdrTarget(width, height, 'cause-map-b');
  const next = graph.generations === 'ping-pong' ? other : leased;
  const produce = (g: number, into: THREE.RenderTarget) => {
    generation.value = g;
    drawCovered(renderer, into, () => renderer.render(producerScene, camera));
  };

  const copies: THREE.Material[] = [];
  const view = (name: string, role: string, source: THREE.RenderTarget, advance: boolean): ReadbackView => {
    const copy = new THREE.MeshBasicNodeMaterial();
    copy.colorNode = texture(source.texture, uv());
    copies.push(copy);
    const scene = new THREE.Scene();
    scene.add(new THREE.Mesh(quad, copy));
    const target = hdrTarget(width, height, `lease-${name}`);
    return {
      name,
      role,
      target,
      texelType: 'float16',
      draw: () => {
        produce(0, leased);
        if (advance) produce(1, next);
        drawCovered(renderer, target, () => renderer.render(scene, camera));
      },
    };
  };
  const views = [
    view('hdr', 'final-hdr', leased, false),
    view('leased-after', 'lease.leased-after-next-generation', leased, true),
    view('next', 'lease.next-generation', next, true),
  ];

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [scenePass('producer', leased), scenePass('producer-next', other)],
    nodeCounts: () => ({}),
    facts: { 'built.lease.next-generation-in-leased-target': next === leased ? 1 : 0 },
    dispose() {
      for (const v of views) v.target.dispose();
      for (const m of [producer, ...copies]) m.dispose();
      leased.dispose();
      other.dispose();
      quad.dispose();
    },
  };
};
