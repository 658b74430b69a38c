/**
 * Import layering (`npm run check:imports`, part of `npm test`). Type-only imports count: a type
 * import is a dependency of the design even when it vanishes from the JavaScript.
 *
 * Orchestration imports downward: the entry points (cli, service, library, http) > worker > queue >
 * run (the orchestrator) > the stages. The stages follow the data flow page and mechanisms ->
 * metrics -> gates -> bundle -> store -> dashboard: a stage reads the stages before it and never
 * imports one after it, nor the orchestration above it. What a run measured travels as data types
 * in leaf modules (schemas/, server/measurement.ts) that import only schemas/.
 */
const ORCHESTRATION = '^server/(cli|service|library|http|worker|queue|run|dawn)([/.]|$)';
const STAGES = [
  '^(mechanisms|renderer-page/src)/',
  '^server/metrics/',
  '^server/gates/',
  '^server/bundle/',
  '^server/store/',
  '^server/dashboard/',
];
const laterStages = (i) =>
  STAGES.slice(i + 1)
    .map((p) => p.slice(1, -1))
    .join('|');

module.exports = {
  forbidden: [
    {
      name: 'no-circular',
      severity: 'error',
      comment: 'an import loop: the modules cannot be read (or tested) one without the other',
      from: {},
      to: { circular: true },
    },
    {
      name: 'schemas-are-the-base',
      severity: 'error',
      comment: 'schemas/ imports only schemas/ and the mechanism registry (the parameter schemas of each graph kind)',
      from: { path: '^schemas/' },
      to: { dependencyTypesNot: ['npm', 'core'], pathNot: '^(schemas/|mechanisms/registry\\.ts$)' },
    },
    {
      name: 'registry-holds-schemas-only',
      severity: 'error',
      comment:
        "the registry and each kind's params.ts are schema code: they import only schemas/, each other and the kinds' facts.ts (plain constants the zod-free page also reads)",
      from: { path: '^mechanisms/(registry|[^/]+/params)\\.ts$' },
      to: { dependencyTypesNot: ['npm', 'core'], pathNot: '^(schemas/|mechanisms/[^/]+/(params|facts)\\.ts$)' },
    },
    {
      name: 'measurement-is-a-leaf',
      severity: 'error',
      comment: 'the measured data types import only schemas/',
      from: { path: '^server/measurement\\.ts$' },
      to: { dependencyTypesNot: ['npm', 'core'], pathNot: '^schemas/' },
    },
    {
      name: 'stages-do-not-import-orchestration',
      severity: 'error',
      comment:
        'mechanisms, metrics, gates, bundle, store, dashboard and the helpers below them are called by the orchestration, never the other way',
      from: { pathNot: `${ORCHESTRATION.replace('([/.]|$)', '/')}|^(bench|tests)/|^server/(cli|service|library)\\.ts$` },
      to: { path: ORCHESTRATION },
    },
    {
      name: 'run-is-below-worker-and-queue',
      severity: 'error',
      from: { path: '^server/run/' },
      to: { path: '^server/(cli|service|library|http|worker|queue)([/.]|$)' },
    },
    {
      name: 'queue-is-below-worker',
      severity: 'error',
      from: { path: '^server/queue/' },
      to: { path: '^server/(cli|service|library|http|worker)([/.]|$)' },
    },
    {
      name: 'worker-is-below-the-entry-points',
      severity: 'error',
      from: { path: '^server/worker/' },
      to: { path: '^server/(cli|service|library|http)([/.]|$)' },
    },
    ...STAGES.slice(0, -1).map((from, i) => ({
      name: `no-import-from-a-later-stage-${i + 1}`,
      severity: 'error',
      comment: `${from} is earlier in the data flow than ${laterStages(i)}`,
      from: { path: from },
      to: { path: `^(${laterStages(i)})/` },
    })),
    {
      name: 'page-bundle-has-no-server-code',
      severity: 'error',
      comment: 'the page runs in the browser: nothing it reaches may be server code (server/stats is pure arithmetic)',
      from: { path: '^renderer-page/src/(harness|dawn-page)\\.ts$' },
      to: { reachable: true, path: '^server/', pathNot: '^server/stats/' },
    },
    {
      name: 'page-code-imports-no-server-code',
      severity: 'error',
      from: { path: '^(renderer-page/src|mechanisms/[^/]+/page)/' },
      to: { pathNot: '^(renderer-page/src|mechanisms|schemas|server/stats)/|^three(/|$)|node_modules/three/' },
    },
    {
      name: 'server-has-no-page-code',
      severity: 'error',
      comment: 'TSL builders run only in the page',
      from: { pathNot: '^(renderer-page/src|mechanisms/[^/]+/page)/' },
      to: { path: '^(renderer-page/src|mechanisms/[^/]+/page)/|^three/(tsl|webgpu|addons)|node_modules/three/' },
    },
  ],
  options: {
    tsPreCompilationDeps: true,
    tsConfig: { fileName: 'tsconfig.json' },
    doNotFollow: { path: 'node_modules' },
    exclude: { path: '(^|/)(node_modules|dist)/' },
  },
};
