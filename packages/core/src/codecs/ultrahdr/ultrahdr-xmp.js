/**
 * The two XMP packets of an UltraHDR file (Android "Ultra HDR Image Format v1.0"; Adobe "Gain Map
 * Specification 1.0" §2 for the hdrgm: namespace), each in an APP1 segment whose payload starts with
 * the XMP signature "http://ns.adobe.com/xap/1.0/\0" (Adobe XMP Specification Part 3 §1.1.3).
 *
 * - primary image: hdrgm:Version and a GContainer directory (Container:Directory, one
 *   Container:Item per image with Item:Semantic "Primary" / "GainMap", Item:Mime, Item:Length);
 * - gain map image: hdrgm:Version, GainMapMin, GainMapMax, Gamma, OffsetSDR, OffsetHDR,
 *   HDRCapacityMin, HDRCapacityMax, BaseRenditionIsHDR as rdf:Description attributes. GainMapMin/Max
 *   and the capacities are log2 values; offsets are linear, in units where SDR white is 1.
 *
 * The writer uses the attribute form only (three's UltraHDRLoader reads attributes through
 * getAttribute); the reader also accepts the element form and rdf:Seq per-channel values.
 */

export const XMP_SIGNATURE = 'http://ns.adobe.com/xap/1.0/\0';
export const HDRGM_NAMESPACE = 'http://ns.adobe.com/hdr-gain-map/1.0/';
const CONTAINER_NAMESPACE = 'http://ns.google.com/photos/1.0/container/';
const ITEM_NAMESPACE = 'http://ns.google.com/photos/1.0/container/item/';
const RDF_NAMESPACE = 'http://www.w3.org/1999/02/22-rdf-syntax-ns#';

/**
 * Gain-map metadata, in the Adobe spec's units.
 * @typedef {object} GainMapMetadata
 * @property {number | number[]} gainMapMin  log2 of the smallest content boost (per channel when an array of 3)
 * @property {number | number[]} gainMapMax  log2 of the largest content boost
 * @property {number | number[]} gamma       > 0; stored value = normalised log boost ^ gamma
 * @property {number | number[]} offsetSdr   linear offset added to the SDR value, SDR white = 1
 * @property {number | number[]} offsetHdr   linear offset added to the HDR value
 * @property {number} hdrCapacityMin         log2 display headroom where the map starts to apply
 * @property {number} hdrCapacityMax         log2 display headroom where it applies fully
 * @property {boolean} [baseRenditionIsHdr]  false: the primary is the SDR rendition
 * @property {string} [version]              "1.0"
 */

/** @param {string} text */
function encodeAscii(text) {
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c > 0x7e) throw new RangeError(`XMP text must be ASCII, got code ${c} at ${i}`);
    out[i] = c;
  }
  return out;
}

/** @param {number | number[]} v */
function formatNumber(v) {
  if (Array.isArray(v)) throw new RangeError('the writer stores one value per field, not per channel');
  if (!Number.isFinite(v)) throw new RangeError(`XMP value must be finite, got ${v}`);
  return String(v);
}

/**
 * APP1 payload (signature + packet) of the primary image: the format's signal and the GContainer.
 * @param {{gainMapLength: number}} options byte length of the whole gain map JPEG
 * @returns {Uint8Array}
 */
export function buildPrimaryXmp({ gainMapLength }) {
  if (!Number.isInteger(gainMapLength) || gainMapLength < 4) {
    throw new RangeError(`gainMapLength must be a byte count, got ${gainMapLength}`);
  }
  const xml =
    `<x:xmpmeta xmlns:x="adobe:ns:meta/" x:xmptk="hdre"><rdf:RDF xmlns:rdf="${RDF_NAMESPACE}">` +
    `<rdf:Description rdf:about="" xmlns:Container="${CONTAINER_NAMESPACE}" xmlns:Item="${ITEM_NAMESPACE}"` +
    ` xmlns:hdrgm="${HDRGM_NAMESPACE}" hdrgm:Version="1.0"><Container:Directory><rdf:Seq>` +
    `<rdf:li rdf:parseType="Resource"><Container:Item Item:Semantic="Primary" Item:Mime="image/jpeg"/></rdf:li>` +
    `<rdf:li rdf:parseType="Resource"><Container:Item Item:Semantic="GainMap" Item:Mime="image/jpeg"` +
    ` Item:Length="${gainMapLength}"/></rdf:li></rdf:Seq></Container:Directory></rdf:Description></rdf:RDF></x:xmpmeta>`;
  return encodeAscii(XMP_SIGNATURE + xml);
}

/**
 * APP1 payload of the gain map image: the hdrgm: metadata as attributes.
 * @param {GainMapMetadata} metadata
 * @returns {Uint8Array}
 */
