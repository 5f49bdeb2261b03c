/**
 * The bytes of one HTTP response body while they arrive: a buffer that a stream reader fills, and
 * `waitUntil(end)` for readers that want to decode a part as soon as it is there. Positions are
 * FILE offsets (byte 0 of the file), so a range body (206, starting at `offset`) and a whole body
 * (200, offset 0) are read the same way.
 *
 * The buffer holds `capacity` bytes up front (the Content-Length, or the length asked for) and
 * grows by doubling when a body without a length keeps going, never past `limit` bytes: a body
 * longer than `limit` is cut there (a range request's extra bytes are not wanted) and the
 * stream's reader is cancelled.
 */
export class ArrivingBytes {
  /**
   * @param {number} offset file offset of the body's first byte
   * @param {number} capacity bytes to allocate at first (≤ limit)
   * @param {number} limit most bytes kept; the body ends there
   */
  constructor(offset, capacity, limit) {
    this.offset = offset;
    this.limit = limit;
    this.buffer = new Uint8Array(Math.max(0, Math.min(capacity, limit)));
    this.received = 0;
    this.ended = false;
    /** @type {unknown} */
    this.error = null;
    /** @type {Set<() => void>} */
    this.waiters = new Set();
  }

  /** File offset just past the last byte received. */
  get end() {
    return this.offset + this.received;
  }

  /** True once `limit` bytes are held: the rest of the body is not wanted. */
  get full() {
    return this.received >= this.limit;
  }

  /**
   * Appends bytes of the body (those past `limit` are dropped).
   * @param {Uint8Array} chunk
   * @returns {number} bytes kept
   */
  push(chunk) {
    if (this.ended) return 0;
    const n = Math.min(chunk.length, this.limit - this.received);
    if (n <= 0) return 0;
    if (this.received + n > this.buffer.length) {
      let size = Math.max(this.buffer.length * 2, 65536);
      while (size < this.received + n) size *= 2;
      const grown = new Uint8Array(Math.min(size, this.limit));
      grown.set(this.buffer.subarray(0, this.received));
      this.buffer = grown;
    }
    this.buffer.set(n === chunk.length ? chunk : chunk.subarray(0, n), this.received);
    this.received += n;
    this.wake();
    return n;
  }

  /** The body is over (or no more of it is wanted). */
  finish() {
    this.ended = true;
    this.wake();
  }

  /** The body failed: waiting readers reject with `error`. @param {unknown} error */
  fail(error) {
    if (this.ended) return;
    this.error = error;
    this.ended = true;
    this.wake();
  }

  /**
   * Resolves once the bytes up to file offset `end` are here, or the body is over without them;
   * rejects with the body's error when it failed before reaching `end`.
   * @param {number} end file offset
   * @returns {Promise<number>} the file offset reached (`this.end`): compare it with `end`
   */
  waitUntil(end) {
    return new Promise((resolve, reject) => {
      const check = () => {
        if (this.end >= end) resolve(this.end);
        else if (this.error) reject(this.error);
        else if (this.ended) resolve(this.end);
        else return false;
        this.waiters.delete(check);
        return true;
      };
      if (!check()) this.waiters.add(check);
    });
  }

  /**
   * The received bytes [start, end) in file offsets, without copying.
   * @param {number} start
   * @param {number} end
   */
  slice(start, end) {
    if (start < this.offset || end > this.end || start > end) {
      throw new RangeError(`ArrivingBytes: bytes ${start}..${end} are not in ${this.offset}..${this.end}`);
    }
    return this.buffer.subarray(start - this.offset, end - this.offset);
  }

  /** @private */
  wake() {
    for (const check of [...this.waiters]) check();
  }
}
