import { WebGLRenderer } from 'three';

/**
 * One WebGLRenderer for every viewer of the page (model-viewer's habit: browsers cap live WebGL
 * contexts at ~16, so one per element does not scale). Its canvas is never in the DOM: a viewer
 * renders into the bottom-left `width × height` device pixels of it, and the result is copied with
 * `drawImage` into the viewer's own 2D canvas in the same task (the drawing buffer is still valid
 * then, so preserveDrawingBuffer is not needed).
 *
 * Context loss: three's renderer already calls preventDefault on `webglcontextlost` (which allows a
 * restore); on `webglcontextrestored` every registered client's `onContextRestored()` runs so it
 * rebuilds its GPU resources (render targets, PMREM cubes) from the CPU data it kept.
 */

/**
 * @typedef {{ onContextRestored?: () => void, onContextLost?: () => void }} SharedRendererClient
 */

/** @type {SharedRenderer | null} */
let shared = null;

export class SharedRenderer {
  constructor() {
    /** @type {HTMLCanvasElement} */
    this.canvas = document.createElement('canvas');
    this.canvas.width = 1;
    this.canvas.height = 1;
    // antialias: the direct path (viewer-core.js: three's own tone mappings) renders the scene
    // straight into this canvas, so its drawing buffer is multisampled; the HDR-pass path
    // antialiases in the viewer's MSAA HalfFloat target instead. alpha: background="none" needs
    // a transparent result.
    this.renderer = new WebGLRenderer({
      canvas: this.canvas,
      antialias: true,
      alpha: true,
      premultipliedAlpha: true,
      powerPreference: 'high-performance',
    });
    this.renderer.setPixelRatio(1);
    this.renderer.autoClear = true;
    /** @type {Set<SharedRendererClient>} */
    this.clients = new Set();
    this.contextLost = false;
    this.refs = 0;
    this.frames = 0;
    this._onLost = () => {
      this.contextLost = true;
      for (const c of [...this.clients]) c.onContextLost?.();
    };
    this._onRestored = () => {
      this.contextLost = false;
      for (const c of [...this.clients]) c.onContextRestored?.();
    };
    // Registered after three's own listeners (made in the WebGLRenderer constructor): three has
    // re-initialised its state by the time the clients rebuild.
    this.canvas.addEventListener('webglcontextlost', this._onLost);
    this.canvas.addEventListener('webglcontextrestored', this._onRestored);
  }

  /** @param {SharedRendererClient} client */
  add(client) {
    this.clients.add(client);
  }

  /** @param {SharedRendererClient} client */
  delete(client) {
    this.clients.delete(client);
  }

  /**
   * Grows the drawing buffer to hold at least `width × height` device pixels (never shrinks: the
   * largest viewer sets it), then sets the screen viewport to the bottom-left `width × height`.
   * @param {number} width device pixels
   * @param {number} height device pixels
   */
  prepare(width, height) {
    if (!(width >= 1 && height >= 1)) throw new RangeError(`SharedRenderer: bad size ${width}×${height}`);
    const w = Math.max(this.canvas.width, width);
    const h = Math.max(this.canvas.height, height);
    if (w !== this.canvas.width || h !== this.canvas.height) this.renderer.setSize(w, h, false);
    this.renderer.setScissorTest(false);
    this.renderer.setViewport(0, 0, width, height);
  }

  /**
   * Copies what the last render left in the bottom-left `width × height` pixels of the shared
   * canvas into `context`'s canvas (same task as the render). The GL origin is bottom-left, the 2D
   * canvas origin top-left: the source rectangle starts `canvas.height − height` rows down.
   * @param {CanvasRenderingContext2D} context
   * @param {number} width
   * @param {number} height
   * @param {string | null} [underColor] a CSS colour filled under the (premultiplied) result, as
   *   given (background="color" is not tone-mapped); null: the result replaces the pixels
   */
  present(context, width, height, underColor = null) {
    const target = context.canvas;
    if (target.width !== width || target.height !== height) {
      target.width = width;
      target.height = height;
    }
    context.globalCompositeOperation = 'copy';
    if (underColor) {
      context.fillStyle = underColor;
      context.fillRect(0, 0, width, height);
      context.globalCompositeOperation = 'source-over';
    }
    context.drawImage(this.canvas, 0, this.canvas.height - height, width, height, 0, 0, width, height);
    context.globalCompositeOperation = 'source-over';
    this.frames++;
  }

  dispose() {
    this.canvas.removeEventListener('webglcontextlost', this._onLost);
    this.canvas.removeEventListener('webglcontextrestored', this._onRestored);
    this.renderer.dispose();
    this.clients.clear();
  }
}

/**
 * The page's shared renderer, created on first use; each call must be matched by one
 * releaseSharedRenderer() (refcount: the last release disposes it and frees the context).
 * @returns {SharedRenderer}
 */
export function acquireSharedRenderer() {
  if (!shared) shared = new SharedRenderer();
  shared.refs++;
  return shared;
}

/** @param {SharedRenderer} renderer the object acquireSharedRenderer returned */
export function releaseSharedRenderer(renderer) {
  if (!renderer || renderer !== shared) return;
  shared.refs--;
  if (shared.refs <= 0) {
    shared.dispose();
    shared = null;
  }
}

/** The live shared renderer, or null (for tests: "two viewers share a context"). */
export function currentSharedRenderer() {
  return shared;
}
