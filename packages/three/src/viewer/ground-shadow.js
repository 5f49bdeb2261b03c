import {
  Color,
  Group,
  LinearFilter,
  Mesh,
  OrthographicCamera,
  PlaneGeometry,
  ShaderMaterial,
  ShadowMaterial,
  Sphere,
  Vector3,
  WebGLRenderTarget,
} from 'three';

/**
 * The ground under the scene, where the sun's shadow falls (a shadow catcher: it darkens what is
 * behind it and is otherwise transparent).
 *
 * The sun and the content change rarely while the camera moves every frame, so the shadow is
 * baked: each time the sun's shadow map is redrawn (the sun, the rotation or the content changed:
 * `light.shadow.needsUpdate`), a ShadowMaterial plane — three's PCF shadow lookup — is rendered
 * once, seen from straight above, into a BAKE_SIZE² texture; frames draw that texture on a plain
 * transparent plane. The baked plane covers only the shadow's footprint (shadowFootprint: the
 * content's box cast along the sun onto the ground), not the whole ground, so both the bake's
 * texels and the frame's ground pixels go where a shadow can be. A ground pixel then costs one
 * texture fetch instead of a lit shader with PCF taps (bench:viewer prints both).
 * `live = true` draws the ShadowMaterial over the whole ground in every frame instead: the
 * reference the bake is tested against.
 *
 * Layers: the catcher is on GROUND_BAKE_LAYER only, so the frames' camera (layer 0) never draws
 * it; during the bake the light joins that layer (three gathers lights by the rendering camera's
 * layers). The sun's shadow camera sees every layer (SunRig), so the casters on layer 0 are drawn
 * into the shadow map while the bake camera renders.
 *
 * Precision: the bake holds the shadow's alpha in 8 bits (steps of 1/255 × opacity, below one
 * display code) and BAKE_SIZE texels across the footprint (for the default chart under a sun 50°
 * up, about 0.01 units a texel, finer than the PCF blur of the 1024² shadow map over 2 radii).
 */
export const GROUND_BAKE_LAYER = 1;
/** Texels per side of the baked shadow. */
export const GROUND_BAKE_SIZE = 512;
/** Side of the ground, in bounding radii of the content (GroundShadow.place). */
export const GROUND_SIZE = 4;
/** Margin around the footprint for the PCF blur, in bounding radii (4 taps of 2R/1024 ≈ 0.008 R). */
export const FOOTPRINT_MARGIN = 0.03;
/** Below this height of the sun's unit direction (≈ 3°), shadows may reach anywhere: the whole ground. */
const LOW_SUN = 0.05;

/**
 * @typedef {{ minX: number, maxX: number, minZ: number, maxZ: number }} GroundRect world x/z bounds
 */

const PLANE_VERTEX = /* glsl */ `
varying vec2 vUv;
void main() {
  vUv = uv;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}`;

const PLANE_FRAGMENT = /* glsl */ `
uniform sampler2D shadow;
uniform float opacity;
varying vec2 vUv;
void main() {
  gl_FragColor = vec4(0.0, 0.0, 0.0, texture2D(shadow, vUv).a * opacity);
}`;

/**
 * Where the shadow of a box can fall on the ground plane y = groundY: the bounds of its 8 corners
 * and of their projections along the sun direction onto the plane, grown by `margin`, cut to
 * `ground`. A sun at or below LOW_SUN gives the whole ground. null: nothing of it on the ground.
 * @param {import('three').Box3} box world space, above the ground
 * @param {{x: number, y: number, z: number}} towardsSun unit, world
 * @param {number} groundY
 * @param {GroundRect} ground
 * @param {number} margin world units
 * @returns {GroundRect | null}
 */
export function shadowFootprint(box, towardsSun, groundY, ground, margin) {
  if (!(towardsSun.y > LOW_SUN)) return { ...ground };
  let minX = Infinity;
  let maxX = -Infinity;
  let minZ = Infinity;
  let maxZ = -Infinity;
  for (let k = 0; k < 8; k++) {
    const x = k & 1 ? box.max.x : box.min.x;
    const y = k & 2 ? box.max.y : box.min.y;
    const z = k & 4 ? box.max.z : box.min.z;
    // Along −towardsSun down to the plane: t = (y − groundY) / towardsSun.y.
    const t = Math.max(y - groundY, 0) / towardsSun.y;
    for (const [px, pz] of [
      [x, z],
      [x - t * towardsSun.x, z - t * towardsSun.z],
    ]) {
      minX = Math.min(minX, px);
      maxX = Math.max(maxX, px);
      minZ = Math.min(minZ, pz);
      maxZ = Math.max(maxZ, pz);
    }
  }
  const rect = {
    minX: Math.max(minX - margin, ground.minX),
    maxX: Math.min(maxX + margin, ground.maxX),
    minZ: Math.max(minZ - margin, ground.minZ),
    maxZ: Math.min(maxZ + margin, ground.maxZ),
  };
  return rect.minX < rect.maxX && rect.minZ < rect.maxZ ? rect : null;
}