export function buildGainMapXmp(metadata) {
  const m = metadata;
  const fields = [
    ['Version', '1.0'],
    ['GainMapMin', formatNumber(m.gainMapMin)],
    ['GainMapMax', formatNumber(m.gainMapMax)],
    ['Gamma', formatNumber(m.gamma)],
    ['OffsetSDR', formatNumber(m.offsetSdr)],
    ['OffsetHDR', formatNumber(m.offsetHdr)],
    ['HDRCapacityMin', formatNumber(m.hdrCapacityMin)],
    ['HDRCapacityMax', formatNumber(m.hdrCapacityMax)],
    ['BaseRenditionIsHDR', m.baseRenditionIsHdr ? 'True' : 'False'],
  ];
  const attributes = fields.map(([k, v]) => ` hdrgm:${k}="${v}"`).join('');
  const xml =
    `<x:xmpmeta xmlns:x="adobe:ns:meta/" x:xmptk="hdre"><rdf:RDF xmlns:rdf="${RDF_NAMESPACE}">` +
    `<rdf:Description rdf:about="" xmlns:hdrgm="${HDRGM_NAMESPACE}"${attributes}/></rdf:RDF></x:xmpmeta>`;
  return encodeAscii(XMP_SIGNATURE + xml);
}

/**
 * The packet text of an APP1 payload, or null when it is not XMP (EXIF, ...). Bytes are read as
 * Latin-1: every name and value this reader looks for is ASCII.
 * @param {Uint8Array} bytes
 * @param {number} dataStart
 * @param {number} dataEnd
 * @returns {string | null}
 */
export function readXmpText(bytes, dataStart, dataEnd) {
  const n = XMP_SIGNATURE.length;
  if (dataEnd - dataStart < n) return null;
  for (let i = 0; i < n; i++) if (bytes[dataStart + i] !== XMP_SIGNATURE.charCodeAt(i)) return null;
  let text = '';
  for (let p = dataStart + n; p < dataEnd; p += 8192) {
    text += String.fromCharCode(...bytes.subarray(p, Math.min(dataEnd, p + 8192)));
  }
  return text;
}

/**
 * The raw text value(s) of the XMP property `prefix:name`: attribute form, simple element form, or
 * an rdf:Seq of rdf:li (per-channel). Undefined when absent.
 * @param {string} text
 * @param {string} qualified e.g. "hdrgm:GainMapMax"
 * @returns {string | string[] | undefined}
 */
export function xmpProperty(text, qualified) {
  const q = qualified.replace(':', '\\:');
  const attribute = new RegExp(`[\\s"']${q}\\s*=\\s*("([^"<]*)"|'([^'<]*)')`).exec(text);
  if (attribute) return attribute[2] ?? attribute[3];
  const element = new RegExp(`<${q}>([^<]*)</${q}>`).exec(text);
  if (element) return element[1].trim();
  const seq = new RegExp(`<${q}>\\s*<rdf:Seq>([^]{0,2000}?)</rdf:Seq>`).exec(text);
  if (seq) return Array.from(seq[1].matchAll(/<rdf:li>([^<]*)<\/rdf:li>/g), (m) => m[1].trim());
  return undefined;
}

/**
 * True when the packet declares the hdrgm: namespace (the format's signal, Ultra HDR v1 §"Signal").
 * @param {string} text
 */
export function hasGainMapNamespace(text) {
  return text.includes(HDRGM_NAMESPACE);
}

/**
 * The GContainer items of a primary XMP packet, in file order, or null when there is no directory.
 * @param {string} text
 * @returns {Array<{semantic: string, mime: string, length: number, padding: number}> | null}
 */
export function readContainerItems(text) {
  const start = text.indexOf('<Container:Directory');
  if (start < 0) return null;
  const end = text.indexOf('</Container:Directory>', start);
  const body = text.slice(start, end < 0 ? text.length : end);
  const items = [];
  for (const m of body.matchAll(/<Container:Item\b([^>]{0,2000})>/g)) {
    const one = ' ' + m[1];
    const semantic = xmpProperty(one, 'Item:Semantic');
    const mime = xmpProperty(one, 'Item:Mime');
    const length = xmpProperty(one, 'Item:Length');
    const padding = xmpProperty(one, 'Item:Padding');
    items.push({
      semantic: typeof semantic === 'string' ? semantic : '',
      mime: typeof mime === 'string' ? mime : '',
      length: typeof length === 'string' && /^\d+$/.test(length) ? Number(length) : -1,
      padding: typeof padding === 'string' && /^\d+$/.test(padding) ? Number(padding) : 0,
    });
  }
  return items;
}
