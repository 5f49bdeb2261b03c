import { decodeHdr } from '@hdre/core';
import { decodeExr } from '../exr/decode-exr.js';

/**
 * Radiance `.hdr` and OpenEXR panoramas: the whole file, decoded to an RGBA float32 equirect
 * (linear, rows top-down, three.js equirectUv mapping — what both decoders give, since a panorama
 * file's first row is its top). The viewer prefilters it at run time (panoramaToPmrem).
 */

/**
 * @param {'hdr' | 'exr'} format
 * @param {Uint8Array} bytes the whole file
 * @param {{nonFinite: 'error' | 'repair'}} options
 */
export function loadPanorama(format, bytes, options) {
  const { nonFinite } = options;
  let image;
  let warnings;
  if (format === 'hdr') {
    const decoded = decodeHdr(bytes, { nonFinite });
    image = decoded.image;
    warnings = decoded.header.warnings;
  } else {
    const decoded = decodeExr(bytes, { nonFinite });
    image = decoded.image;
    warnings = decoded.warnings;
  }
  return {
    format,
    equirect: toRgba(image),
    texture: null,
    complete: true,
    bytesLoaded: 0,
    bytesTotal: 0,
    warnings: [...warnings],
  };
}

/**
 * 1 channel → grey RGB, 3 → RGB; alpha 1 unless the image has one.
 * @param {{width: number, height: number, channels: number, data: Float32Array}} image
 * @returns {{width: number, height: number, channels: 4, data: Float32Array}}
 */
export function toRgba(image) {
  const { width, height, channels, data } = image;
  if (channels === 4) return { width, height, channels: 4, data };
  if (channels !== 1 && channels !== 3) throw new RangeError(`toRgba: channels must be 1, 3 or 4, got ${channels}`);
  const n = width * height;
  const out = new Float32Array(n * 4);
  for (let p = 0; p < n; p++) {
    const s = p * channels;
    const d = p * 4;
    out[d] = data[s];
    out[d + 1] = data[channels === 1 ? s : s + 1];
    out[d + 2] = data[channels === 1 ? s : s + 2];
    out[d + 3] = 1;
  }
  return { width, height, channels: 4, data: out };
}
