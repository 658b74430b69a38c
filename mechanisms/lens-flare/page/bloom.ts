import type BloomNode from 'three/addons/tsl/display/BloomNode.js';
import { bloom } from 'three/addons/tsl/display/BloomNode.js';
import { smoothstep, texture, uniform, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { describeTarget, describeTexture, hdrTarget } from '../../shared/page/targets.js';
import type { PassDescription } from '../../shared/page/types.js';
import { luma } from './optics.js';

/** The seed's three localized bloom nodes: threshold, strength, radius and composite gain (Authored). */
export const LOCALIZED_BLOOMS = {
  source: { threshold: 0.62, strength: 0.8, radius: 0.0105, gain: 0.92 },
  halo: { threshold: 0.74, strength: 0.96, radius: 0.008, gain: 1.3 },
  flare: { threshold: 0.84, strength: 0.9, radius: 0.03, gain: 0.56 },
} as const;

/**
 * Localized bloom as a response to HDR emission: the source seed (plate luminance gated by
 * smoothstep(2.9, 10.5), clamped to 28), the tinted halo seed (smoothstep(1.8, 6.1), clamped to 18,
 * tint (1, 0.30, 0.055)) and the flare signal itself, each through its own BloomNode at the given
 * resolution scale; their gained sum is rendered into one half-float target the compositor adds
 * before the film stage.
 */
export function localizedBloom(
  renderer: THREE.WebGPURenderer,
  plate: THREE.Texture,
  flare: THREE.Texture,
  width: number,
  height: number,
  resolutionScale: number,
) {
  // r185 BloomNode halves its target five times from floor(side * scale): a side under 16 reaches 0 pixels.
  const side = Math.floor(Math.min(width, height) * resolutionScale);
  if (side < 16)
    throw new Error(
      `bloomResolutionScale ${resolutionScale} at ${width}x${height} gives a ${side}-pixel bloom target; BloomNode's five mips need at least 16`,
    );
  const plateRgb = texture(plate).rgb;
  const level = luma(plateRgb);
  const seeds = {
    source: plateRgb.mul(smoothstep(2.9, 10.5, level)).min(vec3(28)),
    halo: plateRgb
      .mul(smoothstep(1.8, 6.1, level))
      .min(vec3(18))
      .mul(vec3(1, 0.3, 0.055)),
    flare: texture(flare).rgb,
  };
  const names = Object.keys(LOCALIZED_BLOOMS) as (keyof typeof LOCALIZED_BLOOMS)[];
  const nodes = names.map((k) => {
    const c = LOCALIZED_BLOOMS[k];
    const node = bloom(vec4(seeds[k], 1), c.strength, c.radius, c.threshold);
    node.setResolutionScale(resolutionScale);
    return { name: k, node, gain: uniform(c.gain) };
  });
  const sum = nodes.map((n) => n.node.rgb.mul(n.gain)).reduce((a, b) => a.add(b));
  // The parameters as the built nodes hold them: BloomNode's threshold, strength and radius uniforms, and each composite gain.
  const facts: Record<string, number> = {};
  for (const n of nodes) {
    facts[`built.bloom-${n.name}-threshold`] = n.node.threshold.value as number;
    facts[`built.bloom-${n.name}-strength`] = n.node.strength.value as number;
    facts[`built.bloom-${n.name}-radius`] = n.node.radius.value as number;
    facts[`built.bloom-${n.name}-gain`] = n.gain.value as number;
  }
  const pipeline = new THREE.RenderPipeline(renderer, vec4(sum, 1));
  pipeline.outputColorTransform = false;
  const target = hdrTarget(width, height, 'flare-bloom');
  return {
    target,
    /** The source and halo seeds as built (the flare seed is the flare signal itself). */
    seeds: { source: vec4(seeds.source, 1), halo: vec4(seeds.halo, 1) },
    facts,
    draw() {
      renderer.setRenderTarget(target);
      pipeline.render();
    },
    passes(): PassDescription[] {
      const internals = (n: BloomNode) =>
        n as unknown as {
          _renderTargetBright: THREE.RenderTarget;
          _renderTargetsHorizontal: THREE.RenderTarget[];
          _renderTargetsVertical: THREE.RenderTarget[];
        };
      const bloomTargets = nodes.flatMap(({ node }) => {
        const i = internals(node);
        return [i._renderTargetBright, ...i._renderTargetsHorizontal, ...i._renderTargetsVertical];
      });
      return [
        {
          name: 'flare-bloom',
          kind: 'post',
          attachments: bloomTargets.map((t) => describeTexture(t.texture, t.width, t.height, ['bloom'])),
        },
        { name: 'flare-bloom-sum', kind: 'fullscreen', attachments: describeTarget(target, () => ['bloom']) },
      ];
    },
    dispose() {
      pipeline.dispose();
      nodes.forEach((n) => n.node.dispose());
      target.dispose();
    },
  };
}
