/**
 * Texels of 1 (grey), 3 (RGB) or 4 (RGBA) interleaved float channels as RGBA, the layout WebGL
 * uploads of HDR data use: grey is copied into R, G and B; alpha 1 is added where there was none.
 * RGBA input is returned as it is (not copied).
 *
 * @param {Float32Array} values interleaved texels, `channels` values each
 * @param {number} channels 1, 3 or 4
 * @returns {Float32Array} 4 values per texel
 */
export function toRgbaTexels(values, channels) {
  if (!(values instanceof Float32Array)) throw new TypeError('toRgbaTexels: values must be a Float32Array');
  if (channels === 4) return values;
  if (channels !== 1 && channels !== 3)
    throw new RangeError(`toRgbaTexels: channels must be 1, 3 or 4, got ${channels}`);
  if (values.length % channels !== 0) {
    throw new RangeError(`toRgbaTexels: ${values.length} values are not whole texels of ${channels} channels`);
  }
  const n = values.length / channels;
  const out = new Float32Array(n * 4);
  for (let p = 0; p < n; p++) {
    const s = p * channels;
    const d = p * 4;
    out[d] = values[s];
    out[d + 1] = values[channels === 1 ? s : s + 1];
    out[d + 2] = values[channels === 1 ? s : s + 2];
    out[d + 3] = 1;
  }
  return out;
}
