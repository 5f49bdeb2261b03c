/**
 * UltraHDR (gain-map JPEG) writing in Node: @hdre/core computes the SDR rendition, the gain map and
 * the container; jpeg-js compresses the two 8-bit pictures.
 *
 * Option `againstJpeg` measures the gain map against the SDR base *after* its JPEG round trip
 * (one extra JPEG decode). Measured on @pmndrs/assets scenes at quality 90 it did not lower the
 * error in stops and made the gain map up to 2x larger (it then carries JPEG noise): off by default.
 */
import jpeg from 'jpeg-js';
import { GAIN_MAP_DEFAULTS, computeGainMap, encodeUltraHdr } from '@hdre/core';

export const ULTRAHDR_FILE_DEFAULTS = Object.freeze({
  ...GAIN_MAP_DEFAULTS,
  /** JPEG quality of the SDR base, 1..100 (jpeg-js). */
  quality: /** @type {number} */ (90),
  /** JPEG quality of the gain map; default: the same as `quality`. */
  gainQuality: /** @type {number | undefined} */ (undefined),
  /** Measure gains against the JPEG-decoded base instead of the exact 8-bit clamp. */
  againstJpeg: false,
});

/**
 * @param {import('../../core/src/image/float-image.js').FloatImage} floatImage linear Rec.709, SDR white = 1
 * @param {Partial<typeof ULTRAHDR_FILE_DEFAULTS>} [options]
 * @returns {Uint8Array} the UltraHDR JPEG file
 */
export function encodeUltraHdrFile(floatImage, options = {}) {
  return encodeUltraHdrWithStats(floatImage, options).bytes;
}

/**
 * Same as {@link encodeUltraHdrFile}, with what computeGainMap reports (peak, peak kept, clipping).
 * @param {import('../../core/src/image/float-image.js').FloatImage} floatImage
 * @param {Partial<typeof ULTRAHDR_FILE_DEFAULTS>} [options]
 */
export function encodeUltraHdrWithStats(floatImage, options = {}) {
  const { quality, gainQuality, againstJpeg, ...gainOptions } = { ...ULTRAHDR_FILE_DEFAULTS, ...options };
  for (const [name, q] of /** @type {Array<[string, number]>} */ ([
    ['quality', quality],
    ['gainQuality', gainQuality ?? quality],
  ])) {
    if (!(Number.isInteger(q) && q >= 1 && q <= 100))
      throw new RangeError(`${name} must be an integer 1..100, got ${q}`);
  }
  let split = computeGainMap(floatImage, gainOptions);
  const sdrJpeg = toJpeg(split.sdr, /** @type {number} */ (quality));
  if (againstJpeg) {
    const decoded = jpeg.decode(sdrJpeg, { useTArray: true, formatAsRGBA: true });
    const sdr = {
      width: decoded.width,
      height: decoded.height,
      channels: 4,
      data: new Uint8Array(decoded.data.buffer, decoded.data.byteOffset, decoded.data.length),
    };
    split = computeGainMap(floatImage, { ...gainOptions, sdr });
  }
  const gainJpeg = toJpeg(split.gain, /** @type {number} */ (gainQuality ?? quality));
  const bytes = encodeUltraHdr({ sdrJpeg, gainJpeg, metadata: split.metadata });
  return { bytes, metadata: split.metadata, stats: split.stats, sdrBytes: sdrJpeg.length, gainBytes: gainJpeg.length };
}

/**
 * jpeg-js wants RGBA; a one-channel gain map is repeated into R, G and B.
 * @param {{width: number, height: number, channels: number, data: Uint8Array}} image
 * @param {number} quality
 * @returns {Uint8Array}
 */
function toJpeg(image, quality) {
  let rgba = image.data;
  if (image.channels === 1) {
    rgba = new Uint8Array(image.width * image.height * 4);
    for (let i = 0; i < image.width * image.height; i++) {
      rgba[4 * i] = rgba[4 * i + 1] = rgba[4 * i + 2] = image.data[i];
      rgba[4 * i + 3] = 255;
    }
  }
  const encoded = jpeg.encode({ data: rgba, width: image.width, height: image.height }, quality);
  return new Uint8Array(encoded.data.buffer, encoded.data.byteOffset, encoded.data.length);
}
