/**
 * Shaders of HdrePmrem's copy/blend passes (hdre-pmrem.js). No prefiltering happens here: each
 * pass writes, for the world direction d of the face texel being drawn, a weighted sum of at most
 * two file levels sampled at d.
 *
 * Vertex stage: three's ShaderChunk.cube_vert (vWorldDirection = the box vertex's world direction),
 * drawn on a BackSide box through a CubeCamera exactly as PMREMGenerator `_renderCube` does, so a
 * material sampling the target at d reads what was written for d.
 *
 * Sources are RGBA cube textures uploaded from core CubeMaps (GL faces, row 0 at t = 0) and sampled
 * in raw GLSL with the world direction: core directions are GL cube-map directions, so no x-flip
 * (three's flipEnvMap / backgroundRotation flip apply only when *its* materials sample a CubeTexture).
 * WebGL2 cube maps filter seamlessly across faces (GLSL ES 3.00 / ES 3.0 §3.8.9 cube map seamless).
 *
 * Output is clamped to HALF_FLOAT_MAX (65504, the largest finite binary16): the PMREM is a HalfFloat
 * target, and a brighter texel (a sun left in the levels) would otherwise be stored as +Inf.
 * Must agree with core color/half.js HALF_MAX.
 */

export const HDRE_PMREM_FRAGMENT_SHADER = /* glsl */ `
  #define HALF_FLOAT_MAX 65504.0

  varying vec3 vWorldDirection;

  uniform samplerCube sourceA;
  uniform samplerCube sourceB;
  uniform float weightA;
  uniform float weightB;

  void main() {

    vec3 direction = normalize( vWorldDirection );
    vec3 colour = weightA * textureLod( sourceA, direction, 0.0 ).rgb;
    if ( weightB > 0.0 ) colour += weightB * textureLod( sourceB, direction, 0.0 ).rgb;
    gl_FragColor = vec4( min( colour, vec3( HALF_FLOAT_MAX ) ), 1.0 );

  }
`;
