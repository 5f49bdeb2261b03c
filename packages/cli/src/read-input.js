import { readFileSync, statSync } from 'node:fs';
import { extname } from 'node:path';
import { CodecError, decodeHdr, decodeHdreLegacy, hasGainMapSignal } from '@hdre/core';
import { decodeExr } from '@hdre/three';
import { InputError } from './cli-errors.js';
import { decodeUltraHdrFile } from './read-ultrahdr.js';

/** Largest input read: 2 GiB (beyond it a file is no environment map this tool can hold). */
export const MAX_INPUT_BYTES = 2 * 1024 ** 3;

/** Magic numbers: Radiance "#?", OpenEXR 76 2f 31 01, HDRE "HDRE" (legacy and v4); UltraHDR is a JPEG (FF D8) whose header signals a gain map. */
const MAGIC = /** @type {const} */ ([
  ['hdr', [0x23, 0x3f]],
  ['exr', [0x76, 0x2f, 0x31, 0x01]],
  ['hdre', [0x48, 0x44, 0x52, 0x45]],
]);
/** File-name extensions, consulted only when no magic number matches. */
const EXTENSIONS = { '.hdr': 'hdr', '.pic': 'hdr', '.exr': 'exr', '.hdre': 'hdre' };

/**
 * @typedef {'hdr' | 'exr' | 'hdre' | 'ultrahdr'} InputFormat
 * @typedef {{path: string, format: InputFormat, bytes: Uint8Array}} Input
 */

/**
 * Reads a whole input file and tells its format: by magic bytes first, by extension second (so
 * that a damaged .exr reaches the EXR decoder, which names what is wrong with it).
 * @param {string} path
 * @returns {Input}
 */
export function readInput(path) {
  let stat;
  try {
    stat = statSync(path);
  } catch (e) {
    throw new InputError(path, describeFsError(e), { cause: e });
  }
  if (stat.isDirectory()) throw new InputError(path, 'is a directory, not a file');
  if (!stat.isFile()) throw new InputError(path, 'is not a regular file');
  if (stat.size > MAX_INPUT_BYTES) {
    throw new InputError(path, `is ${stat.size} bytes, larger than the ${MAX_INPUT_BYTES / 1024 ** 3} GiB limit`);
  }
  if (stat.size === 0) throw new InputError(path, 'is empty');
  let buffer;
  try {
    buffer = readFileSync(path);
  } catch (e) {
    throw new InputError(path, describeFsError(e), { cause: e });
  }
  const bytes = new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength);
  return { path, format: detectFormat(bytes, path), bytes };
}

/**
 * @param {Uint8Array} bytes
 * @param {string} path
 * @returns {InputFormat}
 */
export function detectFormat(bytes, path) {
  if (hasGainMapSignal(bytes)) return 'ultrahdr';
  for (const [format, magic] of MAGIC) {
    if (bytes.length >= magic.length && magic.every((b, i) => bytes[i] === b)) return format;
  }
  const byName = EXTENSIONS[extname(path).toLowerCase()];
  if (byName) return byName;
  const head = Array.from(bytes.subarray(0, 4), (b) => b.toString(16).padStart(2, '0')).join(' ');
  if (bytes.length >= 2 && bytes[0] === 0xff && bytes[1] === 0xd8) {
    throw new InputError(path, `unknown format: a plain JPEG without a gain map, not UltraHDR (first bytes ${head})`);
  }
  throw new InputError(path, `unknown format: not Radiance .hdr, OpenEXR or HDRE (first bytes ${head})`);
}

/**
 * @typedef {{kind: 'image', format: 'hdr' | 'exr' | 'ultrahdr', image: import('@hdre/core').FloatImage, header: any, warnings: string[]}} DecodedImage
 * @typedef {{kind: 'hdre', format: 'hdre', hdre: ReturnType<typeof decodeHdreLegacy>, warnings: string[]}} DecodedHdre
 */

/**
 * Decodes an input; a CodecError becomes an InputError naming the file.
 * @param {Input} input
 * @param {{nonFinite?: 'error' | 'repair'}} [options]
 * @returns {DecodedImage | DecodedHdre}
 */
export function decodeInput(input, options = {}) {
  const nonFinite = options.nonFinite ?? 'error';
  try {
    if (input.format === 'hdre') {
      const hdre = decodeHdreLegacy(input.bytes, { nonFinite });
      return { kind: 'hdre', format: 'hdre', hdre, warnings: hdre.warnings };
    }
    if (input.format === 'hdr') {
      const { image, header } = decodeHdr(input.bytes, { nonFinite });
      return { kind: 'image', format: 'hdr', image, header, warnings: header.warnings };
    }
    if (input.format === 'ultrahdr') {
      const { image, layout, warnings } = decodeUltraHdrFile(input.bytes, { nonFinite });
      return { kind: 'image', format: 'ultrahdr', image, header: layout, warnings };
    }
    const { image, header, warnings } = decodeExr(input.bytes, { nonFinite });
    return { kind: 'image', format: 'exr', image, header, warnings };
  } catch (e) {
    if (e instanceof CodecError) throw new InputError(input.path, e.message, { cause: e });
    throw e;
  }
}

/**
 * One line for a node:fs error, without the path (the caller names it).
 * @param {unknown} e
 */
export function describeFsError(e) {
  const code = /** @type {any} */ (e)?.code;
  const known = {
    ENOENT: 'no such file or folder',
    EACCES: 'permission denied',
    EPERM: 'operation not permitted',
    EISDIR: 'is a directory',
    ENOTDIR: 'a folder in the path is a file',
    EROFS: 'read-only file system',
    ENOSPC: 'no space left on the device',
    EEXIST: 'already exists',
  };
  return known[code] ?? String(/** @type {any} */ (e)?.message ?? e).split('\n')[0];
}
