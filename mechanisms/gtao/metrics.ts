import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { gtaoAccuracyMetrics } from './gtao-accuracy.js';
import { gtaoBilateralMetrics } from './gtao-bilateral.js';
import { gtaoDerivedMetrics } from './gtao-derived.js';
import { gtaoDisplayMetrics } from './gtao-display.js';
import { gtaoDynamicContactMetrics } from './gtao-dynamic-contact.js';
import { gtaoGroundTruthMetrics } from './gtao-ground-truth.js';
import { gtaoMotionMetrics } from './gtao-motion.js';
import { gtaoNormalSourceMetrics } from './gtao-normals.js';
import { gtaoPhysicsMetrics } from './gtao-physics.js';
import { gtaoPlacementMetrics } from './gtao-placement.js';
import { gtaoReconstructionMetrics } from './gtao-reconstruction.js';
import { gtaoScreenEdgeMetrics } from './gtao-screen-edge.js';
import { gtaoShaderMetrics } from './gtao-shaders.js';
import { gtaoTemporalMetrics } from './gtao-temporal.js';
import { gtaoTraversalMetrics } from './gtao-traversals.js';
import { gtaoWorldScaleMetrics } from './gtao-world-scale.js';

/** Every GTAO claim group: derived vs built, placement, reconstruction, temporal, accuracy. */
export function gtaoMetrics(inputs: MetricInputs, out: MetricSet): void {
  gtaoDerivedMetrics(inputs, out);
  gtaoPlacementMetrics(inputs, out);
  gtaoReconstructionMetrics(inputs, out);
  gtaoBilateralMetrics(inputs, out);
  gtaoNormalSourceMetrics(inputs, out);
  gtaoTemporalMetrics(inputs, out);
  gtaoAccuracyMetrics(inputs, out);
  gtaoGroundTruthMetrics(inputs, out);
  gtaoShaderMetrics(inputs, out);
  gtaoPhysicsMetrics(inputs, out);
  gtaoWorldScaleMetrics(inputs, out);
  gtaoDisplayMetrics(inputs, out);
  gtaoScreenEdgeMetrics(inputs, out);
  gtaoDynamicContactMetrics(inputs, out);
  gtaoTraversalMetrics(inputs, out);
  gtaoMotionMetrics(inputs, out);
}
