/**
 * Texture reads one invocation of a generated WGSL stage executes, read from its text: each
 * textureSample* / textureLoad call site counts once, times the trip count of every enclosing
 * `for` loop whose bounds are integer literals (TSL's Loop with constant start and end). Branches
 * are counted as taken (an upper bound); a loop with a non-literal bound is counted once and
 * reported, so the caller can refuse a count it cannot trust. Pure, so tests check it by hand.
 */

export interface TextureRead {
  op: 'sample' | 'load';
  /** The texture binding read (the call's first argument). */
  binding: string;
  /** Its declared WGSL type, e.g. `texture_depth_2d` (empty when not declared at module scope). */
  type: string;
  /** Product of the trip counts of its enclosing constant loops. */
  executions: number;
  /** Enclosing loops whose trip count the text does not fix. */
  unboundedLoops: number;
}

const strip = (code: string) => code.replace(/\/\*[\s\S]*?\*\//g, ' ').replace(/\/\/[^\n]*/g, ' ');

const READ = /\b(textureSample(?:Level|Bias|Grad|Compare|CompareLevel|BaseClampToEdge)?|textureLoad)\s*\(\s*([A-Za-z_]\w*)/g;
const BINDING = /\bvar\s+([A-Za-z_]\w*)\s*:\s*(texture_[a-z0-9_]+(?:<[^>]*>)?)/g;
// for ( var i : i32 = 0; i < 16; i ++ ) {   (also <=, u32, and non-literal bounds)
const FOR = /\bfor\s*\(\s*var\s+(\w+)\s*(?::\s*\w+)?\s*=\s*([^;]+);\s*\1\s*(<=?)\s*([^;]+);[^)]*\)\s*\{/g;
const LITERAL = /^(\d+)[iu]?$/;

/** Index of the `}` closing the `{` at `open`. */
function closingBrace(text: string, open: number): number {
  let depth = 0;
  for (let i = open; i < text.length; i++) {
    if (text[i] === '{') depth++;
    else if (text[i] === '}' && --depth === 0) return i;
  }
  throw new Error(`unbalanced braces in WGSL from offset ${open}`);
}

export function textureReads(code: string): TextureRead[] {
  const text = strip(code);
  const types = new Map([...text.matchAll(BINDING)].map((m) => [m[1]!, m[2]!]));
  const loops = [...text.matchAll(FOR)].map((m) => {
    const open = (m.index ?? 0) + m[0].length - 1;
    const start = m[2]!
      .trim()
      .replace(/^\w+\(\s*(.*?)\s*\)$/, '$1')
      .match(LITERAL);
    const end = m[4]!
      .trim()
      .replace(/^\w+\(\s*(.*?)\s*\)$/, '$1')
      .match(LITERAL);
    const trips = start && end ? Math.max(0, Number(end[1]) - Number(start[1]) + (m[3] === '<=' ? 1 : 0)) : null;
    return { open, close: closingBrace(text, open), trips };
  });
  return [...text.matchAll(READ)].map((m) => {
    const at = m.index ?? 0;
    const around = loops.filter((l) => at > l.open && at < l.close);
    return {
      op: m[1] === 'textureLoad' ? 'load' : 'sample',
      binding: m[2]!,
      type: types.get(m[2]!) ?? '',
      executions: around.reduce((n, l) => n * (l.trips ?? 1), 1),
      unboundedLoops: around.filter((l) => l.trips === null).length,
    };
  });
}

/** Sum of executions over the reads that match, and how many of them sit in an unbounded loop. */
export function executedReads(
  reads: TextureRead[],
  match: (r: TextureRead) => boolean,
): { executions: number; sites: number; unbounded: number } {
  const m = reads.filter(match);
  return { executions: m.reduce((n, r) => n + r.executions, 0), sites: m.length, unbounded: m.filter((r) => r.unboundedLoops > 0).length };
}
