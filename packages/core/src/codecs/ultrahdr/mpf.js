/**
 * The Multi-Picture Format index (CIPA DC-007-2009 §5.2): an APP2 segment in the primary image
 * that locates the second image (the gain map) in the same file.
 *
 *   APP2 payload: "MPF\0", then a TIFF-style structure whose offsets count from its first byte
 *   (the "MP Endian" field, §5.2.2.1):
 *     +0  byte order "MM\0*" (big endian, what we write) or "II*\0"
 *     +4  u32 offset of the MP Index IFD (8)
 *     +8  u16 entry count, then 12-byte entries {u16 tag, u16 type, u32 count, u32 value|offset}:
 *           B000 MPFVersion  UNDEFINED x4  "0100"
 *           B001 NumberOfImages LONG x1    2
 *           B002 MPEntry     UNDEFINED x16n  offset of the MP Entry array
 *         u32 offset of the next IFD (0)
 *     MP Entry (16 bytes each, §5.2.3.3.1): u32 attribute, u32 size, u32 offset, u16 dep1, u16 dep2.
 *     The first image's offset is 0 (it holds the MPF); the others' count from the MP Endian field.
 *
 * three's UltraHDRLoader reads this layout at fixed positions (three entries, MP Entry array right
 * after the IFD), so the writer emits exactly it.
 */
import { CodecError } from '../../errors.js';

export const MPF_SIGNATURE = 'MPF\0';
const TAG_VERSION = 0xb000;
const TAG_NUMBER_OF_IMAGES = 0xb001;
const TAG_MP_ENTRY = 0xb002;
const TYPE_LONG = 4;
const TYPE_UNDEFINED = 7;
/** MP Entry attribute of the primary: representative image (bit 29) + type "Baseline MP Primary Image" 0x030000 (§5.2.3.3.1). */
const ATTRIBUTE_PRIMARY = 0x20030000;
/** MP Entry attribute of the gain map: JPEG data format (0), type code undefined (0x000000). */
const ATTRIBUTE_SECONDARY = 0x00000000;
const MP_ENTRY_BYTES = 16;
/** Bytes of the MPF payload we write: signature 4 + TIFF header 8 + IFD (2 + 3·12 + 4) + 2 entries. */
export const MPF_PAYLOAD_BYTES = 4 + 8 + 2 + 3 * 12 + 4 + 2 * MP_ENTRY_BYTES;
/** From the payload's first byte (the "M" of "MPF") to the MP Endian field. */
export const MPF_ENDIAN_OFFSET = 4;

/**
 * The MPF APP2 payload (without marker and length) for a primary of `primaryLength` bytes and a gain
 * map of `gainLength` bytes starting `gainOffset` bytes after the MP Endian field.
 * @param {{primaryLength: number, gainLength: number, gainOffset: number}} layout
 * @returns {Uint8Array}
 */
export function buildMpfPayload({ primaryLength, gainLength, gainOffset }) {
  for (const [name, v] of Object.entries({ primaryLength, gainLength, gainOffset })) {
    if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) throw new RangeError(`MPF ${name} must be a u32, got ${v}`);
  }
  const out = new Uint8Array(MPF_PAYLOAD_BYTES);
  const view = new DataView(out.buffer);
  for (let i = 0; i < 4; i++) out[i] = MPF_SIGNATURE.charCodeAt(i);
  const t = MPF_ENDIAN_OFFSET;
  view.setUint32(t, 0x4d4d002a, false); // "MM\0*"
  view.setUint32(t + 4, 8, false);
  view.setUint16(t + 8, 3, false);
  const entriesOffset = 8 + 2 + 3 * 12 + 4;
  /** @type {Array<[number, number, number, number]>} */
  const entries = [
    [TAG_VERSION, TYPE_UNDEFINED, 4, 0x30313030], // "0100"
    [TAG_NUMBER_OF_IMAGES, TYPE_LONG, 1, 2],
    [TAG_MP_ENTRY, TYPE_UNDEFINED, 2 * MP_ENTRY_BYTES, entriesOffset],
  ];
  entries.forEach(([tag, type, count, value], i) => {
    const e = t + 10 + 12 * i;
    view.setUint16(e, tag, false);
    view.setUint16(e + 2, type, false);
    view.setUint32(e + 4, count, false);
    view.setUint32(e + 8, value, false);
  });
  view.setUint32(t + 10 + 36, 0, false); // no next IFD
  const m = t + entriesOffset;
  view.setUint32(m, ATTRIBUTE_PRIMARY, false);
  view.setUint32(m + 4, primaryLength, false);
  view.setUint32(m + 8, 0, false);
  view.setUint32(m + 16, ATTRIBUTE_SECONDARY, false);
  view.setUint32(m + 20, gainLength, false);
  view.setUint32(m + 24, gainOffset, false);
  return out;
}

/**
 * Reads the MP Entry list of an MPF APP2 payload.
 * @param {Uint8Array} bytes the whole file
 * @param {number} dataStart first payload byte ("M" of "MPF")
 * @param {number} dataEnd one past the payload
 * @returns {{endianOffset: number, images: Array<{attribute: number, size: number, offset: number}>}}
 *   `endianOffset` is the file offset the entries' `offset` counts from
 */
export function readMpfPayload(bytes, dataStart, dataEnd) {
  const fail = (/** @type {string} */ message, /** @type {number} */ offset) => {
    throw new CodecError('ultrahdr', `MPF: ${message}`, { offset, field: 'MPF' });
  };
  const t = dataStart + MPF_ENDIAN_OFFSET;
  const length = dataEnd - t;
  if (length < 8) fail('truncated before the end of its TIFF header', dataEnd);
  const view = new DataView(bytes.buffer, bytes.byteOffset + t, length);
  const order = view.getUint32(0, false);
  if (order !== 0x4d4d002a && order !== 0x49492a00) fail(`bad byte order 0x${order.toString(16)}`, t);
  const le = order === 0x49492a00;
  const ifd = view.getUint32(4, le);
  if (ifd < 8 || ifd + 2 > length) fail(`MP Index IFD offset ${ifd} outside the segment (${length} bytes)`, t + 4);
  const count = view.getUint16(ifd, le);
  if (ifd + 2 + 12 * count > length) fail(`${count} IFD entries run past the segment`, t + ifd);
  let entryOffset = -1;
  let entryBytes = 0;
  for (let i = 0; i < count; i++) {
    const e = ifd + 2 + 12 * i;
    if (view.getUint16(e, le) === TAG_MP_ENTRY) {
      entryBytes = view.getUint32(e + 4, le);
      entryOffset = view.getUint32(e + 8, le);
    }
  }
  if (entryOffset < 0) fail('no MPEntry tag (B002)', t + ifd);
  if (entryBytes % MP_ENTRY_BYTES !== 0 || entryBytes < 2 * MP_ENTRY_BYTES) {
    fail(`MPEntry of ${entryBytes} bytes does not hold two or more 16-byte entries`, t + ifd);
  }
  if (entryOffset < 8 || entryOffset + entryBytes > length) {
    fail(`MPEntry array at ${entryOffset} (${entryBytes} bytes) outside the segment (${length} bytes)`, t + ifd);
  }
  const images = [];
  for (let i = 0; i < entryBytes / MP_ENTRY_BYTES; i++) {
    const m = entryOffset + MP_ENTRY_BYTES * i;
    images.push({
      attribute: view.getUint32(m, le),
      size: view.getUint32(m + 4, le),
      offset: view.getUint32(m + 8, le),
    });
  }
  return { endianOffset: t, images };
}
