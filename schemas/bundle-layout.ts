import type { z } from 'zod';
import * as Files from './bundle-files.js';
import { CalibrationReport } from './calibration.js';
import { EvidenceManifest } from './evidence-manifest.js';
import { WorkloadManifest } from './manifest.js';

/** The JSON files of an evidence folder by name, each with the schema it is read back by. */
export const BUNDLE_FILES = {
  'evidence-manifest.json': EvidenceManifest,
  'workload-manifest.json': WorkloadManifest,
  'renderer-info.json': Files.RendererInfo,
  'pipeline-graph.json': Files.PipelineGraph,
  'performance-envelope.json': Files.PerformanceEnvelope,
  'frame-trace.json': Files.FrameTrace,
  'render-targets.json': Files.RenderTargets,
  'visual-errors.json': Files.VisualErrors,
  'mechanism-metrics.json': Files.MechanismMetrics,
  'gates.json': Files.GatesFile,
  'sweep-results.json': Files.SweepResults,
  'capture-session.json': Files.CaptureSessionDocument,
  'write-ledger.json': Files.WriteLedger,
  'module-sources.json': Files.ModuleSources,
  /** Not in a bundle: the report of a calibration folder, beside its run bundles. */
  'calibration.json': CalibrationReport,
} as const satisfies Record<string, z.ZodType>;

export type BundleFileName = keyof typeof BUNDLE_FILES;
export type BundleFile<N extends BundleFileName> = z.infer<(typeof BUNDLE_FILES)[N]>;

export const isBundleFileName = (name: string): name is BundleFileName => Object.hasOwn(BUNDLE_FILES, name);
