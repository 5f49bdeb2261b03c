/**
 * GLSL ES 3.00 of the GPU GGX prefilter (gpu-prefilter.js). Each function mirrors one function of
 * @hdre/core's CPU reference, packages/core/src/prefilter/ (named beside it), so that a browser test
 * can hold the two to a tight bound (tests/browser/gpu-prefilter.test.js). The maths: split-sum
 * prefiltered radiance with n = v = r (Karis 2013, "Real Shading in Unreal Engine 4", p. 4),
 *   P(n) = ∫ L(l) D(h) ⟨n·l⟩ dω_l / ∫ D(h) ⟨n·l⟩ dω_l,  h = normalize(n + l),
 * D the GGX distribution with α = r² (Walter et al. 2007, eq. 33).
 *
 * One fragment = one output texel (column i, row j) of face `face` of one level of M texels:
 * gl_FragCoord.xy = (i + 0.5, j + 0.5), and rows render bottom-up, so row 0 (t = 0) is the first
 * row a readPixels returns and the first row of a cube render target's face, as core stores faces
 * (cube-face.js). Every sampler is our own uniform, so GL cube-map conventions apply as they are
 * (three.js's flipEnvMap only touches its built-in materials).
 *
 * Inputs (all RGBA32F; layouts written by gpu-prefilter.js, which shares the constants below):
 * - `source` (samplerCube): the mip chain core's buildCubeMips made, one GL level per mip, mip
 *   filter LINEAR_MIPMAP_NEAREST, so textureLod at an integer lod m is one seamless bilinear tap of
 *   mip m (WebGL2 cube maps always filter seamlessly, as core's padded-cube.js pads).
 * - `sampleTable`: two texels per importance sample (IMPORTANCE_PER_ROW samples per row):
 *   (lx, ly, lz, m) and (w0, w1, 0, 0) = importance-rows.js importanceSampleTable's lx, ly, lz, mip0, w0, w1.
 * - `texelGeometry` / `texelValues`: texel (i, f·S + j) = (x, y, z, Ω) and the value of texel
 *   (i, j) of face f of one S-texel mip (exhaustive-rows.js packedTexels and the mip's faces).
 * - `brightTable`: two texels per bright texel (BRIGHT_PER_ROW per row): (x, y, z, Ω) and
 *   (r, g, b, 0), bright-texels.js's directions, solidAngles and values.
 */

/** Importance samples per row of the sample table (2 texels each: 2048 texels, WebGL2's minimum
 * MAX_TEXTURE_SIZE). */
export const IMPORTANCE_PER_ROW = 1024;
/** Bright texels per row of the bright table (2 texels each). */
export const BRIGHT_PER_ROW = 1024;
/**
 * Terms per partial sum: the loops add BLOCK terms into a partial sum and partial sums into the
 * total, so float32 rounding grows with BLOCK + count/BLOCK rather than with count (the CPU sums in
 * float64). Rows of a face are the blocks of the exhaustive sum.
 */
export const SUM_BLOCK = 64;

const COMMON = /* glsl */ `
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp samplerCube;

uniform int face;        // 0..5, GL order +X, -X, +Y, -Y, +Z, -Z
uniform float levelSize; // M, texels along this level's face edge
layout(location = 0) out highp vec4 result;

// cube-face.js faceToDirection: the direction through face coordinates (s, t), major axis ±1.
vec3 faceToDirection(int f, vec2 st) {
  vec2 c = 2.0 * st - 1.0; // (sc, tc)
  if (f == 0) return vec3(1.0, -c.y, -c.x);
  if (f == 1) return vec3(-1.0, -c.y, c.x);
  if (f == 2) return vec3(c.x, 1.0, c.y);
  if (f == 3) return vec3(c.x, -1.0, -c.y);
  if (f == 4) return vec3(c.x, -c.y, 1.0);
  return vec3(-c.x, -c.y, -1.0);
}

// exhaustive-rows.js: the GGX weight of a source texel at unit direction l with solid angle omega,
// D(h) ⟨n·l⟩ Ω up to D's constant α²/π, with d = ((n·h)²(α² − 1) + 1) and (n·h)² = (1 + n·l)/2.
// The CPU writes d = ½(1 + n·l)(α² − 1) + 1; here the same d is written ½(e + α²(2 − e)) with
// e = 1 − n·l = ½|n − l|², which float32 keeps accurate where the lobe is narrow and n·l ≈ 1
// (the CPU's form would lose |n·l|'s rounding, 6e-8, against d ≈ α²).
float ggxWeight(vec3 n, vec3 l, float omega, float alpha2) {
  float nl = dot(n, l);
  if (nl <= 0.0) return 0.0;
  vec3 nm = n - l;
  float e = 0.5 * dot(nm, nm);
  float d = 0.5 * (e + alpha2 * (2.0 - e));
  return nl * omega / (d * d);
}
`;

const BRIGHT = /* glsl */ `
uniform sampler2D brightTable;
uniform int brightCount;
uniform float brightAlpha2; // α²
uniform float brightScale;  // α² / (π W(α)), ggx.js ggxNormalization

// exhaustive-rows.js addBrightRows: Σ_bright L D(h) ⟨n·l⟩ Ω / W(α), the bright texels taken out of
// the remainder (bright-texels.js), at full resolution.
vec3 brightSum(vec3 n) {
  vec3 total = vec3(0.0);
  for (int t0 = 0; t0 < brightCount; t0 += ${SUM_BLOCK}) {
    vec3 block = vec3(0.0);
    int t1 = min(t0 + ${SUM_BLOCK}, brightCount);
    for (int t = t0; t < t1; t++) {
      ivec2 at = ivec2(2 * (t % ${BRIGHT_PER_ROW}), t / ${BRIGHT_PER_ROW});
      vec4 g = texelFetch(brightTable, at, 0);
      float w = ggxWeight(n, g.xyz, g.w, brightAlpha2);
      if (w > 0.0) block += w * texelFetch(brightTable, at + ivec2(1, 0), 0).rgb;
    }
    total += block;
  }
  return brightScale * total;
}
`;

