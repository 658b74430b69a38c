import { describe, expect, it } from 'vitest';
import {
  bc4Palette,
  blockBytes,
  decodeBc4,
  encodeBc1Block,
  encodeBc4Block,
  encodeStaticMap,
} from '../../mechanisms/material-atlas/block-compression.js';

describe('block-compressed static maps (BC1, BC4, BC5 layouts)', () => {
  it('Derived bytes: whole 4 x 4 blocks, 16 bytes for BC5 and 8 for BC1', () => {
    expect(blockBytes('bc5-rg', 64, 64)).toBe(4096);
    expect(blockBytes('bc1-rgb', 64, 64)).toBe(2048);
    expect(blockBytes('bc5-rg', 5, 3)).toBe(2 * 1 * 16);
  });
  it('BC4 palette: r0, r1, then (7 - i) r0 + i r1 over 7', () => {
    expect(bc4Palette(255, 0).map((v) => Math.round(v * 7))).toEqual([7, 0, 6, 5, 4, 3, 2, 1]);
    expect(() => bc4Palette(10, 10)).toThrow(RangeError);
  });
  it('a constant BC4 block stores the value twice and index 0 everywhere', () => {
    const block = encodeBc4Block(new Array(16).fill(100 / 255));
    expect(Array.from(block)).toEqual([100, 100, 0, 0, 0, 0, 0, 0]);
    for (let i = 0; i < 16; i++) expect(decodeBc4(block, i)).toBeCloseTo(100 / 255, 12);
  });
  it('BC4 decodes within half a palette step of the block range plus half an 8-bit step', () => {
    const values = Array.from({ length: 16 }, (_, i) => 0.2 + (0.5 * ((i * 7) % 16)) / 15);
    const block = encodeBc4Block(values);
    const bound = (Math.max(...values) - Math.min(...values)) / 14 + 0.5 / 255 + 1e-12;
    values.forEach((v, i) => expect(Math.abs(decodeBc4(block, i) - v)).toBeLessThanOrEqual(bound));
    // The block's own extremes are its endpoints: decoded exactly to 8 bits.
    expect(decodeBc4(block, values.indexOf(Math.max(...values)))).toBeCloseTo(Math.round(0.7 * 255) / 255, 12);
  });
  it('BC1 packs R5G6B5 endpoints little-endian, max first, and a constant block has index 0', () => {
    const block = encodeBc1Block(new Array(16).fill(1), new Array(16).fill(0));
    expect(Array.from(block)).toEqual([0x00, 0xf8, 0x00, 0xf8, 0, 0, 0, 0]);
    const ramp = Array.from({ length: 16 }, (_, i) => i / 15);
    const b = encodeBc1Block(ramp, ramp);
    expect((b[1]! << 8) | b[0]!).toBe(0xffe0);
    expect((b[3]! << 8) | b[2]!).toBe(0);
    // Texel 0 (0, 0) is the second endpoint (index 1); texel 15 (1, 1) the first (index 0).
    expect(b[4]! & 3).toBe(1);
    expect(b[7]! >> 6).toBe(0);
  });
  it('a map is encoded block by block and refuses sides that are not whole blocks', () => {
    expect(encodeStaticMap('bc5-rg', new Float32Array(8 * 8 * 2), 8, 8).byteLength).toBe(64);
    expect(() => encodeStaticMap('bc1-rgb', new Float32Array(6 * 4 * 2), 6, 4)).toThrow(/multiples of 4/);
    expect(() => encodeStaticMap('bc5-rg', new Float32Array(3), 4, 4)).toThrow(/expected 32/);
  });
});
