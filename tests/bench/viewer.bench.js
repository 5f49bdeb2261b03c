// npm run bench:viewer — <hdre-viewer> against the page a user would write with three.js alone.
//
// Same environment everywhere: the CC0 "sky" HDRI of @pmndrs/assets upsampled ×2 to 1024×512
// (tests/helpers/viewer-fixtures.js, bench set), as (a) its 256-face HDRE v4 bake, (b) its legacy
// HDRE 3.0 bake, (c) the .hdr, (d) UltraHDR .jpg (when core has an UltraHDR encoder). Same page
// design: 640×480 CSS px at DPR 1, the viewer's default scene of spheres and its orbit framing,
// neutral tone mapping, no background (rows marked "skybox" show one), headless Chromium on the
// machine's WebGL (SwiftShader here: the renderer string is printed).
//
// RUNS rounds of every case, each in a fresh page (median reported); one warm-up of each page first.
//   first lit  ms from setting src (element; its unlit scene drawn once before, as the three page
//              does) / calling the loader (three) to the first frame that shows lit spheres
//              (pages/viewer-timing.js: > 2 % of an 80×60 probe above 24/255, probed in the task
//              that drew the frame; capped by the element's `load`, which follows a frame drawn
//              with the environment)
//   bytes      arrived: response bodies of src ended before first lit (Resource Timing), or the
//              element's last `progress` bytesLoaded if larger; requested: Range lengths asked
//              for by then (three: the whole .hdr/.jpg body)
//   complete   the element's `load` (environment the scene needs complete, a frame drawn with it);
//              for three, the same frame as first lit
//   prefilter  environmentInfo.prefilterMs (element); PMREMGenerator.fromEquirectangular + gl.finish
//   frame work median time of one frame drawn by hand with the GPU waited for (a 1-pixel read;
//              with several viewers, the copy to the element's 2D canvas too), pooled over every
//              round: all cases of a round stay loaded in their pages and are measured in turn,
//              FRAME_BLOCKS blocks of BLOCK_FRAMES frames each, so the machine's drift hits all
//              cases alike (measured: one page's median moves by ±15 % from minute to minute)
//   ground     (a)'s baked ground shadow against the same frame with it drawn live, and one bake's time
//   frame interval  median interval of 60 animation frames while auto-rotating (ms; quantised to
//              the compositor's ≈16.7 ms ticks)
// The machine's load average is printed: other work on the 2 cores moves every number.
// Usage: node tests/bench/viewer.bench.js [--runs N] [--cases a,c,...] [--json]

import { mkdirSync } from 'node:fs';
import { loadavg } from 'node:os';
import { openBrowser } from '../helpers/browser.js';
import { ensureViewerFixtures } from '../helpers/viewer-fixtures.js';
import { buildElements } from '../../scripts/build-elements.js';

const args = process.argv.slice(2);
const RUNS =
  Number(args[args.indexOf('--runs') + 1]) > 0 && args.includes('--runs')
    ? Number(args[args.indexOf('--runs') + 1])
    : 3;
const JSON_OUT = args.includes('--json');
/** --cases a,c: only those cases (keys below; the targets need a and c). */
const ONLY = args.includes('--cases') ? new Set(String(args[args.indexOf('--cases') + 1]).split(',')) : null;
/** Frames of the compositor-interval measure (auto-rotate). */
const FRAMES = 60;
/** Frame work: blocks per round × frames per block, each case's page in turn. */
const FRAME_BLOCKS = 6;
const BLOCK_FRAMES = 10;
/** Per-case limit: SwiftShader's prefilter of a 1k panorama takes seconds; a hung case fails. */
const CASE_TIMEOUT_MS = 120_000;
/** Targets of issue 5. */
const FIRST_LIT_RATIO = 0.25;
const FIRST_LIT_BYTES = 64 * 1024;
const COMPLETE_RATIO = 0.5;
/**
 * Noise allowance of the steady-frame comparison: 10 % of (c)'s median plus 1 ms. The comparison
 * is on frame work — one frame drawn with the GPU waited for, median over FRAMES frames — since
 * the frame interval (also printed) is quantised to the compositor's ≈16.7 ms ticks: one tick more
 * or less is noise of ±8 ms that a real difference cannot be told from. Frame work on SwiftShader
 * varies by about ±10 % between runs of the same case here.
 */
const FRAME_NOISE = { relative: 0.1, ms: 1 };

