import { DirectionalLight, Vector3 } from 'three';

/**
 * The directional light of an extracted sun, with shadows. Input: what @hdre/three's ibl
 * `sunLight(sun)` returns: `direction` (unit, HDRE/three world, towards the sun, before
 * `rotation`), `color` (linear RGB ≤ 1) and `intensity` (irradiance at normal incidence, in the
 * environment's radiance units × sr: three's physically based DirectionalLight takes irradiance,
 * and its Lambert BRDF divides by π like the IBL diffuse term, so the two agree).
 *
 * The environment is rotated by R_y(rotation) in world (three's scene.environmentRotation: the
 * lookup uses Rᵀ·direction), so the sun's world direction is R_y(rotation)·direction.
 * Shadows: three r187 dropped PCFSoftShadowMap; PCFShadowMap with shadow.radius gives the soft
 * edge. The orthographic shadow camera is fitted to the scene's bounding sphere.
 */
export const SUN_SHADOW_DEFAULTS = Object.freeze({
  mapSize: 1024,
  radius: 4,
  blurSamples: 16,
  normalBias: 0.02,
  bias: -0.0005,
});

/**
 * R_y(θ)·d, three's rotation about +Y (x' = x cosθ + z sinθ, z' = −x sinθ + z cosθ).
 * @param {ArrayLike<number>} d @param {number} radians @returns {[number, number, number]}
 */
export function rotateY(d, radians) {
  const c = Math.cos(radians);
  const s = Math.sin(radians);
  return [d[0] * c + d[2] * s, d[1], -d[0] * s + d[2] * c];
}

export class SunRig {
  constructor() {
    this.light = new DirectionalLight(0xffffff, 0);
    this.light.name = 'hdre sun';
    this.light.visible = false;
    this.light.castShadow = true;
    const shadow = this.light.shadow;
    shadow.mapSize.set(SUN_SHADOW_DEFAULTS.mapSize, SUN_SHADOW_DEFAULTS.mapSize);
    shadow.radius = SUN_SHADOW_DEFAULTS.radius;
    shadow.blurSamples = SUN_SHADOW_DEFAULTS.blurSamples;
    shadow.normalBias = SUN_SHADOW_DEFAULTS.normalBias;
    shadow.bias = SUN_SHADOW_DEFAULTS.bias;
    // Every layer: three's shadow pass uses the rendering camera's layers unless the shadow
    // camera has some beyond layer 0, and the ground's bake camera sees only its own layer
    // (ground-shadow.js); the casters are on layer 0.
    shadow.camera.layers.enableAll();
    // The shadow map depends on the sun and the content, not on the camera: redrawn only when
    // those change (_place sets needsUpdate), not at every orbit or auto-rotate frame.
    shadow.autoUpdate = false;
    /** @type {{direction: ArrayLike<number>, color: ArrayLike<number>, intensity: number} | null} */
    this.sun = null;
    this.rotation = 0;
    this.center = new Vector3();
    this.radius = 1;
  }

  /**
   * @param {{direction: ArrayLike<number>, color: ArrayLike<number>, intensity: number} | null} sun
   */
  setSun(sun) {
    this.sun = sun && sun.intensity > 0 ? sun : null;
    this.light.visible = this.sun !== null;
    if (this.sun) {
      this.light.color.setRGB(this.sun.color[0], this.sun.color[1], this.sun.color[2]);
      this.light.intensity = this.sun.intensity;
    }
    this._place();
  }

  /** @param {number} radians environment rotation about +Y */
  setRotation(radians) {
    this.rotation = radians;
    this._place();
  }

  /** Fits the shadow camera to a world-space bounding sphere. @param {import('three').Sphere} sphere */
  fit(sphere) {
    this.center.copy(sphere.center);
    this.radius = Math.max(sphere.radius, 1e-3);
    const cam = this.light.shadow.camera;
    cam.left = cam.bottom = -this.radius;
    cam.right = cam.top = this.radius;
    cam.near = this.radius * 0.01;
    // The light sits 2 R from the centre; a shadow on the ground under the bounds lies at most
    // 3 R + 2 R / sin(elevation) from it: 12 R covers suns at least 13° above the horizon.
    cam.far = this.radius * 12;
    cam.updateProjectionMatrix();
    this._place();
  }

  _place() {
    if (!this.sun) return;
    const [x, y, z] = rotateY(this.sun.direction, this.rotation);
    const d = 2 * this.radius;
    this.light.position.set(this.center.x + x * d, this.center.y + y * d, this.center.z + z * d);
    this.light.target.position.copy(this.center);
    this.light.target.updateMatrixWorld();
    this.light.shadow.needsUpdate = true;
  }

  dispose() {
    this.light.dispose();
  }
}
