import { describe, expect, test } from 'vitest';
import { NEUTRAL_STUDIO, irradianceFromSh9, neutralStudio, neutralStudioRadiance, referenceGgx } from '@hdre/core';

// The neutral studio's levels are integrated from its analytic radiance (GGX importance samples);
// the brute-force reference sums its level-0 cube exhaustively. Measured at the default 64 face:
// rms 1.4 % / 0.5 % / 0.5 %, max 9.5 % / 3.6 % / 2.4 % for levels 1–3.
describe('neutral studio', () => {
  const studio = neutralStudio();

  test('HDRE v4 default levels: 64 … 8 on the default roughness curve, finite and in range', () => {
    expect(studio.levels.map((l) => l.size)).toEqual([64, 32, 16, 8]);
    expect(studio.roughness[0]).toBe(0);
    expect(studio.roughness.at(-1)).toBe(1);
    const { a, b } = NEUTRAL_STUDIO.wall;
    const peak = a + b + NEUTRAL_STUDIO.softboxes.reduce((t, s) => t + s.radiance, 0);
    let bad = 0;
    for (const level of studio.levels) {
      for (const face of level.faces) {
        for (let i = 0; i < face.length; i += 4) {
          const inRange = Number.isFinite(face[i]) && face[i] >= a - b - 1e-9 && face[i] <= peak;
          // achromatic, opaque
          if (!inRange || face[i + 1] !== face[i] || face[i + 2] !== face[i] || face[i + 3] !== 1) bad++;
        }
      }
    }
    expect(bad).toBe(0);
    // Brighter overhead than underfoot; the key softbox is the brightest direction.
    expect(neutralStudioRadiance(0, 1, 0)).toBeGreaterThan(neutralStudioRadiance(0, -1, 0));
    const key = NEUTRAL_STUDIO.softboxes[0].direction;
    expect(neutralStudioRadiance(key[0], key[1], key[2])).toBeGreaterThan(6);
  });

  test('every rough level within 2.5 % rms and 15 % max of the brute-force GGX reference', () => {
    const ref = referenceGgx(studio.levels[0], { roughness: studio.roughness });
    for (let k = 1; k < studio.levels.length; k++) {
      let se = 0;
      let sr = 0;
      let max = 0;
      for (let f = 0; f < 6; f++) {
        const got = studio.levels[k].faces[f];
        const want = ref.levels[k].faces[f];
        for (let i = 0; i < got.length; i += 4) {
          se += (got[i] - want[i]) ** 2;
          sr += want[i] ** 2;
          max = Math.max(max, Math.abs(got[i] - want[i]) / want[i]);
        }
      }
      expect(Math.sqrt(se / sr), `level ${k} rms`).toBeLessThan(0.025);
      expect(max, `level ${k} max`).toBeLessThan(0.15);
    }
  }, 30_000);

  test('its SH gives positive irradiance in every direction', () => {
    for (const [x, y, z] of [
      [0, 1, 0],
      [0, -1, 0],
      [1, 0, 0],
      [-1, 0, 0],
      [0, 0, 1],
      [0, 0, -1],
    ]) {
      const e = irradianceFromSh9(studio.sh, x, y, z);
      expect(e[0]).toBeGreaterThan(0);
    }
  });
});
