import * as THREE from 'three/webgpu';
import type { GraphOf } from '../../shared/page/types.js';
import { AO_REGION } from '../probe-views.js';
import type { AoScene } from './scenes.js';

type GtaoGraph = GraphOf<'gtao'>;

/** sRender: render units per metre of the ordinary authored-world mapping, 1 / metersPerWorldUnit. */
export const renderUnitsPerMeter = (graph: GtaoGraph) => 1 / graph.metersPerWorldUnit;

/** The seed's conversion: distanceRender = distanceMeters * sRender (the mistake keeps scene units). */
export const renderDistance = (graph: GtaoGraph, meters: number) =>
  graph.distanceUnits === 'meters' ? meters * renderUnitsPerMeter(graph) : meters;

/**
 * Present the metre-authored scene at its world scale and origin: content scaled by sRender and
 * moved by the origin offset, the camera and clip planes with it (the camera stays put on an
 * uncompensated rebase), occluder bounds recomputed in the new world units.
 */
export function presentScene(s: AoScene, graph: GtaoGraph): void {
  const k = renderUnitsPerMeter(graph);
  const offset = new THREE.Vector3(graph.originOffset, 0, graph.originOffset);
  if (k === 1 && graph.originOffset === 0) return;
  s.scene.scale.setScalar(k);
  s.scene.position.copy(offset);
  s.scene.updateMatrixWorld(true);
  const place = (p: THREE.Vector3, moves: boolean) => p.multiplyScalar(k).add(moves ? offset : new THREE.Vector3());
  place(s.camera.position, graph.rebase === 'compensated');
  s.camera.near *= k;
  s.camera.far *= k;
  s.camera.updateProjectionMatrix();
  place(s.cutPose.position, graph.rebase === 'compensated');
  place(s.cutPose.target, graph.rebase === 'compensated');
  // The same occluders buildAoScene bounds, now in the presented world units.
  const occluders = s.meshes.filter((m) => m.region === AO_REGION.occluder || m.region === AO_REGION.transparent);
  s.occluders.splice(0, s.occluders.length, ...occluders.map((m) => new THREE.Box3().setFromObject(m.mesh)));
}
