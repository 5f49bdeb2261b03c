// Global setup of the browser tests: builds the CDN bundle of @hdre/elements once
// (scripts/build-elements.js, about a second) so every browser test can load
// /packages/elements/dist/hdre-elements.js exactly as a page on a CDN would.
//
// A failed build does not stop the other browser tests: the old bundle is removed (a stale one is
// never tested), the one-line reason is printed and handed to tests as inject('elementsBuildError'),
// and the tests that need the bundle fail with it.

import { rmSync } from 'node:fs';
import { buildElements, ELEMENTS_BUNDLE } from '../../scripts/build-elements.js';

/** @param {{provide: (key: string, value: unknown) => void}} project */
export default async function setup(project) {
  rmSync(ELEMENTS_BUNDLE, { force: true });
  rmSync(`${ELEMENTS_BUNDLE}.LEGAL.txt`, { force: true });
  let error = '';
  try {
    await buildElements();
  } catch (e) {
    error = e.message;
    console.error(`[browser global setup] ${error}`);
  }
  project.provide('elementsBuildError', error);
}
