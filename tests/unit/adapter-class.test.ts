import { describe, expect, it } from 'vitest';
import type { PageRendererInfo } from '../../schemas/page-protocol.js';
import { classifyAdapter } from '../../server/bundle/adapter-class.js';

const info = (adapter: Partial<PageRendererInfo['adapter']>): PageRendererInfo =>
  ({ adapter: { vendor: '', architecture: '', device: '', description: '', isFallbackAdapter: false, ...adapter } }) as PageRendererInfo;

describe('classifyAdapter', () => {
  it('classes GPUAdapterInfo strings of real GPUs as hardware', () => {
    for (const a of [
      { vendor: 'nvidia', architecture: 'ampere', description: 'NVIDIA GeForce RTX 3080' },
      { vendor: 'nvidia', architecture: 'hopper' },
      { vendor: 'amd', architecture: 'rdna-2' },
      { vendor: '', description: 'AMD Radeon Pro 5500M' },
      { vendor: 'intel', architecture: 'gen-12lp' },
      { vendor: 'apple', architecture: 'metal-3' },
      { vendor: 'qualcomm', architecture: 'adreno-6xx' },
      { vendor: 'arm', architecture: 'valhall', description: 'Mali-G78' },
      { vendor: 'samsung', description: 'Samsung Xclipse 920' },
    ])
      expect(classifyAdapter(info(a)), JSON.stringify(a)).toBe('hardware');
  });

  it('classes CPU rasterisers as software', () => {
    for (const a of [
      { vendor: 'google', architecture: 'swiftshader', device: '0xc0de', description: 'SwiftShader Device (Subzero)' },
      { vendor: 'mesa', description: 'llvmpipe (LLVM 15.0.6, 256 bits)' },
      { vendor: 'mesa', description: 'lavapipe' },
      { vendor: 'microsoft', description: 'Microsoft Basic Render Driver' },
      { vendor: 'nvidia', architecture: 'ampere', isFallbackAdapter: true },
    ])
      expect(classifyAdapter(info(a)), JSON.stringify(a)).toBe('software');
  });

  it('matches whole vendor words, not substrings of other words', () => {
    // "emulation" and "corporation" contain "ati", "harmonised" contains "arm"
    expect(classifyAdapter(info({ description: 'CPU emulation' }))).toBe('unknown');
    expect(classifyAdapter(info({ description: 'harmonised display driver' }))).toBe('unknown');
    expect(classifyAdapter(info({ vendor: 'acme corporation', description: 'Integrated graphics' }))).toBe('unknown');
    expect(classifyAdapter(info({ vendor: 'google', architecture: '' }))).toBe('unknown');
    expect(classifyAdapter(info({}))).toBe('unknown');
  });
});
