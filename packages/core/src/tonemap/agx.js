/**
 * AgX tone mapping as three.js r187 `AgXToneMapping`
 * (src/renderers/shaders/ShaderChunk/tonemapping_pars_fragment.glsl.js): Filament's port
 * (github.com/google/filament/pull/7236) of Blender's AgX in Rec.2020 primaries, with the
 * sigmoid replaced by the 6th-order polynomial fit of iolite-engine.com/blog_posts/minimal_agx_implementation
 * (mean squared error 3.67e-6).
 *
 *   c = M_inset · M_709→2020 · c
 *   c = clamp((log2(max(c, 1e-10)) − EV_min) / (EV_max − EV_min), 0, 1)
 *        EV_min = log2(2^−10 · 0.18) = −12.47393, EV_max = log2(2^6.5 · 0.18) = 4.026069
 *   c = 15.5 c⁶ − 40.14 c⁵ + 31.96 c⁴ − 6.868 c³ + 0.4298 c² + 0.1191 c − 0.00232   per channel
 *   c = M_outset · c;  c = max(c, 0)^2.2;  c = clamp(M_2020→709 · c, 0, 1)
 *
 * Matrices row-major (out_i = Σ_j M[i][j] c_j); three's GLSL lists them column by column. The Rec.
 * 709 ↔ 2020 matrices are ITU-R BT.2407-2017's, rounded to 4 digits as three has them. The GPU pass
 * builds its GLSL matrices from these arrays.
 */

/** Linear Rec.709 → linear Rec.2020 (ITU-R BT.2407-2017, as three.js LINEAR_SRGB_TO_LINEAR_REC2020). */
export const REC709_TO_REC2020 = Object.freeze([
  [0.6274, 0.3293, 0.0433],
  [0.0691, 0.9195, 0.0113],
  [0.0164, 0.088, 0.8956],
]);

/** Linear Rec.2020 → linear Rec.709 (ITU-R BT.2407-2017, as three.js LINEAR_REC2020_TO_LINEAR_SRGB). */
export const REC2020_TO_REC709 = Object.freeze([
  [1.6605, -0.5876, -0.0728],
  [-0.1246, 1.1329, -0.0083],
  [-0.0182, -0.1006, 1.1187],
]);

/** AgX inset matrix (three.js AgXInsetMatrix / Filament), row-major. */
export const AGX_INSET_MATRIX = Object.freeze([
  [0.856627153315983, 0.0951212405381588, 0.0482516061458583],
  [0.137318972929847, 0.761241990602591, 0.101439036467562],
  [0.11189821299995, 0.0767994186031903, 0.811302368396859],
]);

/** AgX outset matrix (three.js AgXOutsetMatrix, the inverse of Filament's AgXOutsetMatrixInv), row-major. */
export const AGX_OUTSET_MATRIX = Object.freeze([
  [1.1271005818144368, -0.11060664309660323, -0.016493938717834573],
  [-0.1413297634984383, 1.157823702216272, -0.016493938717834257],
  [-0.14132976349843826, -0.11060664309660294, 1.2519364065950405],
]);

/** log2(2^−10 · 0.18): the darkest exposure the AgX log encoding keeps (three.js AgxMinEv). */
export const AGX_MIN_EV = -12.47393;
/** log2(2^6.5 · 0.18): the brightest (three.js AgxMaxEv). */
export const AGX_MAX_EV = 4.026069;

/** The 6th-order fit of AgX's default-contrast sigmoid, x in [0, 1]. @param {number} x */
function agxContrast(x) {
  const x2 = x * x;
  const x4 = x2 * x2;
  return 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232;
}

/** log2 encoding of one channel into [0, 1]. @param {number} v */
function agxLog(v) {
  const e = (Math.log2(Math.max(v, 1e-10)) - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
  return agxContrast(e > 0 ? (e < 1 ? e : 1) : 0);
}

/** @param {number} v */
function clamp01(v) {
  return v > 0 ? (v < 1 ? v : 1) : 0;
}

/**
 * @param {number} r @param {number} g @param {number} b exposed linear Rec.709 RGB, >= 0 and finite
 * @param {number[]} out receives display-linear Rec.709 [r, g, b] in [0, 1]
 * @returns {number[]} out
 */
export function agxToneMap(r, g, b, out) {
  const A = REC709_TO_REC2020;
  const r1 = A[0][0] * r + A[0][1] * g + A[0][2] * b;
  const g1 = A[1][0] * r + A[1][1] * g + A[1][2] * b;
  const b1 = A[2][0] * r + A[2][1] * g + A[2][2] * b;
  const I = AGX_INSET_MATRIX;
  const r2 = agxLog(I[0][0] * r1 + I[0][1] * g1 + I[0][2] * b1);
  const g2 = agxLog(I[1][0] * r1 + I[1][1] * g1 + I[1][2] * b1);
  const b2 = agxLog(I[2][0] * r1 + I[2][1] * g1 + I[2][2] * b1);
  const O = AGX_OUTSET_MATRIX;
  const r3 = Math.max(0, O[0][0] * r2 + O[0][1] * g2 + O[0][2] * b2) ** 2.2;
  const g3 = Math.max(0, O[1][0] * r2 + O[1][1] * g2 + O[1][2] * b2) ** 2.2;
  const b3 = Math.max(0, O[2][0] * r2 + O[2][1] * g2 + O[2][2] * b2) ** 2.2;
  const B = REC2020_TO_REC709;
  out[0] = clamp01(B[0][0] * r3 + B[0][1] * g3 + B[0][2] * b3);
  out[1] = clamp01(B[1][0] * r3 + B[1][1] * g3 + B[1][2] * b3);
  out[2] = clamp01(B[2][0] * r3 + B[2][1] * g3 + B[2][2] * b3);
  return out;
}