export class GroundShadow {
  constructor() {
    this.group = new Group();
    this.group.name = 'ground';
    this.group.visible = false;
    this.geometry = new PlaneGeometry(1, 1);
    this.catcherMaterial = new ShadowMaterial({ opacity: 1 });
    this.catcher = new Mesh(this.geometry, this.catcherMaterial);
    this.catcher.name = 'shadow catcher';
    this.catcher.receiveShadow = true;
    this.target = new WebGLRenderTarget(GROUND_BAKE_SIZE, GROUND_BAKE_SIZE, {
      depthBuffer: false,
      generateMipmaps: false,
      minFilter: LinearFilter,
      magFilter: LinearFilter,
    });
    // The bake holds (0, 0, 0, shadow alpha): black at alpha × opacity darkens what is behind by
    // the same factor as the ShadowMaterial would. Black needs no tone mapping or sRGB encoding:
    // the frame's ground costs one texture fetch a pixel.
    this.planeMaterial = new ShaderMaterial({
      uniforms: { shadow: { value: this.target.texture }, opacity: { value: 1 } },
      vertexShader: PLANE_VERTEX,
      fragmentShader: PLANE_FRAGMENT,
      transparent: true,
      depthWrite: false,
      toneMapped: false,
    });
    this.plane = new Mesh(this.geometry, this.planeMaterial);
    this.plane.name = 'ground shadow';
    this.plane.visible = false;
    this.group.add(this.catcher, this.plane);
    // Straight down: screen right = +x = u, screen up = −z = v (the UVs of a plane lying as below).
    this.camera = new OrthographicCamera(-0.5, 0.5, 0.5, -0.5, 0.5, 1.5);
    this.camera.up.set(0, 0, -1);
    this.camera.layers.set(GROUND_BAKE_LAYER);
    this.opacity = 1;
    /** true: the ShadowMaterial over the whole ground in every frame (the reference), no bake */
    this.live = false;
    this.baked = false;
    this.bakes = 0;
    this.y = 0;
    this.radius = 1;
    /** @type {import('three').Box3 | null} */
    this.box = null;
    /** @type {GroundRect} the whole ground */
    this.ground = { minX: -0.5, maxX: 0.5, minZ: -0.5, maxZ: 0.5 };
    /** @type {GroundRect | null} what the last bake covered */
    this.footprint = null;
    this._apply();
  }

  /** @param {boolean} visible */
  setVisible(visible) {
    this.group.visible = visible;
  }

  /** @param {number} opacity of the darkest shadow, 0…1 */
  setOpacity(opacity) {
    this.opacity = opacity;
    this._apply();
  }

  /** @param {boolean} live */
  setLive(live) {
    // Live frames redraw the shadow map without baking: a later bake must not trust the old one.
    if (live !== this.live) this.baked = false;
    this.live = live;
    this._apply();
  }

  /**
   * Puts the ground just under a world-space box, centred on it, GROUND_SIZE bounding radii wide:
   * a point h above it casts its shadow h / tan(elevation) away, so for the default chart (the
   * top row ≈ 1.1 R up) shadows fit for suns above ~30°; lower suns' shadows are cut at the edge.
   * @param {import('three').Box3} box
   */
  place(box) {
    const bounds = box.getBoundingSphere(new Sphere());
    const half = (bounds.radius * GROUND_SIZE) / 2;
    const { x, z } = bounds.center;
    this.box = box.clone();
    this.radius = bounds.radius;
    this.y = box.min.y - 1e-3 * bounds.radius;
    this.ground = { minX: x - half, maxX: x + half, minZ: z - half, maxZ: z + half };
    this.baked = false;
    this._apply();
  }

