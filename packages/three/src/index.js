export { decodeExr } from './exr/decode-exr.js';
export { encodeExr, EXR_WRITE_COMPRESSIONS, ENCODE_EXR_DEFAULTS } from './exr/encode-exr.js';
export { EXR_COMPRESSIONS } from './exr/read-exr-header.js';
export { mergeExposuresGpu, createGpuMerger, GPU_MERGE_DEFAULTS } from './merge/gpu-merge.js';
export { mergeInWorker } from './workers/merge-in-worker.js';
export { prefilterGgxGpu, GPU_PREFILTER_DEFAULTS } from './prefilter/gpu-prefilter.js';
export { loadEnvironment, LOAD_ENVIRONMENT_DEFAULTS } from './environment/load-environment.js';
export { detectEnvironmentFormat, ENVIRONMENT_FORMATS } from './environment/detect-environment-format.js';
export { createToneMapPass } from './tonemap/tone-map-pass.js';
