import { z } from 'zod';
import { ClaimName, LabelledNumber, Sha256, Slug, Verdict } from './labelled.js';

/** The schema-v2 envelope `evidence-manifest.json`: closed objects throughout. */

export const THREE_REVISION = '0.185.1';
const RelPath = z
  .string()
  .min(1)
  .max(512)
  .regex(/^[A-Za-z0-9._/-]+$/, 'relative path of [A-Za-z0-9._/-]')
  .refine((p) => !p.startsWith('/') && !p.split('/').includes('..'), 'no leading / and no .. segment');
const RoutePath = z.string().regex(/^\/demos\/[a-z0-9][a-z0-9/-]*\/(?:\?scenario=[a-z0-9][a-z0-9-]*)?$/, 'route path pattern');
const IsoDate = z.iso.datetime({ offset: true });
const BundleId = z
  .string()
  .min(1)
  .max(160)
  .regex(/^[A-Za-z0-9][A-Za-z0-9._:-]*$/);

export const Route = z.strictObject({
  path: RoutePath,
  scenario: Slug.nullable(),
  mechanism: Slug.nullable(),
  mode: Slug.nullable(),
  tier: Slug.nullable(),
  camera: Slug.nullable(),
  seed: z.string().regex(/^0x[a-f0-9]{8}$/),
  timeSeconds: LabelledNumber,
  stateDigest: Sha256,
});
export type Route = z.infer<typeof Route>;

export const Limitation = z.strictObject({
  id: Slug,
  status: z.enum(['ACTIVE', 'RESOLVED', 'NOT_APPLICABLE']),
  statement: z.string().min(1),
  affectedClaims: z.array(ClaimName),
});
export type Limitation = z.infer<typeof Limitation>;

export const ClaimVerdicts = z.strictObject({
  visualCorrectness: Verdict,
  mechanismCorrectness: Verdict,
  performanceCompliance: Verdict,
  gpuAttribution: Verdict,
  lifecycleStability: Verdict,
  visualError: Verdict.optional(),
});
export type ClaimVerdicts = z.infer<typeof ClaimVerdicts>;

const identity = <K extends string>(kind: K) => z.strictObject({ kind: z.literal(kind), digest: Sha256 });
const fileRef = <K extends string>(kind: K) =>
  z.strictObject({ kind: z.literal(kind), path: RelPath, sha256: Sha256, byteLength: z.number().int().min(1) });

export const CaptureSessionRef = z
  .strictObject({
    sessionId: BundleId,
    profile: z.enum(['correctness', 'physical-route', 'performance']),
    automationSurface: z.string().min(1),
    adapterClass: z.enum(['hardware', 'software', 'unknown']),
    adapterIdentity: identity('gpu-adapter'),
    deviceIdentity: identity('gpu-device'),
    browserIdentity: identity('browser'),
    osIdentity: identity('operating-system'),
    refreshIdentity: identity('display-refresh'),
    colorIdentity: identity('color-pipeline'),
    limitationsDigest: Sha256,
    threeRevision: z.literal(THREE_REVISION),
    sourceClosureHash: Sha256,
    buildRevision: Sha256,
    startedAt: IsoDate,
    finishedAt: IsoDate,
    routePath: RoutePath,
    routeDigest: Sha256,
    stateDigest: Sha256,
    document: fileRef('capture-session-document'),
    writeLedger: fileRef('capture-session-write-ledger'),
    rendererInitialized: z.literal(true),
    isWebGPUBackend: z.literal(true),
    timestampQuerySupported: z.boolean(),
    routeSetPaths: z.array(RoutePath).min(1).optional(),
    routeSetDigest: Sha256.optional(),
  })
  .refine((s) => (s.routeSetPaths === undefined) === (s.routeSetDigest === undefined), 'routeSetPaths and routeSetDigest come together');
export type CaptureSessionRef = z.infer<typeof CaptureSessionRef>;

export const FileKind = z.enum([
  'normative-json',
  'supplementary-json',
  'capture-session-document',
  'capture-session-write-ledger',
  'raw-readback',
  'binary-artifact',
  'evidence-manifest',
]);
export type FileKind = z.infer<typeof FileKind>;

export const FileEntry = z.discriminatedUnion('status', [
  z.strictObject({ path: RelPath, status: z.literal('captured'), kind: FileKind, sha256: Sha256, byteLength: z.number().int().min(0) }),
  z.strictObject({ path: RelPath, status: z.literal('not-applicable'), kind: FileKind, reason: z.string().min(1) }),
  z.strictObject({
    path: z.literal('evidence-manifest.json'),
    status: z.literal('self-excluded'),
    kind: z.literal('evidence-manifest'),
    reason: z.string().min(1),
  }),
]);
export type FileEntry = z.infer<typeof FileEntry>;

const PngPath = RelPath.refine((p) => p.endsWith('.png'), 'must end .png');
const ImageRole = z.string().regex(/^[a-z0-9][a-z0-9.-]*$/);
export const ImageEntry = z.union([
  z.strictObject({
    path: PngPath,
    status: z.literal('captured'),
    kind: z.literal('direct-capture'),
    role: ImageRole,
    mediaType: z.literal('image/png'),
    sha256: Sha256,
    byteLength: z.number().int().min(1),
  }),
  z.strictObject({
    path: PngPath,
    status: z.literal('captured'),
    kind: z.literal('derived-image'),
    role: ImageRole,
    mediaType: z.literal('image/png'),
    sha256: Sha256,
    byteLength: z.number().int().min(1),
    derivation: z.strictObject({ method: z.string().min(1), implementation: RelPath, parametersDigest: Sha256 }),
    sourceCaptures: z.array(RelPath).min(1),
  }),
  z.strictObject({
    path: PngPath,
    status: z.literal('not-applicable'),
    kind: z.literal('not-applicable'),
    role: ImageRole,
    notApplicableProof: z.strictObject({
      reason: z.string().min(1),
      pipelineGraphPath: z.literal('pipeline-graph.json'),
      pipelineGraphDigest: Sha256,
    }),
  }),
]);
export type ImageEntry = z.infer<typeof ImageEntry>;

