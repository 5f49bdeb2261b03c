import { createCubeMap, faceToDirection, irradianceFromSh9 } from '@hdre/core';

/**
 * The diffuse slot of a PMREM filled from nine radiance SH: E(n)/π at every texel centre of a
 * `size` cube, RGBA (alpha 1), GL faces, row 0 at t = 0 (core cube-face.js).
 *
 * three r187 reads diffuse irradiance as π·textureLod(envMap, n, maxLod)
 * (envmap_physical_pars_fragment getIBLIrradiance), so the lod must hold E(n)/π, with
 * E(n) = Σ Â_l c_k Y_k(n) (core sh9-irradiance.js irradianceFromSh9; Ramamoorthi & Hanrahan 2001
 * eq. 8) for `sh` in the HDRE v4 convention (radiance SH, HDRE world = three world, +Y up).
 * Negative values (SH ringing around a strong light that the bake did not window) are clamped to 0:
 * a light cannot take energy away.
 *
 * @param {ArrayLike<ArrayLike<number>>} sh nine [r, g, b] radiance triples
 * @param {number} size face edge, texels (1..256)
 * @returns {import('@hdre/core').CubeMap} 4 channels, linear radiance (E/π)
 */
export function shDiffuseFaces(sh, size) {
  if (!Number.isInteger(size) || size < 1 || size > 256) {
    throw new RangeError(`shDiffuseFaces: size must be an integer in 1..256, got ${size}`);
  }
  const cube = createCubeMap(size, 4);
  const d = [0, 0, 0];
  for (let f = 0; f < 6; f++) {
    const face = cube.faces[f];
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        faceToDirection(f, (i + 0.5) / size, (j + 0.5) / size, d);
        const e = irradianceFromSh9(sh, d[0], d[1], d[2]);
        const p = 4 * (j * size + i);
        face[p] = Math.max(0, e[0]) / Math.PI;
        face[p + 1] = Math.max(0, e[1]) / Math.PI;
        face[p + 2] = Math.max(0, e[2]) / Math.PI;
        face[p + 3] = 1;
      }
    }
  }
  return cube;
}
