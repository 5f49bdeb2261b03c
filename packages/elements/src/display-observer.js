/**
 * Watches what decides how (and whether) a viewer draws: its CSS size (ResizeObserver, content
 * box), the device pixel ratio (a `(resolution: Xdppx)` media query, re-armed at each change, so
 * moving the window to another screen or zooming is seen), whether it is on screen
 * (IntersectionObserver; the render scheduler also checks document.visibilityState) and
 * `prefers-reduced-motion: reduce`.
 */
export class DisplayObserver {
  /**
   * @param {HTMLElement} element
   * @param {{ onSize(cssWidth: number, cssHeight: number, dpr: number): void,
   *   onVisible(visible: boolean): void, onReducedMotion(reduce: boolean): void }} callbacks
   */
  constructor(element, callbacks) {
    this.element = element;
    this.callbacks = callbacks;
    this.width = 0;
    this.height = 0;
    this.dpr = globalThis.devicePixelRatio || 1;
    this.resize = new ResizeObserver((entries) => {
      const box = entries[entries.length - 1].contentRect;
      this.width = box.width;
      this.height = box.height;
      this._size();
    });
    this.resize.observe(element);
    this.intersection = new IntersectionObserver((entries) => {
      callbacks.onVisible(entries[entries.length - 1].isIntersecting);
    });
    this.intersection.observe(element);
    /** @type {MediaQueryList | null} */
    this.dprQuery = null;
    this._onDpr = () => {
      this.dpr = globalThis.devicePixelRatio || 1;
      this._watchDpr();
      this._size();
    };
    this._watchDpr();
    this.motion = globalThis.matchMedia?.('(prefers-reduced-motion: reduce)') ?? null;
    this._onMotion = () => callbacks.onReducedMotion(!!this.motion?.matches);
    this.motion?.addEventListener('change', this._onMotion);
    this._onMotion();
    const rect = element.getBoundingClientRect();
    this.width = rect.width;
    this.height = rect.height;
    this._size();
  }

  _watchDpr() {
    this.dprQuery?.removeEventListener('change', this._onDpr);
    this.dprQuery = globalThis.matchMedia?.(`(resolution: ${this.dpr}dppx)`) ?? null;
    this.dprQuery?.addEventListener('change', this._onDpr);
  }

  _size() {
    if (this.width > 0 && this.height > 0) this.callbacks.onSize(this.width, this.height, this.dpr);
  }

  dispose() {
    this.resize.disconnect();
    this.intersection.disconnect();
    this.dprQuery?.removeEventListener('change', this._onDpr);
    this.motion?.removeEventListener('change', this._onMotion);
  }
}