const NotReviewed = z.strictObject({
  status: z.literal('NOT_REVIEWED'),
  reviewer: z.null(),
  reviewedAt: z.null(),
  reviewDigest: z.null(),
  reviewedImages: z.array(RelPath).max(0),
  notes: z.array(z.string()).max(0),
});
const Reviewed = z.strictObject({
  status: z.enum(['APPROVED', 'REJECTED', 'PENDING']),
  reviewer: z.string().min(1).nullable(),
  reviewedAt: IsoDate.nullable(),
  reviewDigest: Sha256.nullable(),
  reviewedImages: z.array(RelPath),
  notes: z.array(z.string()),
});
const Binding = z.strictObject({ envelopeFilesDigest: Sha256, imagesDigest: Sha256, claimVerdictsDigest: Sha256 });
export const Promotion = z.discriminatedUnion('status', [
  z.strictObject({ status: z.literal('NOT_ELIGIBLE'), binding: z.null(), bindingDigest: z.null(), visualSignoff: NotReviewed }),
  z.strictObject({
    status: z.enum(['PENDING_VISUAL_SIGNOFF', 'APPROVED', 'REJECTED']),
    binding: Binding,
    bindingDigest: Sha256,
    visualSignoff: Reviewed,
  }),
]);
export type Promotion = z.infer<typeof Promotion>;

export const EvidenceManifest = z
  .strictObject({
    schemaVersion: z.literal(2),
    labId: Slug,
    bundleId: BundleId,
    bundleKind: z.enum(['raw-capture-session', 'release-bundle', 'contract-fixture']),
    publishable: z.boolean(),
    skill: z.string().regex(/^threejs-[a-z0-9][a-z0-9-]*$/),
    threeRevision: z.literal(THREE_REVISION),
    sourceClosureHash: Sha256,
    buildRevision: Sha256,
    route: Route,
    routeSet: z.array(Route).min(1).optional(),
    limitations: z.array(Limitation),
    claimVerdicts: ClaimVerdicts,
    captureSessions: z.array(CaptureSessionRef),
    files: z.array(FileEntry).min(1),
    images: z.array(ImageEntry),
    promotion: Promotion,
  })
  .superRefine((m, ctx) => {
    const paths = m.files.map((f) => f.path);
    if (new Set(paths).size !== paths.length) ctx.addIssue({ code: 'custom', path: ['files'], message: 'file paths must be unique' });
    if (m.files.filter((f) => f.status === 'self-excluded').length !== 1) {
      ctx.addIssue({ code: 'custom', path: ['files'], message: 'the envelope lists itself exactly once as self-excluded' });
    }
    if (m.bundleKind === 'raw-capture-session') {
      if (m.captureSessions.length !== 1)
        ctx.addIssue({ code: 'custom', path: ['captureSessions'], message: 'a raw capture session has exactly one capture session' });
      if (m.publishable) ctx.addIssue({ code: 'custom', path: ['publishable'], message: 'a raw capture session is not publishable' });
      if (m.promotion.status !== 'NOT_ELIGIBLE')
        ctx.addIssue({ code: 'custom', path: ['promotion', 'status'], message: 'a raw capture session is NOT_ELIGIBLE' });
    }
    const verdicts = Object.values(m.claimVerdicts);
    if (m.bundleKind === 'contract-fixture') {
      if (m.captureSessions.length !== 0)
        ctx.addIssue({ code: 'custom', path: ['captureSessions'], message: 'a contract fixture has no capture sessions' });
      if (verdicts.includes('PASS'))
        ctx.addIssue({ code: 'custom', path: ['claimVerdicts'], message: 'a contract fixture claims no PASS' });
    }
    if (m.claimVerdicts.performanceCompliance === 'PASS') {
      const ok =
        m.claimVerdicts.gpuAttribution === 'PASS' &&
        m.captureSessions.some((s) => s.profile === 'performance' && s.adapterClass === 'hardware' && s.timestampQuerySupported);
      if (!ok) {
        ctx.addIssue({
          code: 'custom',
          path: ['claimVerdicts', 'performanceCompliance'],
          message: 'performance PASS needs gpuAttribution PASS and a hardware performance session with timestamps',
        });
      }
    }
    if (m.publishable) {
      const c = m.claimVerdicts;
      const ok =
        m.bundleKind === 'release-bundle' &&
        m.promotion.status === 'APPROVED' &&
        [c.visualCorrectness, c.mechanismCorrectness, c.lifecycleStability].every((v) => v === 'PASS');
      if (!ok)
        ctx.addIssue({
          code: 'custom',
          path: ['publishable'],
          message: 'publishable needs a release bundle, APPROVED promotion and visual/mechanism/lifecycle PASS',
        });
    }
  });
export type EvidenceManifest = z.infer<typeof EvidenceManifest>;
