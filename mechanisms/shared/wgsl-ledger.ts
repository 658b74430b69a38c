/**
 * The sample and binding ledger of one generated WGSL stage, read from its text: texture sample
 * operations (each call site once, as written) and the texture, sampler and storage-texture
 * bindings it declares. Pure, so the page can count what three generated and tests can check it.
 */

export interface WgslLedger {
  /** textureSample*, textureGather* and textureLoad call sites (manual taps included). */
  sampleOps: number;
  /** The call sites whose texture argument is one of `ownTextures` (e.g. the material's own bindings). */
  ownSampleOps: number;
  sampledTextures: number;
  /** The sampled-texture bindings that are one of `ownTextures`: B_material of the seed's ledger. */
  ownSampledTextures: number;
  samplers: number;
  storageTextures: number;
  /** `var<storage, ...>` buffer bindings: the resources compatibility-mode devices may allow none of in the vertex stage. */
  storageBuffers: number;
}

/** Comments removed, so commented-out code is not counted. */
function stripComments(code: string): string {
  return code.replace(/\/\*[\s\S]*?\*\//g, ' ').replace(/\/\/[^\n]*/g, ' ');
}

const SAMPLE_OP =
  /\b(?:textureSample(?:Level|Bias|Grad|Compare|CompareLevel|BaseClampToEdge)?|textureGather(?:Compare)?|textureLoad)\s*\(\s*([A-Za-z_]\w*)?/g;
// `var name : texture_2d<f32>;` etc. at module scope (bindings); storage textures counted separately.
const SAMPLED_TEXTURE =
  /\bvar\s+(\w+)\s*:\s*texture_(?:1d|2d|2d_array|3d|cube|cube_array|multisampled_2d|depth_2d|depth_2d_array|depth_cube|depth_cube_array|depth_multisampled_2d|external)\b/g;
const SAMPLER = /\bvar\s+\w+\s*:\s*sampler(?:_comparison)?\b/g;
const STORAGE_TEXTURE = /\bvar\s+\w+\s*:\s*texture_storage_\w+/g;
const STORAGE_BUFFER = /\bvar\s*<\s*storage\b/g;

/** `ownTextures`: binding names of the textures to count separately (textureGather's component argument comes first and is skipped). */
export function wgslLedger(code: string, ownTextures: ReadonlySet<string> = new Set()): WgslLedger {
  const text = stripComments(code);
  const count = (re: RegExp) => (text.match(re) ?? []).length;
  let ownSampleOps = 0;
  for (const m of text.matchAll(SAMPLE_OP)) {
    // The texture is the first argument, except for textureGather(component, t, s, coords).
    const args = text
      .slice((m.index ?? 0) + m[0].length - (m[1]?.length ?? 0))
      .split(',', 2)
      .map((a) => a.trim().match(/^[A-Za-z_]\w*/)?.[0]);
    const gather = m[0].startsWith('textureGather');
    const name = gather && !(args[0] && ownTextures.has(args[0])) ? args[1] : args[0];
    if (name !== undefined && ownTextures.has(name)) ownSampleOps++;
  }
  const ownSampledTextures = [...text.matchAll(SAMPLED_TEXTURE)].filter((m) => ownTextures.has(m[1]!)).length;
  return {
    sampleOps: count(SAMPLE_OP),
    ownSampleOps,
    sampledTextures: count(SAMPLED_TEXTURE),
    ownSampledTextures,
    samplers: count(SAMPLER),
    storageTextures: count(STORAGE_TEXTURE),
    storageBuffers: count(STORAGE_BUFFER),
  };
}

/**
 * Seed: S_material = sum over active paths of projectionCount * textureLookups * manualTaps.
 * Triplanar colour + data = 3 * 2 * 1 = 6; plus a normal texture = 3 * 3 * 1 = 9.
 */
export function materialSamples(paths: { projections: number; lookups: number; taps: number }[]): number {
  let total = 0;
  for (const p of paths) {
    for (const [k, v] of Object.entries(p)) {
      if (!Number.isInteger(v) || v < 0) throw new RangeError(`${k} must be a non-negative integer, got ${v}`);
    }
    total += p.projections * p.lookups * p.taps;
  }
  return total;
}

export interface DerivativeSites {
  /** dpdx/dpdy/fwidth (any precision) and implicit-derivative textureSample/textureSampleBias call sites. */
  total: number;
  /** Those inside an if/else/switch/loop body: their uniformity depends on the branch condition. */
  inControlFlow: number;
}

const DERIVATIVE = /\b(?:dpdx|dpdy|fwidth)(?:Coarse|Fine)?\s*\(|\btextureSample(?:Bias)?\s*\(/g;
const CONTROL_FLOW = /^(?:if|else|switch|for|while|loop|continuing|case|default)\b/;

/**
 * Where derivative operations sit in a fragment stage. WGSL needs them in uniform control flow;
 * outside every branch and loop is uniform by construction, so the count inside any is the risk.
 */
export function derivativeSites(code: string): DerivativeSites {
  const text = stripComments(code);
  // For every brace: does it open a control-flow body? The text since the previous ; { or } says.
  const opens: boolean[] = [];
  const inside: number[] = [];
  let depth = 0;
  let statementStart = 0;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (c === '{') {
      opens.push(CONTROL_FLOW.test(text.slice(statementStart, i).trim()));
      depth += opens.at(-1) ? 1 : 0;
      statementStart = i + 1;
    } else if (c === '}') {
      if (opens.pop()) depth--;
      statementStart = i + 1;
    } else if (c === ';') statementStart = i + 1;
    inside[i] = depth;
  }
  let total = 0;
  let inControlFlow = 0;
  for (const m of text.matchAll(DERIVATIVE)) {
    total++;
    if ((inside[m.index ?? 0] ?? 0) > 0) inControlFlow++;
  }
  return { total, inControlFlow };
}