/**
 * The throttled rows: Chrome DevTools network emulation at 2 Mbit/s down, 40 ms latency (a slow
 * mobile link: 64 KB take ≈ 0.3 s). On localhost, and on fast links, every requested byte arrives
 * long before SwiftShader has drawn a frame, so "bytes before first lit" there counts the loader's
 * request plan, not what the first frame waited for; on this link it does, and the 64 KB target
 * is read from the throttled (a).
 */
const NETWORK = Object.freeze({ name: '2 Mbit/s, 40 ms', latencyMs: 40, bytesPerSecond: 2e6 / 8 });

const ELEMENT_PAGE = '/tests/bench/pages/viewer-element.html';
const THREE_PAGE = '/tests/bench/pages/viewer-three.html';

async function main() {
  const log = (line) => (JSON_OUT ? process.stderr.write(`${line}\n`) : console.log(line));
  const built = await buildElements({ quiet: true });
  log(`bundle: ${(built.bytes / 1024).toFixed(0)} KiB (gzip ${(built.gzipBytes / 1024).toFixed(0)} KiB)`);
  const startLoad = loadavg()[0].toFixed(1);
  const t0 = performance.now();
  const fx = await ensureViewerFixtures({ bench: true });
  log(`fixtures ready in ${((performance.now() - t0) / 1000).toFixed(1)} s (${fx.dir})`);
  mkdirSync('/tmp/shots/viewer-bench', { recursive: true });

  const f = fx.files;
  const cases = [
    { key: 'a', label: '(a) HDRE v4 256, <hdre-viewer>', page: ELEMENT_PAGE, src: f['bench.hdre'], background: 'none' },
    {
      key: 'a-markup',
      label: '(a) HDRE v4 256, src in the markup (t0 = insertion, nothing compiled before)',
      page: ELEMENT_PAGE,
      src: f['bench.hdre'],
      background: 'none',
      srcInMarkup: true,
    },
    { key: 'a-sky', label: '(a) HDRE v4 256, skybox', page: ELEMENT_PAGE, src: f['bench.hdre'], background: 'skybox' },
    {
      key: 'a-noshadow',
      label: '(a) HDRE v4 256, shadow-intensity="0" (sun light, no shadows)',
      page: ELEMENT_PAGE,
      src: f['bench.hdre'],
      background: 'none',
      attributes: { 'shadow-intensity': '0' },
    },
    {
      key: 'a-live',
      label: '(a) HDRE v4 256, ground shadow drawn live (ShadowMaterial each frame, not baked)',
      page: ELEMENT_PAGE,
      src: f['bench.hdre'],
      background: 'none',
      liveGroundShadow: true,
    },
    {
      key: 'a-kept',
      label: '(a) HDRE v4 256, sun kept in the levels (no light)',
      page: ELEMENT_PAGE,
      src: f['bench-sun-kept.hdre'],
      background: 'none',
    },
    {
      key: 'b',
      label: '(b) legacy HDRE 256, <hdre-viewer>',
      page: ELEMENT_PAGE,
      src: f['bench-legacy.hdre'],
      background: 'none',
    },
    {
      key: 'c',
      label: '(c) .hdr 1k + PMREMGenerator, three.js',
      page: THREE_PAGE,
      src: f['bench.hdr'],
      kind: 'hdr',
      background: 'none',
    },
    {
      key: 'c-el',
      label: '(c) .hdr 1k, <hdre-viewer> runtime-pmrem',
      page: ELEMENT_PAGE,
      src: f['bench.hdr'],
      background: 'none',
    },
    {
      key: 'd',
      label: '(d) UltraHDR 1k + PMREMGenerator, three.js',
      page: THREE_PAGE,
      src: f['bench.jpg'],
      kind: 'ultrahdr',
      background: 'none',
    },
    {
      key: 'd-el',
      label: '(d) UltraHDR 1k, <hdre-viewer> runtime-pmrem',
      page: ELEMENT_PAGE,
      src: f['bench.jpg'],
      background: 'none',
    },
    {
      key: 'a-net',
      label: `(a) HDRE v4 256, <hdre-viewer>, ${NETWORK.name}`,
      page: ELEMENT_PAGE,
      src: f['bench.hdre'],
      background: 'none',
      network: NETWORK,
    },
    {
      key: 'c-net',
      label: `(c) .hdr 1k + PMREMGenerator, three.js, ${NETWORK.name}`,
      page: THREE_PAGE,
      src: f['bench.hdr'],
      kind: 'hdr',
      background: 'none',
      network: NETWORK,
    },
  ];

  if (ONLY) cases.splice(0, cases.length, ...cases.filter((c) => ONLY.has(c.key)));
  const session = await openBrowser();
  /** @type {Record<string, any>} */
  const results = {};
  /** @type {{mean: number, p99: number, max: number, bakeMs: number} | null} (a)'s baked vs live ground */
  let groundCheck = null;
  try {
    for (const page of [ELEMENT_PAGE, THREE_PAGE]) {
      const c = cases.find((x) => x.page === page && x.src);
      if (!c) continue;
      await runCase(session, c)
        .then((open) => open.page.close())
        .catch((e) => log(`warm-up of ${page} failed: ${e.message}`));
    }
    // Rounds: every case once per round, so a change in the machine's load (other work on the
    // cores) shifts every case alike instead of one case's runs.
    /** @type {Record<string, any[]>} */
    const runs = Object.fromEntries(cases.map((c) => [c.key, []]));
    /** @type {Record<string, number[]>} frame-work samples of every round, pooled */
    const frameWork = Object.fromEntries(cases.map((c) => [c.key, []]));
    const failed = new Map();
    for (let r = 0; r < RUNS; r++) {
      /** @type {{c: any, page: import('playwright-core').Page, errors: string[]}[]} */
      const open = [];
      try {
        for (const c of cases) {
          if (!c.src || failed.has(c.key)) continue;
          try {
            const done = await runCase(session, c, r === 0 ? c.key : null);
            runs[c.key].push(done.result);
            open.push({ c, page: done.page, errors: done.errors });
          } catch (e) {
            failed.set(c.key, e.message.split('\n')[0]);
            log(`${c.label}: FAILED ${failed.get(c.key)}`);
          }
        }
        // Frame work, interleaved: FRAME_BLOCKS blocks of BLOCK_FRAMES frames, every loaded case
        // in turn, so that the machine's speed drifting over seconds (SwiftShader's threads
        // share 2 cores with the compositor) moves every case alike.
        for (let b = 0; b < FRAME_BLOCKS; b++) {
          for (const o of open) {
            if (failed.has(o.c.key)) continue;
            try {
              frameWork[o.c.key].push(...(await o.page.evaluate((n) => window.frameWork(n), BLOCK_FRAMES)));
            } catch (e) {
              failed.set(o.c.key, `frame work: ${e.message.split('\n')[0]}`);
              log(`${o.c.label}: FAILED ${failed.get(o.c.key)}`);
            }
          }
        }
        const a = open.find((o) => o.c.key === 'a');
        if (r === 0 && a) groundCheck = await a.page.evaluate(() => window.groundShadowCheck());
        for (const o of open) {
          if (o.errors.length) {
            failed.set(o.c.key, `page errors: ${o.errors.join('; ')}`);
            log(`${o.c.label}: FAILED ${failed.get(o.c.key)}`);
          }
        }
      } finally {
        for (const o of open) await o.page.close();
      }
      log(`round ${r + 1}/${RUNS} done`);
    }
    for (const c of cases) {
      if (!c.src) {
        results[c.key] = { label: c.label, skipped: fx.ultraHdr ?? 'fixture missing' };
        continue;
      }
      if (failed.has(c.key)) {
        results[c.key] = { label: c.label, failed: failed.get(c.key) };
        continue;
      }
      const med = (k) => median(runs[c.key].map((x) => x[k]));
      results[c.key] = {
        label: c.label,
        runs: runs[c.key].length,
        firstLitMs: med('firstLitMs'),
        bytesFirstLit: med('bytesFirstLit'),
        completeMs: med('completeMs'),
        bytesComplete: med('bytesComplete'),
        requestedFirstLit: med('requestedFirstLit'),
        frameMs: med('frameMs'),
        frameWorkMs: median(frameWork[c.key]),
        prefilterMs: med('prefilterMs'),
        path: [runs[c.key][0].path, runs[c.key][0].presentation].filter(Boolean).join(', '),
        renderer: runs[c.key][0].renderer,
        firstLitRunsMs: runs[c.key].map((x) => Math.round(x.firstLitMs)),
      };
    }
  } finally {
    await session.close();
  }

  const renderer = Object.values(results).find((r) => r.renderer)?.renderer ?? 'unknown';
  const targets = checkTargets(results);
  if (JSON_OUT) {
    console.log(
      JSON.stringify(
        {
          renderer,
          runs: RUNS,
          loadAverage: { start: Number(startLoad), end: loadavg()[0] },
          results,
          groundCheck,
          targets,
        },
        null,
        2,
      ),
    );
  } else {
    console.log(
      `\n<hdre-viewer> bench — WebGL renderer: ${renderer}${/swiftshader/i.test(renderer) ? ' (software WebGL: SwiftShader)' : ''}`,
    );
    console.log(
      `640×480 CSS px, DPR 1, median of ${RUNS} rounds (a fresh page per case and round); load average at start ${startLoad}, at end ${loadavg()[0].toFixed(1)}\n`,
    );
    console.log(
      '| case | path | first lit | bytes arrived before | bytes requested before | complete | bytes at complete | prefilter | frame work | frame interval |',
    );
    console.log('| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |');
    for (const r of Object.values(results)) {
      if (r.skipped || r.failed) {
        console.log(`| ${r.label} | ${r.skipped ? `skipped: ${r.skipped}` : `FAILED: ${r.failed}`} | | | | | | | | |`);
        continue;
      }
      console.log(
        `| ${r.label} | ${r.path} | ${fmtMs(r.firstLitMs)} | ${fmtBytes(r.bytesFirstLit)} | ${fmtBytes(r.requestedFirstLit)} | ${fmtMs(r.completeMs)} | ${fmtBytes(r.bytesComplete)} | ${fmtMs(r.prefilterMs)} | ${fmtMs(r.frameWorkMs)} | ${fmtMs(r.frameMs)} |`,
      );
    }
    if (groundCheck) {
      const g = groundCheck;
      console.log(
        `\nGround shadow of (a), baked against drawn live (three's ShadowMaterial, the reference): one bake ${fmtMs(g.bakeMs)} (when the sun, rotation or content change); frame differences in display codes (max over RGB): mean ${g.mean.toFixed(3)}, p99 ${g.p99}, max ${g.max}. Frame work, baked ${fmtMs(results.a?.frameWorkMs)} vs live ${fmtMs(results['a-live']?.frameWorkMs)}.`,
      );
    }
    console.log('\nTargets (issue 5):');
    for (const t of targets) console.log(`- ${t.verdict} ${t.line}`);
  }
}