  /**
   * Whether a frame must bake first: never baked, moved, or the shadow map is being redrawn.
   * @param {import('three').DirectionalLight} light
   */
  needsBake(light) {
    return this.group.visible && !this.live && (!this.baked || light.shadow.needsUpdate);
  }

  /**
   * Renders the shadow map (if stale) and the catcher over the shadow's footprint into the bake
   * texture, and lays the frames' plane over that footprint. Leaves the renderer's render target,
   * clear colour, shadow switch and the light as they were.
   * @param {import('three').WebGLRenderer} renderer
   * @param {import('three').Scene} scene
   * @param {import('three').DirectionalLight} light
   */
  bake(renderer, scene, light) {
    light.updateMatrixWorld();
    light.target.updateMatrixWorld();
    const towardsSun = new Vector3()
      .setFromMatrixPosition(light.matrixWorld)
      .sub(new Vector3().setFromMatrixPosition(light.target.matrixWorld))
      .normalize();
    const rect = this.box
      ? shadowFootprint(this.box, towardsSun, this.y, this.ground, FOOTPRINT_MARGIN * this.radius)
      : null;
    this.footprint = rect;
    if (!rect) {
      this.baked = true;
      this._apply();
      return;
    }
    lay(this.plane, rect, this.y);
    lay(this.catcher, rect, this.y);
    const cam = this.camera;
    const w = rect.maxX - rect.minX;
    const d = rect.maxZ - rect.minZ;
    cam.position.set((rect.minX + rect.maxX) / 2, this.y + 1, (rect.minZ + rect.maxZ) / 2);
    cam.lookAt(cam.position.x, this.y, cam.position.z);
    cam.left = -w / 2;
    cam.right = w / 2;
    cam.bottom = -d / 2;
    cam.top = d / 2;
    cam.near = 0.5;
    cam.far = 1.5;
    cam.updateProjectionMatrix();
    cam.updateMatrixWorld();

    const saved = {
      target: renderer.getRenderTarget(),
      shadows: renderer.shadowMap.enabled,
      castShadow: light.castShadow,
      layers: light.layers.mask,
      background: scene.background,
      color: renderer.getClearColor(new Color()),
      alpha: renderer.getClearAlpha(),
    };
    light.castShadow = true;
    light.layers.enable(GROUND_BAKE_LAYER);
    renderer.shadowMap.enabled = true;
    scene.background = null;
    try {
      renderer.setRenderTarget(this.target);
      renderer.setClearColor(0x000000, 0);
      renderer.clear();
      renderer.render(scene, cam);
      this.baked = true;
      this.bakes++;
    } finally {
      scene.background = saved.background;
      light.layers.mask = saved.layers;
      light.castShadow = saved.castShadow;
      renderer.shadowMap.enabled = saved.shadows;
      renderer.setClearColor(saved.color, saved.alpha);
      renderer.setRenderTarget(saved.target);
      this._apply();
    }
  }

  /** The bake texture's content is gone (context restored). */
  invalidate() {
    this.baked = false;
  }

  dispose() {
    this.geometry.dispose();
    this.catcherMaterial.dispose();
    this.planeMaterial.dispose();
    this.target.dispose();
  }

  /** Live: the catcher over the whole ground, seen by the frames' camera; baked: only by the bake's. */
  _apply() {
    this.catcherMaterial.opacity = this.live ? this.opacity : 1;
    this.planeMaterial.uniforms.opacity.value = this.opacity;
    if (this.live) {
      this.plane.visible = false;
      lay(this.catcher, this.ground, this.y);
      this.catcher.layers.enable(0);
    } else {
      this.plane.visible = this.baked && this.footprint !== null;
      this.catcher.layers.set(GROUND_BAKE_LAYER);
    }
  }
}

/**
 * Lays a 1 × 1 PlaneGeometry mesh flat over a world rectangle at height y, facing up (its u along
 * +x, v along −z, as the bake camera sees them).
 * @param {Mesh} mesh @param {GroundRect} rect @param {number} y
 */
function lay(mesh, rect, y) {
  mesh.rotation.set(-Math.PI / 2, 0, 0);
  mesh.position.set((rect.minX + rect.maxX) / 2, y, (rect.minZ + rect.maxZ) / 2);
  // The plane's local y becomes world −z after the rotation: scale.y spans z.
  mesh.scale.set(rect.maxX - rect.minX, rect.maxZ - rect.minZ, 1);
}
