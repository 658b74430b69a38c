/**
 * Executions per invocation of a generated WGSL stage, read from its text: each call site of a
 * pattern counts once, times the trip count of every enclosing `for` loop whose bounds are
 * integer literals (TSL's Loop with constant start and end), times the executions of the module
 * `fn` it sits in, walked through the call graph from the stage's entry point (`@fragment`,
 * `@vertex`, `@compute`; where the text has none, every `fn` nothing calls). WGSL forbids
 * recursion, so the walk ends. Branches are counted as taken (an upper bound); a loop with a
 * non-literal bound is counted once and reported, so the caller can refuse a count it cannot
 * trust. Pure, so tests check it by hand.
 */

export interface Executed {
  /** Product of the trip counts of its enclosing constant loops, through the calls that reach it. */
  executions: number;
  /** Enclosing loops, on the deepest call path from the entry point, whose trip count the text does not fix. */
  unboundedLoops: number;
}

export interface ExecutedSite extends Executed {
  match: RegExpMatchArray;
}

export interface TextureRead extends Executed {
  op: 'sample' | 'load';
  /** The texture binding read (the call's first argument). */
  binding: string;
  /** Its declared WGSL type, e.g. `texture_depth_2d` (empty when not declared at module scope). */
  type: string;
}

// One pass, so whichever comment opens first wins (a `/*` inside a line comment opens nothing).
const strip = (code: string) => code.replace(/\/\*[\s\S]*?\*\/|\/\/[^\n]*/g, ' ');

const READ = /\b(textureSample(?:Level|Bias|Grad|Compare|CompareLevel|BaseClampToEdge)?|textureLoad)\s*\(\s*([A-Za-z_]\w*)/g;
const BINDING = /\bvar\s+([A-Za-z_]\w*)\s*:\s*(texture_[a-z0-9_]+(?:<[^>]*>)?)/g;
// for ( var i : i32 = 0; i < 16; i ++ ) {   (also <=, u32, and non-literal bounds)
const FOR = /\bfor\s*\(\s*var\s+(\w+)\s*(?::\s*\w+)?\s*=\s*([^;]+);\s*\1\s*(<=?)\s*([^;]+);[^)]*\)\s*\{/g;
const LITERAL = /^(\d+)[iu]?$/;
// @fragment fn main( ... ) -> ... {   (attributes between the stage and `fn` allowed)
const FN = /(@(?:fragment|vertex|compute)\b[^;{}]*?)?\bfn\s+([A-Za-z_]\w*)\s*\(/g;

interface Span {
  open: number;
  close: number;
}

/** Index of the `}` closing the `{` at `open`. */
function closingBrace(text: string, open: number): number {
  let depth = 0;
  for (let i = open; i < text.length; i++) {
    if (text[i] === '{') depth++;
    else if (text[i] === '}' && --depth === 0) return i;
  }
  throw new Error(`unbalanced braces in WGSL from offset ${open}`);
}

function constantLoops(text: string): (Span & { trips: number | null })[] {
  const literal = (s: string) =>
    s
      .trim()
      .replace(/^\w+\(\s*(.*?)\s*\)$/, '$1')
      .match(LITERAL);
  return [...text.matchAll(FOR)].map((m) => {
    const open = (m.index ?? 0) + m[0].length - 1;
    const start = literal(m[2]!);
    const end = literal(m[4]!);
    const trips = start && end ? Math.max(0, Number(end[1]) - Number(start[1]) + (m[3] === '<=' ? 1 : 0)) : null;
    return { open, close: closingBrace(text, open), trips };
  });
}

function moduleFunctions(text: string): (Span & { name: string; entry: boolean })[] {
  return [...text.matchAll(FN)].map((m) => {
    const open = text.indexOf('{', (m.index ?? 0) + m[0].length);
    if (open < 0) throw new Error(`fn ${m[2]} has no body in WGSL`);
    return { name: m[2]!, entry: m[1] !== undefined, open, close: closingBrace(text, open) };
  });
}

const isDefinition = (text: string, at: number) => /\bfn\s+$/.test(text.slice(Math.max(0, at - 16), at));

/** Executions of each match of `pattern` (a global RegExp) that is not a `fn` definition. */
export function executedSites(code: string, pattern: RegExp): ExecutedSite[] {
  const text = strip(code);
  const loops = constantLoops(text);
  const fns = moduleFunctions(text);
  const within = (at: number) => {
    const around = loops.filter((l) => at > l.open && at < l.close);
    return { trips: around.reduce((n, l) => n * (l.trips ?? 1), 1), unbounded: around.filter((l) => l.trips === null).length };
  };
  const fnAt = (at: number) => fns.find((f) => at > f.open && at < f.close);
  const calls = new Map(
    fns.map((f) => [
      f.name,
      [...text.matchAll(new RegExp(`\\b${f.name}\\s*\\(`, 'g'))]
        .map((m) => m.index ?? 0)
        .filter((at) => !isDefinition(text, at))
        .map((at) => ({ at, caller: fnAt(at) })),
    ]),
  );
  const hasEntry = fns.some((f) => f.entry);
  const memo = new Map<string, Executed>();
  /** A position's executions: its enclosing loops times the executions of the fn it sits in (its loops count only if that fn runs). */
  const executedAt = (at: number): Executed => {
    const here = within(at);
    const f = fnAt(at);
    const by = f ? ofFn(f.name) : { executions: 1, unboundedLoops: 0 };
    return { executions: here.trips * by.executions, unboundedLoops: by.executions > 0 ? here.unbounded + by.unboundedLoops : 0 };
  };
  const visiting = new Set<string>();
  const ofFn = (name: string): Executed => {
    const known = memo.get(name);
    if (known) return known;
    if (visiting.has(name)) throw new Error(`fn ${name} calls itself in WGSL (recursion is not WGSL)`);
    visiting.add(name);
    const f = fns.find((g) => g.name === name)!;
    const sites = calls.get(name) ?? [];
    const root = hasEntry ? f.entry : sites.every((c) => c.caller === undefined);
    const r = sites.reduce(
      (acc, c) => {
        const e = executedAt(c.at);
        return { executions: acc.executions + e.executions, unboundedLoops: Math.max(acc.unboundedLoops, e.unboundedLoops) };
      },
      { executions: root ? 1 : 0, unboundedLoops: 0 },
    );
    visiting.delete(name);
    memo.set(name, r);
    return r;
  };
  return [...text.matchAll(pattern)]
    .filter((m) => !isDefinition(text, m.index ?? 0))
    .map((match) => ({ match, ...executedAt(match.index ?? 0) }));
}

export function textureReads(code: string): TextureRead[] {
  const types = new Map([...strip(code).matchAll(BINDING)].map((m) => [m[1]!, m[2]!]));
  return executedSites(code, READ).map(({ match: m, executions, unboundedLoops }) => ({
    op: m[1] === 'textureLoad' ? 'load' : 'sample',
    binding: m[2]!,
    type: types.get(m[2]!) ?? '',
    executions,
    unboundedLoops,
  }));
}

/** Sum of executions over the sites that match, and how many of them sit in an unbounded loop. */
export function executedTotal<T extends Executed>(
  sites: T[],
  match: (s: T) => boolean = () => true,
): { executions: number; sites: number; unbounded: number } {
  const m = sites.filter(match);
  return { executions: m.reduce((n, s) => n + s.executions, 0), sites: m.length, unbounded: m.filter((s) => s.unboundedLoops > 0).length };
}
