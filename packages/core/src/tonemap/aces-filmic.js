/**
 * ACES filmic tone mapping as three.js r187 `ACESFilmicToneMapping`
 * (src/renderers/shaders/ShaderChunk/tonemapping_pars_fragment.glsl.js): Stephen Hill's fit of
 * the ACES RRT + sRGB ODT (github.com/selfshadow/ltc_code, webgl/shaders/ltc/ltc_blit.fs), with
 * three's brightening factor 1/0.6 applied to the exposed input (three.js issue #19621).
 *
 *   c = M_in · (c / 0.6)                    sRGB → XYZ → D65→D60 → AP1 → RRT_SAT
 *   c = (c (c + 0.0245786) − 0.000090537) / (c (0.983729 c + 0.4329510) + 0.238081)   per channel
 *   c = clamp(M_out · c, 0, 1)             ODT_SAT → XYZ → D60→D65 → sRGB
 *
 * The matrices are written row-major here (out_i = Σ_j M[i][j] c_j); three's GLSL lists the same
 * numbers column by column. The GPU pass (packages/three/src/tonemap/) builds its GLSL matrices
 * from these arrays, so the two cannot disagree.
 */

/** Three's exposure / 0.6 brightening of the ACES fit (three.js #19621). */
export const ACES_EXPOSURE_BIAS = 1 / 0.6;

/** Input matrix, row-major (three.js ACESInputMat, transposed from its column form). */
export const ACES_INPUT_MATRIX = Object.freeze([
  [0.59719, 0.35458, 0.04823],
  [0.076, 0.90834, 0.01566],
  [0.0284, 0.13383, 0.83777],
]);

/** Output matrix, row-major (three.js ACESOutputMat). */
export const ACES_OUTPUT_MATRIX = Object.freeze([
  [1.60475, -0.53108, -0.07367],
  [-0.10208, 1.10813, -0.00605],
  [-0.00327, -0.07276, 1.07602],
]);

/** @param {number} v */
function rrtAndOdtFit(v) {
  return (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.432951) + 0.238081);
}

/** @param {number} v */
function clamp01(v) {
  return v > 0 ? (v < 1 ? v : 1) : 0;
}

/**
 * @param {number} r @param {number} g @param {number} b exposed linear RGB, each >= 0 and finite
 * @param {number[]} out receives display-linear [r, g, b] in [0, 1]
 * @returns {number[]} out
 */
export function acesFilmicToneMap(r, g, b, out) {
  r *= ACES_EXPOSURE_BIAS;
  g *= ACES_EXPOSURE_BIAS;
  b *= ACES_EXPOSURE_BIAS;
  const M = ACES_INPUT_MATRIX;
  const x = rrtAndOdtFit(M[0][0] * r + M[0][1] * g + M[0][2] * b);
  const y = rrtAndOdtFit(M[1][0] * r + M[1][1] * g + M[1][2] * b);
  const z = rrtAndOdtFit(M[2][0] * r + M[2][1] * g + M[2][2] * b);
  const N = ACES_OUTPUT_MATRIX;
  out[0] = clamp01(N[0][0] * x + N[0][1] * y + N[0][2] * z);
  out[1] = clamp01(N[1][0] * x + N[1][1] * y + N[1][2] * z);
  out[2] = clamp01(N[2][0] * x + N[2][1] * y + N[2][2] * z);
  return out;
}