/**
 * One fresh page, one run of case `c` up to its frame work (left to the caller: the page stays
 * open, with window.frameWork); `shot` names a screenshot of the final frame.
 * @returns {Promise<{result: any, page: import('playwright-core').Page, errors: string[]}>}
 */
async function runCase(session, c, shot = null) {
  const page = await session.browser.newPage({ viewport: { width: 700, height: 520 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  try {
    if (c.network) {
      const cdp = await page.context().newCDPSession(page);
      await cdp.send('Network.enable');
      await cdp.send('Network.emulateNetworkConditions', {
        offline: false,
        latency: c.network.latencyMs,
        downloadThroughput: c.network.bytesPerSecond,
        uploadThroughput: c.network.bytesPerSecond,
      });
    }
    await page.goto(new URL(c.page, session.server.url).href);
    await page.waitForFunction(
      (p) => (p.includes('three') ? window.peerReady === true : typeof window.runCase === 'function'),
      c.page,
      { timeout: 30_000 },
    );
    const result = await withTimeout(
      page.evaluate((spec) => window.runCase(spec), {
        src: c.src,
        kind: c.kind,
        background: c.background,
        attributes: c.attributes ?? {},
        liveGroundShadow: c.liveGroundShadow ?? false,
        srcInMarkup: c.srcInMarkup ?? false,
        frames: FRAMES,
      }),
      CASE_TIMEOUT_MS,
      `${c.label} took over ${CASE_TIMEOUT_MS / 1000} s`,
    );
    if (shot) await page.screenshot({ path: `/tmp/shots/viewer-bench/${shot}.png` });
    if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
    return { result, page, errors };
  } catch (e) {
    await page.close();
    throw e;
  }
}

/** The issue's targets as MEETS / MISSES lines with the numbers. */
function checkTargets(r) {
  const a = r.a;
  const c = r.c;
  const ok = (x) => x && !x.skipped && !x.failed;
  if (!ok(a) || !ok(c)) return [{ verdict: 'UNKNOWN', line: 'cases (a) and (c) are needed for the targets' }];
  const verdict = (pass) => (pass ? 'MEETS ' : 'MISSES');
  const frameLimit = c.frameWorkMs * (1 + FRAME_NOISE.relative) + FRAME_NOISE.ms;
  return [
    {
      verdict: verdict(a.firstLitMs <= FIRST_LIT_RATIO * c.firstLitMs),
      line: `(a) first lit ${fmtMs(a.firstLitMs)} ≤ ${FIRST_LIT_RATIO} × (c) ${fmtMs(c.firstLitMs)} = ${fmtMs(FIRST_LIT_RATIO * c.firstLitMs)} (ratio ${(a.firstLitMs / c.firstLitMs).toFixed(3)})`,
    },
    ok(r['a-net'])
      ? {
          verdict: verdict(r['a-net'].bytesFirstLit <= FIRST_LIT_BYTES),
          line: `(a) bytes arrived before first lit at ${NETWORK.name} ${fmtBytes(r['a-net'].bytesFirstLit)} ≤ 64 KB (${FIRST_LIT_BYTES} B); on localhost ${fmtBytes(a.bytesFirstLit)} arrived, ${fmtBytes(a.requestedFirstLit)} requested`,
        }
      : {
          verdict: 'UNKNOWN',
          line: `(a) bytes before first lit: the throttled row failed (localhost: ${fmtBytes(a.bytesFirstLit)})`,
        },
    {
      verdict: verdict(a.completeMs <= COMPLETE_RATIO * c.completeMs),
      line: `(a) complete ${fmtMs(a.completeMs)} ≤ ${COMPLETE_RATIO} × (c) ${fmtMs(c.completeMs)} = ${fmtMs(COMPLETE_RATIO * c.completeMs)} (ratio ${(a.completeMs / c.completeMs).toFixed(3)})`,
    },
    {
      verdict: verdict(a.frameWorkMs <= frameLimit),
      line: `(a) steady frame work ${fmtMs(a.frameWorkMs)} ≤ (c) ${fmtMs(c.frameWorkMs)} × ${1 + FRAME_NOISE.relative} + ${FRAME_NOISE.ms} ms noise = ${fmtMs(frameLimit)} — (a) draws more than (c): its extracted sun is a directional light with shadows (compositor frame interval: (a) ${fmtMs(a.frameMs)}, (c) ${fmtMs(c.frameMs)})`,
    },
    ok(r['a-markup'])
      ? {
          verdict: verdict(
            r['a-markup'].firstLitMs <= FIRST_LIT_RATIO * c.firstLitMs &&
              r['a-markup'].completeMs <= COMPLETE_RATIO * c.completeMs,
          ),
          line: `(a) with src in the markup: first lit ${fmtMs(r['a-markup'].firstLitMs)} ≤ ${fmtMs(FIRST_LIT_RATIO * c.firstLitMs)} (ratio ${(r['a-markup'].firstLitMs / c.firstLitMs).toFixed(3)}); complete ${fmtMs(r['a-markup'].completeMs)} ≤ ${fmtMs(COMPLETE_RATIO * c.completeMs)}`,
        }
      : { verdict: 'UNKNOWN', line: '(a) with src in the markup: the row failed' },
    ...[
      ['a-noshadow', 'with shadow-intensity="0" (the sun still a light, no shadow map or ground)'],
      ['a-kept', 'with the sun kept in the levels (lit like (c): IBL only)'],
    ].map(([key, what]) =>
      ok(r[key])
        ? {
            verdict: verdict(r[key].frameWorkMs <= frameLimit),
            line: `(a) ${what} steady frame work ${fmtMs(r[key].frameWorkMs)} ≤ ${fmtMs(frameLimit)} (interval ${fmtMs(r[key].frameMs)})`,
          }
        : { verdict: 'UNKNOWN', line: `(a) ${what}: the row failed` },
    ),
  ];
}

function median(values) {
  const v = values.filter((x) => Number.isFinite(x)).sort((p, q) => p - q);
  if (!v.length) return NaN;
  return v.length % 2 ? v[v.length >> 1] : (v[v.length / 2 - 1] + v[v.length / 2]) / 2;
}

function withTimeout(promise, ms, message) {
  let timer;
  return Promise.race([
    promise.finally(() => clearTimeout(timer)),
    new Promise((_, reject) => (timer = setTimeout(() => reject(new Error(message)), ms))),
  ]);
}

const fmtMs = (ms) => (Number.isFinite(ms) ? `${ms < 100 ? ms.toFixed(1) : ms.toFixed(0)} ms` : '—');
const fmtBytes = (b) =>
  Number.isFinite(b) ? (b < 1024 * 1024 ? `${(b / 1024).toFixed(1)} KB` : `${(b / 1048576).toFixed(2)} MB`) : '—';

main().catch((e) => {
  console.error(`viewer bench: ${e.message}`);
  process.exit(1);
});
