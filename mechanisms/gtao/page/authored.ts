import { pass, texture, uv, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { describeTarget, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder } from '../../shared/page/types.js';
import { GTAO_FACTS } from '../facts.js';
import { AO_VIEW } from '../probe-views.js';
import { countNodes } from './chain.js';
import { boxOf } from './history.js';
import { presentScene } from './physics.js';
import { buildAoScene, setEdgeWindow } from './scenes.js';
import { countTraversals } from './traversals.js';
import { drawWithMaterials, geometryView, type OwnedView, pipelineDraw } from './views.js';

/** Authored static occlusion: a gradient across each mesh's u from 0.4 to 1 (values Authored here). */
function authoredAoMap(): THREE.DataTexture {
  const n = 32;
  const data = new Uint8Array(n * n * 4);
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const v = Math.round(255 * (0.4 + (0.6 * x) / (n - 1)));
      data.set([v, v, v, 255], 4 * (y * n + x));
    }
  }
  const t = new THREE.DataTexture(data, n, n);
  t.name = 'authored-ao-map';
  t.needsUpdate = true;
  return t;
}

/**
 * The seed's first decision row: static occlusion authored in the assets (material aoMap), one
 * forward scene render, three's own placement of the map into indirect light. An arm with the `ao`
 * feature has the map on every material; its `visibility` view shows the map each pixel receives.
 */
export const buildAuthoredAo: ArmBuilder<'gtao'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const s = buildAoScene(graph, width / height);
  presentScene(s, graph);
  const withMap = arm.features.includes('ao');
  const aoMap = authoredAoMap();
  if (withMap) {
    for (const { mesh } of s.meshes) {
      const m = mesh.material as THREE.MeshStandardNodeMaterial;
      m.aoMap = aoMap;
      m.aoMapIntensity = 1;
      m.needsUpdate = true;
    }
  }
  const target = hdrTarget(width, height, `hdr-${arm.name}`);
  const forward = pass(s.scene, s.camera);
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  pipeline.outputNode = forward;
  const facts: Record<string, number> = {
    [GTAO_FACTS.transparentMaterials]: s.meshes.filter((m) => (m.mesh.material as THREE.Material).transparent).length,
  };
  const draw = countTraversals(s.meshes[0]!.mesh, pipelineDraw(renderer, target, pipeline), facts);

  const views: OwnedView[] = [geometryView(renderer, s, width, height)];
  if (withMap) views.push(mapView(renderer, s, aoMap, width, height, AO_VIEW.visibility));
  if (withMap && arm.role !== 'variant' && arm.role !== 'reference') {
    // The box lifted 2 m: an authored map cannot follow it, so its contact band keeps its occlusion.
    const box = boxOf(s);
    views.push(
      mapView(renderer, s, aoMap, width, height, AO_VIEW.visibilityLifted, (d) => {
        box.position.y += 2;
        box.updateMatrixWorld(true);
        d();
        box.position.y -= 2;
        box.updateMatrixWorld(true);
      }),
    );
  }
  if (withMap && graph.camera === 'screen-edge') {
    views.push(
      mapView(renderer, s, aoMap, width, height, AO_VIEW.visibilityEdge, (d) => {
        setEdgeWindow(s.camera, width / height, 'edge');
        d();
        setEdgeWindow(s.camera, width / height, 'centre');
      }),
    );
  }
  return {
    draw,
    views: [{ name: AO_VIEW.hdr, role: 'final-hdr', target, texelType: 'float16', draw }, ...views],
    passes: () => [
      scenePass('forward', forward.renderTarget),
      { name: 'output', kind: 'output', attachments: describeTarget(target, () => ['output']) },
    ],
    nodeCounts: () => countNodes([pipeline.outputNode]),
    facts,
    dispose() {
      views.forEach((v) => v.dispose());
      pipeline.dispose();
      forward.dispose();
      target.dispose();
      aoMap.dispose();
      s.dispose();
    },
  };
};

/** The authored visibility each pixel's material receives (its aoMap at the mesh uv), sky at 1; `around` changes the view for it. */
function mapView(
  renderer: THREE.WebGPURenderer,
  s: ReturnType<typeof buildAoScene>,
  aoMap: THREE.Texture,
  width: number,
  height: number,
  name: string,
  around: (draw: () => void) => void = (d) => d(),
): OwnedView {
  const target = hdrTarget(width, height, name);
  const material = new THREE.MeshBasicNodeMaterial();
  material.fragmentNode = vec4(texture(aoMap, uv()).rrr, 1);
  return {
    name,
    role: 'ao-visibility',
    target,
    texelType: 'float16',
    draw: () => around(() => drawWithMaterials(renderer, s, target, () => material, 0xffffff, 1)),
    dispose() {
      target.dispose();
      material.dispose();
    },
  };
}
