import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

/** The `hdre` command's entry point, absolute. */
export const HDRE_BIN = fileURLToPath(new URL('../../packages/cli/bin/hdre.js', import.meta.url));

/**
 * Runs `node hdre.js ...args` in `cwd` (so messages name files as given), asynchronously so
 * concurrent cases are not blocked; stdin closed, stdout and stderr collected.
 * @param {string} cwd @param {string[]} args
 * @returns {Promise<{status: number | null, stdout: string, stderr: string}>}
 */
export function runHdre(cwd, args) {
  return new Promise((done, fail) => {
    const child = spawn(process.execPath, [HDRE_BIN, ...args], { cwd, stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    child.stdout.on('data', (d) => (stdout += d));
    child.stderr.on('data', (d) => (stderr += d));
    child.on('error', fail);
    child.on('close', (status) => done({ status, stdout, stderr }));
  });
}
