import { CodecError } from '@hdre/core';

/**
 * Tells an environment file's format from its first bytes (never from its URL's extension).
 *
 * Signatures:
 * - HDRE v4: ASCII `HDRE`, then the f32 4.0 at byte 4, little-endian (hdre-v4/SPEC.md §3);
 * - legacy HDRE (1.x–3.0): `HDRE` with any other value there (REFERENCE.md §1; its own reader
 *   refuses versions it does not know);
 * - Radiance `.hdr`: `#?` (Radiance "File Formats": the first line is `#?PROGRAM`);
 * - OpenEXR: the u32 magic 20000630, bytes `76 2f 31 01` (OpenEXR file layout, "magic number");
 * - JPEG: the SOI marker and the first marker's prefix, `ff d8 ff` (ITU-T T.81 §B.1.1.3): a
 *   candidate UltraHDR / gain-map file, which three's UltraHDRLoader confirms or refuses.
 */

/** The formats {@link detectEnvironmentFormat} returns. */
export const ENVIRONMENT_FORMATS = Object.freeze(['hdre-v4', 'hdre-legacy', 'hdr', 'exr', 'ultrahdr']);

/** Bytes the detection looks at: `HDRE` + the f32 version. */
export const DETECT_BYTES = 8;

const HDRE_MAGIC = [0x48, 0x44, 0x52, 0x45];
const HDRE_V4_VERSION = 4;
const RADIANCE_MAGIC = [0x23, 0x3f];
const EXR_MAGIC = [0x76, 0x2f, 0x31, 0x01];
const JPEG_MAGIC = [0xff, 0xd8, 0xff];

/** Signatures of files people point a viewer at by mistake, named in the error. */
const KNOWN_OTHERS = Object.freeze([
  { magic: [0x89, 0x50, 0x4e, 0x47], name: 'a PNG image' },
  { magic: [0x47, 0x49, 0x46, 0x38], name: 'a GIF image' },
  { magic: [0x52, 0x49, 0x46, 0x46], name: 'a RIFF file (WebP?)' },
  { magic: [0x1f, 0x8b], name: 'gzip data' },
  { magic: [0x50, 0x4b, 0x03, 0x04], name: 'a ZIP archive' },
  { magic: [0x67, 0x6c, 0x54, 0x46], name: 'a glTF binary (.glb)' },
  { magic: [0xab, 0x4b, 0x54, 0x58], name: 'a KTX texture' },
  { magic: [0x3c], name: 'HTML or XML text (an error page?)' },
  { magic: [0x7b], name: 'JSON text' },
]);

/**
 * @param {Uint8Array} bytes the file from byte 0: at least DETECT_BYTES of it, or all of a shorter file
 * @returns {'hdre-v4' | 'hdre-legacy' | 'hdr' | 'exr' | 'ultrahdr'}
 * @throws {CodecError} for anything else, naming what was found
 */
export function detectEnvironmentFormat(bytes) {
  if (!(bytes instanceof Uint8Array)) throw new TypeError('detectEnvironmentFormat: bytes must be a Uint8Array');
  if (startsWith(bytes, HDRE_MAGIC)) {
    if (bytes.length < DETECT_BYTES) {
      throw new CodecError('hdre', `file ends inside the signature and version (${bytes.length} bytes)`, {
        offset: bytes.length,
        field: 'version',
      });
    }
    const version = new DataView(bytes.buffer, bytes.byteOffset, DETECT_BYTES).getFloat32(4, true);
    return version === HDRE_V4_VERSION ? 'hdre-v4' : 'hdre-legacy';
  }
  if (startsWith(bytes, RADIANCE_MAGIC)) return 'hdr';
  if (startsWith(bytes, EXR_MAGIC)) return 'exr';
  if (startsWith(bytes, JPEG_MAGIC)) return 'ultrahdr';
  throw new CodecError(
    'environment',
    `not an HDRE, Radiance .hdr, OpenEXR or UltraHDR JPEG file: found ${describeBytes(bytes)}`,
    { offset: 0, field: 'magic' },
  );
}

/**
 * "a PNG image (89 50 4e 47 0d 0a 1a 0a)", "bytes 00 01 02 (\"...\")", "an empty file".
 * @param {Uint8Array} bytes
 */
function describeBytes(bytes) {
  if (bytes.length === 0) return 'an empty file';
  const head = bytes.subarray(0, DETECT_BYTES);
  const hex = Array.from(head, (b) => b.toString(16).padStart(2, '0')).join(' ');
  const text = String.fromCharCode(...Array.from(head, (b) => (b >= 0x20 && b < 0x7f ? b : 0x2e)));
  let start = 0;
  while (
    start < bytes.length &&
    start < 64 &&
    (bytes[start] === 0x20 || (bytes[start] >= 0x09 && bytes[start] <= 0x0d))
  )
    start++;
  const known = KNOWN_OTHERS.find((k) => startsWith(bytes.subarray(k.magic.length === 1 ? start : 0), k.magic));
  return `${known ? known.name : 'unknown bytes'} (${hex}, ${JSON.stringify(text)})`;
}

/** @param {Uint8Array} bytes @param {number[]} magic */
function startsWith(bytes, magic) {
  if (bytes.length < magic.length) return false;
  return magic.every((b, i) => bytes[i] === b);
}
