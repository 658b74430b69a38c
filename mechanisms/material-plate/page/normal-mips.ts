import { float, max, texture, uv } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { channelViews, packed, plateCamera, rgbView } from '../../shared/page/material-views.js';
import type { ReadbackView } from '../../shared/page/types.js';
import { NORMAL_MIP_LEVEL } from '../facts.js';

/**
 * A texture storing the normal mean across its mips (the seed): the target of the full-detail
 * normal view `store` keeps a mip chain the renderer generates after each draw (each level the 2x2
 * mean of the one below, unnormalized); a quad filling the view reads levels 0 and NORMAL_MIP_LEVEL
 * back (nearest texel, so each pixel reads one texel) with the statistic var = max(1 - dot(m, m), 0) of
 * that level's mean m.
 */
export function normalMipViews(renderer: THREE.WebGPURenderer, store: ReadbackView, width: number, height: number) {
  const t = store.target.texture;
  t.generateMipmaps = true;
  t.minFilter = THREE.NearestMipmapNearestFilter;
  t.magFilter = THREE.NearestFilter;
  const quad = new THREE.PlaneGeometry(2, 2);
  const reader = new THREE.MeshBasicNodeMaterial();
  const read = new THREE.Scene().add(new THREE.Mesh(quad, reader));
  const camera = plateCamera();
  const level = (l: number) => texture(t, uv()).level(float(l));
  const m = level(NORMAL_MIP_LEVEL).xyz;
  const channels = channelViews(
    renderer,
    read,
    camera,
    [
      // Level 0 with its coverage (alpha 0 where the plate left the texel empty), read through the same quad as level 2.
      { name: 'normal-mip-0', role: 'diagnostic.normal-mean-mip-0', value: level(0) },
      { name: `normal-mip-${NORMAL_MIP_LEVEL}`, role: `diagnostic.normal-mean-mip-${NORMAL_MIP_LEVEL}`, value: rgbView(m) },
      { name: 'normal-mip-variance', role: 'diagnostic.normal-mean-mip-variance', value: packed(max(float(1).sub(m.dot(m)), 0)) },
    ],
    width,
    height,
  );
  // The store is drawn first, so its mips hold this frame's normal.
  const draw = () => {
    store.draw();
    channels[0]!.draw();
  };
  return {
    views: channels.map((v): ReadbackView => ({ ...v, draw })),
    dispose() {
      quad.dispose();
      reader.dispose();
    },
  };
}
