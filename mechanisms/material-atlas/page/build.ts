import { dFdx, dFdy, floor, fract, texture, uv, vec2 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { channelViews, deviceLimitFacts, drawCovered, plateCamera, rgbView } from '../../shared/page/material-views.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder } from '../../shared/page/types.js';
import { MATERIAL_ATLAS_FACTS } from '../facts.js';
import { staticMapViews } from './static-map.js';

/** Saturated sRGB bytes, one per tile, far apart so any bleed shows. */
const TILE_BYTES: [number, number, number][] = [
  [230, 40, 40],
  [40, 200, 60],
  [50, 80, 230],
  [235, 210, 40],
  [200, 60, 210],
  [40, 210, 220],
  [250, 140, 30],
  [120, 120, 120],
  [250, 250, 250],
];

/**
 * A texture atlas of n x n solid tiles, each surrounded by `gutterTexels` of its own colour, sampled
 * with mipmaps. Each quarter (1/n) of the plate shows one tile, repeated many times inside it, so the
 * hardware picks a minified mip; gradients come from the unwrapped coordinate (textureGrad), so the
 * tile seam does not force the finest mip. Without a wide enough gutter, neighbour tiles bleed in.
 */
export const buildMaterialAtlas: ArmBuilder<'material-atlas'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const n = graph.tilesPerSide;
  const cell = graph.tileTexels + 2 * graph.gutterTexels;
  const size = n * cell;
  const bytes = new Uint8Array(size * size * 4);
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const tile = Math.floor(y / cell) * n + Math.floor(x / cell);
      bytes.set([...TILE_BYTES[tile % TILE_BYTES.length]!, 255], (y * size + x) * 4);
    }
  }
  const atlas = new THREE.DataTexture(bytes, size, size, THREE.RGBAFormat, THREE.UnsignedByteType);
  atlas.colorSpace = THREE.SRGBColorSpace;
  atlas.magFilter = THREE.LinearFilter;
  atlas.minFilter = THREE.LinearMipmapLinearFilter;
  atlas.generateMipmaps = true;
  atlas.flipY = false;
  atlas.needsUpdate = true;

  // Plate uv (0..1) -> tile (row 0 at the top of the plate) -> repeated local coordinate -> atlas texel space.
  const plateUv = uv();
  const tile = floor(vec2(plateUv.x, plateUv.y.oneMinus()).mul(n)).min(n - 1);
  const continuous = plateUv.mul(n * graph.repeatsPerTile);
  const local = fract(continuous);
  const atlasUv = tile.mul(cell).add(graph.gutterTexels).add(local.mul(graph.tileTexels)).div(size);
  const grad = (d: THREE.Node<'vec2'>) => d.mul(graph.tileTexels / size);
  const sampled = texture(atlas, atlasUv).grad(grad(dFdx(continuous)), grad(dFdy(continuous))).rgb;

  const material = new THREE.MeshStandardNodeMaterial({ roughness: 0.8, metalness: 0 });
  material.colorNode = sampled;
  material.envNode = UNIFORM_RADIANCE.mul(0.5);
  const plate = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), material);
  const scene = new THREE.Scene();
  scene.add(plate);
  const camera = plateCamera();

  const hdr = hdrTarget(width, height, 'atlas-hdr');
  const draw = () => drawCovered(renderer, hdr, () => renderer.render(scene, camera));
  const views = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16' as const, draw },
    ...channelViews(
      renderer,
      scene,
      camera,
      [{ name: 'atlas-sample', role: 'channel.atlas-sample', value: rgbView(sampled) }],
      width,
      height,
    ),
  ];
  const staticMap =
    graph.staticMapFormat === 'none'
      ? undefined
      : staticMapViews(renderer, { format: graph.staticMapFormat, texels: graph.staticMapTexels }, scene, camera, width, height);
  if (staticMap) views.push(...staticMap.views);
  const facts: Record<string, number> = {
    [MATERIAL_ATLAS_FACTS.atlasTilesPerSide]: n,
    'built.atlas.tile-texels': graph.tileTexels,
    'built.atlas.gutter-texels': graph.gutterTexels,
    'built.atlas.size': size,
    ...deviceLimitFacts(renderer),
    ...staticMap?.facts,
  };
  TILE_BYTES.slice(0, n * n).forEach((b, i) => b.forEach((v, c) => (facts[`built.atlas.tile-${i}.${'rgb'[c]}`] = v)));
  return {
    draw,
    views,
    passes: () => [scenePass('forward', hdr)],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      plate.geometry.dispose();
      atlas.dispose();
      for (const t of staticMap?.textures ?? []) t.dispose();
    },
  };
};
