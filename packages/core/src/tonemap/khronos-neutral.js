/**
 * Khronos PBR Neutral tone mapping, as three.js r187 `NeutralToneMapping`
 * (src/renderers/shaders/ShaderChunk/tonemapping_pars_fragment.glsl.js), from the Khronos
 * specification (github.com/KhronosGroup/ToneMapping, PBR_Neutral/README.md):
 *
 *   x = min(r, g, b); offset = x < 0.08 ? x − 6.25 x² : 0.04;  c −= offset
 *   p = max(c);  if p < K_s: return c                      K_s = 0.8 − 0.04 (start of compression)
 *   d = 1 − K_s;  p_n = 1 − d² / (p + d − K_s);  c *= p_n / p
 *   g = 1 − 1 / (K_d (p − p_n) + 1);  return mix(c, p_n, g)  K_d = 0.15 (desaturation)
 *
 * Input: exposed linear Rec.709 RGB (>= 0); output: display-linear RGB in [0, 1].
 */

/** Start of highlight compression, 0.8 − 0.04 (Khronos PBR Neutral; three.js StartCompression). */
export const NEUTRAL_START_COMPRESSION = 0.8 - 0.04;
/** Desaturation speed of compressed highlights, 0.15 (Khronos PBR Neutral; three.js Desaturation). */
export const NEUTRAL_DESATURATION = 0.15;

/**
 * @param {number} r @param {number} g @param {number} b exposed linear RGB, each >= 0 and finite
 * @param {number[]} out receives display-linear [r, g, b]
 * @returns {number[]} out
 */
export function neutralToneMap(r, g, b, out) {
  const x = Math.min(r, g, b);
  const offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  r -= offset;
  g -= offset;
  b -= offset;
  const peak = Math.max(r, g, b);
  if (peak < NEUTRAL_START_COMPRESSION) {
    out[0] = r;
    out[1] = g;
    out[2] = b;
    return out;
  }
  const d = 1 - NEUTRAL_START_COMPRESSION;
  const newPeak = 1 - (d * d) / (peak + d - NEUTRAL_START_COMPRESSION);
  const s = newPeak / peak;
  const t = 1 - 1 / (NEUTRAL_DESATURATION * (peak - newPeak) + 1);
  out[0] = r * s + (newPeak - r * s) * t;
  out[1] = g * s + (newPeak - g * s) * t;
  out[2] = b * s + (newPeak - b * s) * t;
  return out;
}
