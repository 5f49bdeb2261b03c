// Builds the CDN bundle of @hdre/elements: packages/elements/src/index.js → one self-contained ES
// module, packages/elements/dist/hdre-elements.js, with lit and three inside. One
// `<script type="module" src=".../hdre-elements.js">` defines every element.
//
// Licences of the bundled code (three, lit, fflate, …) travel beside it: esbuild's
// `legalComments: 'linked'` writes them to hdre-elements.js.LEGAL.txt and links it from the bundle.
//
// Usage: node scripts/build-elements.js [--quiet]
// Exit codes: 0 built; 1 the entry is missing or esbuild failed (one line on stderr).

import { existsSync, readFileSync, statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import { build } from 'esbuild';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
export const ELEMENTS_ENTRY = `${ROOT}packages/elements/src/index.js`;
export const ELEMENTS_BUNDLE = `${ROOT}packages/elements/dist/hdre-elements.js`;

/**
 * Bundles the elements. Throws an Error with a one-line message when the entry is missing or
 * esbuild reports errors.
 * @param {{quiet?: boolean}} [options]
 * @returns {Promise<{path: string, bytes: number, gzipBytes: number, ms: number}>}
 */
export async function buildElements(options = {}) {
  if (!existsSync(ELEMENTS_ENTRY)) {
    throw new Error(`build-elements: entry ${ELEMENTS_ENTRY.slice(ROOT.length)} is missing`);
  }
  const started = performance.now();
  try {
    await build({
      entryPoints: [ELEMENTS_ENTRY],
      outfile: ELEMENTS_BUNDLE,
      bundle: true,
      format: 'esm',
      platform: 'browser',
      target: 'es2022',
      minify: true,
      sourcemap: false,
      legalComments: 'linked',
      logLevel: 'silent',
      // Lit checks this to drop its dev-mode warnings; three reads nothing else from process.
      define: { 'process.env.NODE_ENV': '"production"' },
      conditions: ['production'],
    });
  } catch (error) {
    const first = error?.errors?.[0];
    const where = first?.location ? ` (${first.location.file}:${first.location.line})` : '';
    throw new Error(`build-elements: esbuild failed: ${first?.text ?? String(error.message).split('\n')[0]}${where}`, {
      cause: error,
    });
  }
  const ms = performance.now() - started;
  const bytes = statSync(ELEMENTS_BUNDLE).size;
  const gzipBytes = gzipSync(readFileSync(ELEMENTS_BUNDLE), { level: 9 }).length;
  if (!options.quiet) {
    const kb = (n) => `${(n / 1024).toFixed(1)} KiB`;
    console.log(
      `build-elements: ${ELEMENTS_BUNDLE.slice(ROOT.length)} ${kb(bytes)} (gzip ${kb(gzipBytes)}) in ${ms.toFixed(0)} ms`,
    );
  }
  return { path: ELEMENTS_BUNDLE, bytes, gzipBytes, ms };
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  buildElements({ quiet: process.argv.includes('--quiet') }).catch((error) => {
    console.error(error.message);
    process.exit(1);
  });
}
