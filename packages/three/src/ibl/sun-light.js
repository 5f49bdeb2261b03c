/**
 * An extracted sun (HDRE v4 manifest `sun`, core extract-sun.js) as three.js directional-light
 * parameters (pure: plain numbers out, no three.js objects).
 *
 * Irradiance at normal incidence from a uniform disc of radiance L and angular radius ρ:
 *     E⊥ = L · π sin²ρ                 (core extract-sun.js `irradiance`, sunDiscIrradiance)
 * three r187 directional lights deliver irradiance = colour × intensity with no π factor:
 * WebGLLights.js sets the uniform `color = light.color × light.intensity`, lights_pars_begin
 * getDirectionalLightInfo passes it on as `directLight.color`, and RE_Direct_Physical
 * (lights_physical_pars_fragment) computes `irradiance = dotNL × directLight.color` and
 * BRDF_Lambert = diffuse/π. So intensity = max channel of E⊥ and colour = E⊥ / intensity (linear,
 * max channel 1), in the units of the file's radiance × sr.
 *
 * Directions: HDRE world = three world (right-handed, +Y up), pointing from the scene towards the
 * sun. `rotationY` (radians) is the environment's rotation about +Y as three applies it for
 * scene.environmentRotation.y / backgroundRotation.y (WebGLMaterials: envMapRotation = R_y(θ)ᵀ is
 * applied to world directions before sampling), so an environment direction e appears at world
 * direction R_y(θ)·e; the sun is rotated the same way.
 */

/**
 * @param {{direction: ArrayLike<number>, angularRadius: number, radiance: ArrayLike<number>}} sun
 * @param {{rotationY?: number}} [options] rotationY radians, default 0
 * @returns {{direction: number[], color: number[], intensity: number}}
 */
export function sunLight(sun, options = {}) {
  const { rotationY = 0 } = options;
  if (!sun || typeof sun !== 'object') throw new TypeError('sunLight: sun must be an object');
  const d = sun.direction;
  if (!d || d.length !== 3 || !Array.from(d).every(Number.isFinite)) {
    throw new RangeError('sunLight: sun.direction must be three finite numbers');
  }
  const length = Math.hypot(d[0], d[1], d[2]);
  if (!(length > 0)) throw new RangeError('sunLight: sun.direction must be non-zero');
  const rho = sun.angularRadius;
  if (!(rho >= 0 && rho <= Math.PI / 2)) {
    throw new RangeError(`sunLight: sun.angularRadius must be in [0, π/2] radians, got ${rho}`);
  }
  const L = sun.radiance;
  if (!L || L.length !== 3 || !Array.from(L).every((v) => Number.isFinite(v) && v >= 0)) {
    throw new RangeError('sunLight: sun.radiance must be three finite non-negative numbers');
  }
  if (!Number.isFinite(rotationY)) throw new RangeError(`sunLight: rotationY must be finite, got ${rotationY}`);

  const x = d[0] / length;
  const y = d[1] / length;
  const z = d[2] / length;
  // three's Matrix4.makeRotationY: x' = c·x + s·z, z' = −s·x + c·z.
  const c = Math.cos(rotationY);
  const s = Math.sin(rotationY);
  const direction = [c * x + s * z, y, -s * x + c * z];

  const solid = Math.PI * Math.sin(rho) ** 2;
  const irradiance = [L[0] * solid, L[1] * solid, L[2] * solid];
  const intensity = Math.max(irradiance[0], irradiance[1], irradiance[2]);
  const color = intensity > 0 ? irradiance.map((e) => e / intensity) : [1, 1, 1];
  return { direction, color, intensity };
}
