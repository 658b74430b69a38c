/**
 * Call sites of three's MaterialX Perlin noise (`mx_perlin_noise_float_0/1`, the functions
 * `mx_noise_float` emits) in a generated WGSL stage, its own definitions not counted: each call
 * site is one evaluation of a noise field per fragment. Pure, so the page can count what three
 * generated and tests can check it.
 */
export function noiseCallSites(code: string): number {
  const text = code.replace(/\/\*[\s\S]*?\*\//g, ' ').replace(/\/\/[^\n]*/g, ' ');
  return [...text.matchAll(/(\bfn\s+)?\bmx_perlin_noise_float_[01]\s*\(/g)].filter((m) => m[1] === undefined).length;
}
