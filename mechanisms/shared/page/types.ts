import type { RenderTarget, WebGPURenderer } from 'three/webgpu';
import type { PlannedArm } from '../../../schemas/arm-plan.js';
import type { Graph } from '../../../schemas/manifest.js';
import type { PageAttachment, TexelType } from '../../../schemas/page-protocol.js';

export interface PassDescription {
  name: string;
  kind: string;
  attachments: PageAttachment[];
}

/** A render target read back for evidence, with the draw that fills it. */
export interface ReadbackView {
  name: string;
  role: string;
  target: RenderTarget;
  /** Which of the target's textures holds the view (a target of several, drawn at once by MRT); the first when unset. */
  attachment?: number;
  texelType: TexelType;
  /** Views of one target share their draw: the harness calls each draw once per redraw of the arm's views. */
  draw(): void;
  /**
   * Drawn right after its arm's draw, it reads that draw's frame (its passes as the draw left them):
   * the harness starts no node frame before it. Every other view is drawn as a frame of its own.
   */
  sameFrame?: boolean;
}

/** One planned arm as built: the passes its features need and nothing else. */
export interface BuiltArm {
  /** Renders one frame into the arm's HDR target: the unit every timing sample covers. */
  draw(): void;
  views: ReadbackView[];
  passes(): PassDescription[];
  nodeCounts(): Record<string, number>;
  facts: Record<string, number>;
  dispose(): void;
}

export type GraphOf<K extends Graph['kind']> = Extract<Graph, { kind: K }>;
export type ArmOf<K extends Graph['kind']> = PlannedArm & { graph: GraphOf<K> };
/**
 * What each mechanism's page module exports: given the renderer and one planned arm (its graph's
 * parameters, declared features, device-pixel size and the manifest's seed), it builds the arm and
 * returns its draw, readback views, pass descriptions and the facts read from the built objects.
 */
export type ArmBuilder<K extends Graph['kind']> = (renderer: WebGPURenderer, arm: ArmOf<K>) => BuiltArm;
