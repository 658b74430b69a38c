/** Facts the aurora-probe page reads from its built objects, under the keys its metrics read them by. */
export const AURORA_PROBE_FACTS = {
  probeElevationSpanRad: 'built.probe-elevation-span-rad',
  probeSupersamples: 'built.probe-supersamples',
} as const;
