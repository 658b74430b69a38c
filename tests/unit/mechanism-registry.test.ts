import { existsSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { kindOf, MECHANISMS } from '../../mechanisms/registry.js';
import { Graph, SKILL_OF_GRAPH } from '../../schemas/manifest.js';

describe('the mechanism registry', () => {
  const kinds = MECHANISMS.map(kindOf);

  it('lists each kind once, and the manifest union and skill table are exactly its kinds', () => {
    expect(new Set(kinds).size).toBe(kinds.length);
    expect(Graph.options.map((o) => o.shape.kind.value)).toEqual(kinds);
    expect(Object.keys(SKILL_OF_GRAPH).sort()).toEqual([...kinds].sort());
    for (const m of MECHANISMS) expect(SKILL_OF_GRAPH[kindOf(m)]).toBe(m.skill);
  });

  it.each(kinds)('%s owns its folder: parameter schema, page builder, metrics and README', (kind) => {
    for (const file of ['params.ts', 'page/build.ts', 'metrics.ts', 'README.md'])
      expect(existsSync(`mechanisms/${kind}/${file}`), `mechanisms/${kind}/${file}`).toBe(true);
  });
});
