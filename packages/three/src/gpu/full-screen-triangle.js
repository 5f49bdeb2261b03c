import { BufferAttribute, BufferGeometry, Mesh } from 'three';

/**
 * The one full-screen pass geometry of @hdre/three's GPU paths (merge, prefilter, tone map): a
 * triangle with clip-space corners (−1, −1), (3, −1), (−1, 3) covers the viewport with no diagonal
 * seam, and its vertex shader passes the positions straight through (GLSL 3, RawShaderMaterial).
 */
export const FULL_SCREEN_VERTEX_SHADER = /* glsl */ `
precision highp float;
in vec3 position;
void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }
`;

/**
 * A mesh of the full-screen triangle, never frustum-culled; its caller disposes `mesh.geometry`.
 * @returns {Mesh}
 */
export function createFullScreenTriangle() {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(new Float32Array([-1, -1, 0, 3, -1, 0, -1, 3, 0]), 3));
  const mesh = new Mesh(geometry);
  mesh.frustumCulled = false;
  return mesh;
}
