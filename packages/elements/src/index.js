import { HdreViewer } from './hdre-viewer.js';

export { HdreViewer, TONE_MAPPINGS, HDRE_VIEWER_DEFAULTS } from './hdre-viewer.js';
export { needsForBackground, BACKGROUNDS } from './environment-needs.js';

/** Defines the elements once (a page may load the bundle twice). */
if (typeof customElements !== 'undefined' && !customElements.get('hdre-viewer')) {
  customElements.define('hdre-viewer', HdreViewer);
}
