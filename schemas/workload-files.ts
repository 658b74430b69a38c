import { z } from 'zod';
import { Slug } from './labelled.js';

/**
 * The files a workload brings beside its manifest (a module's sources, golden images): their paths,
 * limits and how they travel. The files travel with the workload (read from the manifest's folder
 * by the CLI, or from the uploaded archive) so that every worker uses the same bytes.
 */

export const MODULE_LIMITS = { maxFiles: 64, maxFileBytes: 1_048_576, maxTotalBytes: 4_194_304, maxParams: 64 } as const;

/** A POSIX path relative to the manifest's folder: plain segments only, never `..`, absolute or empty. */
export const WorkloadPath = z
  .string()
  .min(1)
  .max(200)
  .regex(
    /^(\.\/)?[A-Za-z0-9_][A-Za-z0-9_.-]*(\/[A-Za-z0-9_][A-Za-z0-9_.-]*)*$/,
    'a relative path inside the manifest folder: plain names separated by /, no .. or absolute path',
  );

/** `./a/b.ts` and `a/b.ts` name the same file. */
export const normalPath = (p: string) => p.replace(/^\.\//, '');

/**
 * The files a workload reads beside its manifest (module sources, golden images), base64 by path.
 * The CLI and the archive upload fill this in; the bundle hashes each file it used.
 */
export const WorkloadFiles = z
  .record(WorkloadPath, z.base64().max(Math.ceil(MODULE_LIMITS.maxFileBytes / 3) * 4))
  .refine((f) => Object.keys(f).length <= MODULE_LIMITS.maxFiles, `at most ${MODULE_LIMITS.maxFiles} files`);
export type WorkloadFiles = z.infer<typeof WorkloadFiles>;

/**
 * A golden image a view is compared against (a perceptual visual regression test): a file beside
 * the manifest, a PNG (8-bit sRGB, as a bundle's preview) or a `.f32` of raw little-endian RGBA
 * float32 linear texels; or `baseline: true`, the same view of the workload's approved baseline on
 * the server, fetched when the job is submitted (and then named as the `.f32` file it became).
 * `golden.<name>.<rmse|ssim|flip-ldr|flip-hdr>` are its metrics.
 */
export const GoldenImage = z.union([
  z.strictObject({
    arm: Slug.default('main'),
    view: Slug,
    file: WorkloadPath.refine((p) => /\.(png|f32)$/.test(p), 'a golden image is a .png or a raw .f32 file'),
  }),
  z.strictObject({ arm: Slug.default('main'), view: Slug, baseline: z.literal(true) }),
]);
export type GoldenImage = z.infer<typeof GoldenImage>;
