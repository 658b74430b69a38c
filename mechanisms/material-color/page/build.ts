import { pass, sRGBTransferOETF, texture, uv, vec3 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { deviceLimitFacts, drawCovered, plateCamera } from '../../shared/page/material-views.js';
import { describeTarget, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { MATERIAL_COLOR_FACTS } from '../facts.js';

/**
 * Colour ownership: a row of unlit cells, left to right: each authored linear patch, then a
 * NoColorSpace data texture, then an sRGB-encoded colour texture. Two RenderPipelines over the same
 * scene: `no-post` keeps linear HDR (outputColorTransform off), `output` applies the one output
 * transform (RenderPipeline.outputColorTransform, sRGB, no tone mapping). Cell i spans
 * [i/cells, (i+1)/cells] of the width and the middle 80% of the height.
 */
export const buildMaterialColor: ArmBuilder<'material-color'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = plateCamera();
  const scene = new THREE.Scene();
  const cells = graph.patches.length + 2;
  const quad = new THREE.PlaneGeometry((2 / cells) * 0.9, 1.6);
  const materials: THREE.Material[] = [];
  const textures: THREE.Texture[] = [];
  const cell = (i: number, node: THREE.Node<'vec3'>) => {
    const material = new THREE.MeshBasicNodeMaterial();
    // Known mistake `material-and-pipeline`: the material encodes display sRGB itself.
    material.colorNode = graph.outputTransform === 'material-and-pipeline' ? (sRGBTransferOETF(node) as THREE.Node<'vec3'>) : node;
    materials.push(material);
    const mesh = new THREE.Mesh(quad, material);
    mesh.position.x = -1 + (2 * i + 1) / cells;
    scene.add(mesh);
  };
  graph.patches.forEach((v, i) => cell(i, vec3(v, v, v)));

  const byteTexture = (byte: number, colorSpace: string) => {
    const t = new THREE.DataTexture(
      new Uint8Array(16).fill(byte).map((b, k) => (k % 4 === 3 ? 255 : b)),
      2,
      2,
      THREE.RGBAFormat,
      THREE.UnsignedByteType,
    );
    t.colorSpace = colorSpace;
    t.magFilter = THREE.NearestFilter;
    t.minFilter = THREE.NearestFilter;
    t.needsUpdate = true;
    textures.push(t);
    return t;
  };
  const data = byteTexture(graph.dataTextureByte, THREE.NoColorSpace);
  // Known mistake `none`: an sRGB-encoded colour texture declared NoColorSpace (no decode on sampling).
  const colour = byteTexture(graph.colorTextureByte, graph.colorTextureColorSpace === 'srgb' ? THREE.SRGBColorSpace : THREE.NoColorSpace);
  cell(graph.patches.length, texture(data, uv()).rgb);
  cell(graph.patches.length + 1, texture(colour, uv()).rgb);

  // r185 gives every PassNode target the renderer's outputBufferType (HalfFloatType here), so the
  // known 8-bit mistake renders the scene into its own UnsignedByteType target and samples that.
  const pipelineView = (name: string, role: string, transform: boolean) => {
    let scenePass: { renderTarget: THREE.RenderTarget };
    let pipeline: THREE.RenderPipeline;
    let before: () => void = () => {};
    if (graph.intermediateType === 'half-float') {
      const p = pass(scene, camera);
      scenePass = p;
      pipeline = new THREE.RenderPipeline(renderer, p);
    } else {
      const rt = new THREE.RenderTarget(width, height, { type: THREE.UnsignedByteType });
      rt.texture.name = 'output';
      scenePass = { renderTarget: rt };
      pipeline = new THREE.RenderPipeline(renderer, texture(rt.texture));
      before = () => drawCovered(renderer, rt, () => renderer.render(scene, camera));
    }
    pipeline.outputColorTransform = transform;
    const target = hdrTarget(width, height, name);
    const view: ReadbackView = {
      name,
      role,
      target,
      texelType: 'float16',
      draw: () => {
        before();
        drawCovered(renderer, target, () => pipeline.render());
      },
    };
    return { view, scenePass, pipeline };
  };
  const noPost = pipelineView('no-post', 'final-linear-no-post', false);
  const out = pipelineView('output', 'final-display-encoded', true);
  const views = [out.view, noPost.view];

  const facts: Record<string, number> = {
    'built.patch-count': graph.patches.length,
    [MATERIAL_COLOR_FACTS.dataTextureByte]: graph.dataTextureByte,
    [MATERIAL_COLOR_FACTS.colorTextureByte]: graph.colorTextureByte,
    'built.data-texture-is-srgb': data.colorSpace === THREE.SRGBColorSpace ? 1 : 0,
    'built.color-texture-is-srgb': colour.colorSpace === THREE.SRGBColorSpace ? 1 : 0,
    'built.tone-mapping-none': renderer.toneMapping === THREE.NoToneMapping ? 1 : 0,
    ...deviceLimitFacts(renderer),
  };
  graph.patches.forEach((v, i) => (facts[`built.patch-${i}-linear`] = v));

  return {
    draw: out.view.draw,
    views,
    passes: () => [
      scenePass('scene-no-post', noPost.scenePass.renderTarget),
      scenePass('scene', out.scenePass.renderTarget),
      { name: 'output', kind: 'output', attachments: describeTarget(out.view.target, () => ['output']) },
    ],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      for (const m of materials) m.dispose();
      for (const t of textures) t.dispose();
      noPost.pipeline.dispose();
      out.pipeline.dispose();
      quad.dispose();
    },
  };
};
