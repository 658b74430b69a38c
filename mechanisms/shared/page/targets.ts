import type { RenderTarget, Texture } from 'three/webgpu';
import * as THREE from 'three/webgpu';
import type { PageAttachment } from '../../../schemas/page-protocol.js';
import type { PassDescription } from './types.js';

/** HDR colour targets stay half float until the output owner (seed colour rule). */
export function hdrTarget(width: number, height: number, name: string): RenderTarget {
  const rt = new THREE.RenderTarget(width, height, { type: THREE.HalfFloatType, depthBuffer: true });
  rt.texture.name = name;
  return rt;
}

/** Diagnostic targets that hold distances and field terms at float32 precision. */
export function floatTarget(width: number, height: number, name: string): RenderTarget {
  const rt = new THREE.RenderTarget(width, height, { type: THREE.FloatType, depthBuffer: false });
  rt.texture.name = name;
  return rt;
}

const constantNames = new Map<number, string>();
for (const [key, value] of Object.entries(THREE)) {
  if (typeof value === 'number' && (key.endsWith('Format') || key.endsWith('Type')) && !constantNames.has(value))
    constantNames.set(value, key);
}

function formatName(texture: Texture): string {
  return constantNames.get(texture.format) ?? `format-${texture.format}`;
}
function typeName(texture: Texture): string {
  return constantNames.get(texture.type) ?? `type-${texture.type}`;
}

/** Describe a texture that exists, from the object itself, so byte counts can be checked against it. */
export function describeTexture(texture: Texture, width: number, height: number, neededBy: string[]): PageAttachment {
  return { name: texture.name || 'unnamed', format: formatName(texture), type: typeName(texture), width, height, neededBy };
}

/** A pass that renders a scene into `target`, whose colour is the pass's output. */
export function scenePass(name: string, target: RenderTarget): PassDescription {
  return { name, kind: 'scene', attachments: describeTarget(target, () => ['output']) };
}

/** Every colour and depth attachment of a render target. */
export function describeTarget(rt: RenderTarget, neededBy: (textureName: string) => string[]): PageAttachment[] {
  const out = rt.textures.map((t) => describeTexture(t, rt.width, rt.height, neededBy(t.name)));
  if (rt.depthTexture) out.push(describeTexture(rt.depthTexture, rt.width, rt.height, neededBy('depth')));
  return out;
}
