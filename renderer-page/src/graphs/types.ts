import type { RenderTarget, WebGPURenderer } from 'three/webgpu';
import type { Arm, Graph, WorkloadManifest } from '../../../schemas/manifest.js';
import type { PageAttachment, TexelType } from '../../../schemas/page-protocol.js';

export interface GraphContext {
  renderer: WebGPURenderer;
  manifest: WorkloadManifest;
  /** Device-pixel size of the final targets. */
  width: number;
  height: number;
}

export interface PassDescription {
  name: string;
  kind: string;
  attachments: PageAttachment[];
}

/** One measured variant of a graph: the passes its features need and nothing else. */
export interface BuiltArm {
  name: string;
  features: Arm['features'];
  /** Renders one frame into the arm's HDR target: the unit every timing sample covers. */
  draw(): void;
  passes(): PassDescription[];
  nodeCounts(): Record<string, number>;
  dispose(): void;
}

/** A render target read back for evidence, with the draw that fills it. */
export interface ReadbackView {
  name: string;
  arm: string;
  role: string;
  target: RenderTarget;
  channels: number;
  texelType: TexelType;
  draw(): void;
}

export interface BuiltGraph {
  arms: BuiltArm[];
  views: ReadbackView[];
  facts: Record<string, number>;
  dispose(): void;
}

export type GraphOf<K extends Graph['kind']> = Extract<Graph, { kind: K }>;
export type GraphBuilder<K extends Graph['kind']> = (ctx: GraphContext, graph: GraphOf<K>, arms: Arm[]) => BuiltGraph;
