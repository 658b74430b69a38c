import { abs, clamp, exp, Fn, float, floor, int, ivec2, min, perspectiveDepthToViewZ, screenCoordinate, uniform, vec2 } from 'three/tsl';
import type * as THREE from 'three/webgpu';
import { BILATERAL_TAPS } from '../bilateral-upsample.js';

type Float = THREE.Node<'float'>;
type Vec2 = THREE.Node<'vec2'>;

/** Positive view distance of the full-resolution depth texel `pixel` (perspective, non-reversed depth). */
export function viewDistanceAt(depth: THREE.TextureNode, camera: THREE.PerspectiveCamera, pixel: Vec2): Float {
  const near = uniform(camera.near).onRenderUpdate(() => camera.near);
  const far = uniform(camera.far).onRenderUpdate(() => camera.far);
  return perspectiveDepthToViewZ(depth.load(ivec2(pixel)).r, near, far).negate() as Float;
}

/**
 * The seed's bilateral upsampling of the reduced-scale AO target to the full-resolution pixel this
 * fragment shades: the four nearest AO texels, each weighted w = w_spatial * exp(-|z - z_c| / sigmaZ)
 * (w_spatial the bilinear weight, z the view distance at the texel's full-resolution depth texel,
 * z_c the pixel's own), normalised; plain bilinear where every weight underflows. Mirrored on the
 * CPU by `bilateral-upsample.ts`, which names the taps and texel mapping both use.
 */
export function depthWeightedUpsample(
  aoTexture: THREE.TextureNode,
  depth: THREE.TextureNode,
  camera: THREE.PerspectiveCamera,
  sigmaZ: number,
): Float {
  return Fn(() => {
    const pixel = floor(screenCoordinate.xy);
    const full = vec2(depth.size(int(0)) as THREE.Node<'uvec2'>);
    const reduced = vec2(aoTexture.size(int(0)) as THREE.Node<'uvec2'>);
    const ratio = reduced.div(full);
    const h = pixel.add(0.5).mul(ratio).sub(0.5);
    const t0 = floor(h);
    const f = h.sub(t0);
    const zc = viewDistanceAt(depth, camera, pixel);
    let weighted: Float = float(0);
    let weights: Float = float(0);
    let bilinear: Float = float(0);
    for (const [dx, dy] of BILATERAL_TAPS) {
      const t = clamp(t0.add(vec2(dx, dy)), vec2(0), reduced.sub(1));
      const a = aoTexture.load(ivec2(t)).r as Float;
      const spatial = (dx ? f.x : f.x.oneMinus()).mul(dy ? f.y : f.y.oneMinus());
      const tapPixel = min(floor(t.add(0.5).div(ratio)), full.sub(1));
      const w = spatial.mul(
        exp(
          abs(viewDistanceAt(depth, camera, tapPixel).sub(zc))
            .negate()
            .div(sigmaZ),
        ),
      );
      weighted = weighted.add(w.mul(a));
      weights = weights.add(w);
      bilinear = bilinear.add(spatial.mul(a));
    }
    return weights.greaterThan(1e-30).select(weighted.div(weights), bilinear);
  })() as Float;
}
