/** Facts more than one page reads from its built objects (or the shared page helpers do), under the keys the metrics read them by. */
export const BUILT_FACTS = {
  aspect: 'built.aspect',
  cameraFovRad: 'built.camera-fov-rad',
  dielectricProbeIor: 'built.dielectric-probe-ior',
  limitMaxColorAttachmentBytesPerSample: 'built.limit.max-color-attachment-bytes-per-sample',
  limitMaxSampledTexturesPerShaderStage: 'built.limit.max-sampled-textures-per-shader-stage',
  limitMaxSamplersPerShaderStage: 'built.limit.max-samplers-per-shader-stage',
  limitMaxStorageTexturesPerShaderStage: 'built.limit.max-storage-textures-per-shader-stage',
} as const;
