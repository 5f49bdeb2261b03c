// Runs every tests/bench/*.bench.js in turn, each in its own Node process (so one benchmark's
// memory and JIT state do not colour the next), passing the command-line arguments through.
// Exits non-zero if any benchmark fails.
// viewer.bench.js (npm run bench:viewer) is picked up like the others: it builds the elements
// bundle itself and needs Chromium (tests/helpers/browser.js).

import { spawnSync } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const dir = fileURLToPath(new URL('.', import.meta.url));
const benches = readdirSync(dir)
  .filter((f) => f.endsWith('.bench.js'))
  .sort();
let failed = 0;
for (const file of benches) {
  console.log(`\n=== ${file} ===`);
  const { status } = spawnSync(process.execPath, [`${dir}${file}`, ...process.argv.slice(2)], { stdio: 'inherit' });
  if (status !== 0) {
    failed++;
    console.error(`${file} exited with ${status}`);
  }
}
process.exit(failed ? 1 : 0);