const IMPORTANCE = /* glsl */ `
uniform samplerCube source;
uniform sampler2D sampleTable;
uniform int sampleCount;  // samples above the horizon (sampleTable's count)
uniform float weightSum;  // Σ ⟨n·l⟩ over them, the same for every texel

// importance-rows.js importanceRows: filtered importance sampling (Křivánek & Colbert 2008;
// Colbert & Křivánek 2007, GPU Gems 3 §20.4). The table holds each Hammersley sample's light
// direction in the local frame (z along n), its lower mip m and tap weights ⟨n·l⟩(1 − fraction)
// and ⟨n·l⟩·fraction, fraction the lod's part above m: the CPU's trilinear lookup, taken here as
// two bilinear taps at integer lods so that the hardware never rounds the lod fraction.
vec4 importance(vec3 n) {
  // The CPU's tangent frame (t, b, n), the same branch.
  vec3 t = abs(n.z) < 0.999 ? vec3(-n.y, n.x, 0.0) * inversesqrt(n.x * n.x + n.y * n.y)
                            : vec3(0.0, -n.z, n.y) * inversesqrt(n.y * n.y + n.z * n.z);
  vec3 b = cross(n, t);
  vec4 total = vec4(0.0);
  for (int q0 = 0; q0 < sampleCount; q0 += ${SUM_BLOCK}) {
    vec4 block = vec4(0.0);
    int q1 = min(q0 + ${SUM_BLOCK}, sampleCount);
    for (int q = q0; q < q1; q++) {
      ivec2 at = ivec2(2 * (q % ${IMPORTANCE_PER_ROW}), q / ${IMPORTANCE_PER_ROW});
      vec4 l = texelFetch(sampleTable, at, 0);
      vec4 w = texelFetch(sampleTable, at + ivec2(1, 0), 0);
      vec3 d = t * l.x + b * l.y + n * l.z;
      block += w.x * textureLod(source, d, l.w);
      if (w.y != 0.0) block += w.y * textureLod(source, d, l.w + 1.0);
    }
    total += block;
  }
  return total / weightSum;
}
`;

const EXHAUSTIVE = /* glsl */ `
uniform sampler2D texelGeometry;
uniform sampler2D texelValues;
uniform int sourceSize;       // S, the integrated mip's face edge
uniform float alpha2;         // α²
uniform vec3 faceCorners[24]; // unit directions of each face's 4 corners (exhaustive-rows.js)

// exhaustive-rows.js exhaustiveRows: Σ L D ⟨n·l⟩ Ω / Σ D ⟨n·l⟩ Ω over every texel of one mip,
// skipping a face none of whose corners is above n's horizon (then no texel of it is).
vec4 exhaustive(vec3 n) {
  vec4 total = vec4(0.0);
  float wTotal = 0.0;
  for (int f = 0; f < 6; f++) {
    bool above = false;
    for (int c = 0; c < 4; c++) if (dot(n, faceCorners[4 * f + c]) > 0.0) above = true;
    if (!above) continue;
    for (int j = 0; j < sourceSize; j++) {
      vec4 row = vec4(0.0);
      float wRow = 0.0;
      for (int i = 0; i < sourceSize; i++) {
        ivec2 at = ivec2(i, f * sourceSize + j);
        vec4 g = texelFetch(texelGeometry, at, 0);
        float w = ggxWeight(n, g.xyz, g.w, alpha2);
        if (w > 0.0) {
          wRow += w;
          row += w * texelFetch(texelValues, at, 0);
        }
      }
      total += row;
      wTotal += wRow;
    }
  }
  return total / wTotal;
}
`;

const COPY = /* glsl */ `
uniform samplerCube source;
uniform float sourceLod; // the mip of the level's size

// prefilter-rows.js "copy": the source mip texel for texel. \`dir\` has its major axis ±1, so the
// face coordinates come out as the texel centre exactly, where a bilinear tap of a mip of the same
// size has weights (1, 0, 0, 0): the value arrives bit for bit.
vec4 copyTexel(vec3 dir) {
  return textureLod(source, dir, sourceLod);
}
`;

/** @typedef {'importance' | 'exhaustive' | 'copy'} GpuMethod ("mirror" runs as "importance") */

/**
 * The fragment shader of one method, plus the bright texels when `bright`.
 * @param {{method: GpuMethod, bright: boolean}} shape
 * @returns {string}
 */
export function prefilterFragmentShader({ method, bright }) {
  const body = { importance: IMPORTANCE, exhaustive: EXHAUSTIVE, copy: COPY }[method];
  if (!body) throw new RangeError(`prefilterFragmentShader: unknown method ${JSON.stringify(method)}`);
  const call = { importance: 'importance(n)', exhaustive: 'exhaustive(n)', copy: 'copyTexel(dir)' }[method];
  return /* glsl */ `${COMMON}${bright ? BRIGHT : ''}${body}
void main() {
  // The texel's centre direction (cube-texel-table.js: faceToDirection at ((i + ½)/M, (j + ½)/M)).
  vec3 dir = faceToDirection(face, gl_FragCoord.xy / levelSize);
  vec3 n = normalize(dir);
  result = ${call};
  ${bright ? 'result.rgb += brightSum(n); // prefilter-rows.js: the remainder, then the bright texels' : ''}
}
`;
}
