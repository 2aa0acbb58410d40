// The skinning kernels: palettes prepared once per frame, then one tight loop per vertex.
#include "libanim/skin/skin.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <type_traits>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "libanim/math/transform.h"

// An AVX2 copy of the skinning loops chosen at load time (GCC); clang 14, used by the fuzz build,
// cannot multiversion function templates, so there they are built once for the baseline.
#if defined(__clang__)
#define ANIM_AVX2_CLONES
#else
#define ANIM_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif

namespace anim {
namespace {

// GCC/Clang vector extension: four floats in one SSE register, so the blends compile to packed maths
// without depending on GLM's SIMD configuration. The kernels are also cloned for AVX2 (picked at load
// time): AVX2 without FMA, so both clones round identically and output bytes do not depend on the CPU.
typedef float V4 __attribute__((vector_size(16)));

inline V4 load4(const float* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store3(float* p, V4 v) { std::memcpy(p, &v, 3 * sizeof(float)); }

// sqrt of a value known to be >= 0, without std::sqrt's errno branch (the kernels' hottest branch).
inline float sqrt_nonnegative(float x) {
#if defined(__SSE__)
  return _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(x)));
#else
  return std::sqrt(x);
#endif
}

inline V4 normalised3(V4 v) {
  const float len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  return len2 > 0.0f ? v * (1.0f / sqrt_nonnegative(len2)) : v;
}

inline V4 cross3(V4 a, V4 b) {
  return V4{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0], 0.0f};
}

// The joints of a similarity (orthogonal columns of one length) share their normal matrix with the
// position matrix up to a positive factor, so blending one set of columns serves both.
bool similarity_scale(const glm::mat3& m, float& scale) {
  const float l0 = glm::length(m[0]), l1 = glm::length(m[1]), l2 = glm::length(m[2]);
  const float tol = 1e-5f * std::max({l0, l1, l2, 1e-30f});
  if (std::fabs(l0 - l1) > tol || std::fabs(l0 - l2) > tol) return false;
  const float dtol = 1e-5f * l0 * l0;
  if (std::fabs(glm::dot(m[0], m[1])) > dtol || std::fabs(glm::dot(m[0], m[2])) > dtol ||
      std::fabs(glm::dot(m[1], m[2])) > dtol)
    return false;
  scale = l0;
  return true;
}

template <int kPerVertex, bool kSeparateNormals>
ANIM_AVX2_CLONES void skin_linear(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out,
                                  std::size_t begin, std::size_t end) {
  const std::uint16_t* joints = in.influences->joints.data();
  const float* weights = in.influences->weights.data();
  const bool normals = !in.normals.empty(), tangents = !in.tangents.empty();
  for (std::size_t v = begin; v < end; ++v) {
    V4 c0{}, c1{}, c2{}, c3{};
    V4 n0{}, n1{}, n2{};
    for (int k = 0; k < kPerVertex; ++k) {
      const std::size_t j = joints[v * kPerVertex + k];
      const float w = weights[v * kPerVertex + k];
      const float* m = palette.columns(j);
      c0 += w * load4(m);
      c1 += w * load4(m + 4);
      c2 += w * load4(m + 8);
      c3 += w * load4(m + 12);
      if constexpr (kSeparateNormals) {
        const float* n = palette.normal_columns(j);
        n0 += w * load4(n);
        n1 += w * load4(n + 4);
        n2 += w * load4(n + 8);
      }
    }
    const float* p = in.positions.data() + v * 3;
    store3(out.positions.data() + v * 3, c0 * p[0] + c1 * p[1] + c2 * p[2] + c3);
    if (normals) {
      const float* n = in.normals.data() + v * 3;
      const V4 r = kSeparateNormals ? n0 * n[0] + n1 * n[1] + n2 * n[2] : c0 * n[0] + c1 * n[1] + c2 * n[2];
      store3(out.normals.data() + v * 3, normalised3(r));
    }
    if (tangents) {
      const float* t = in.tangents.data() + v * 4;
      store3(out.tangents.data() + v * 4, normalised3(c0 * t[0] + c1 * t[1] + c2 * t[2]));
      out.tangents[v * 4 + 3] = t[3];
    }
  }
}

template <int kPerVertex>
ANIM_AVX2_CLONES void skin_dual_quaternion(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out,
                                           std::size_t begin, std::size_t end) {
  const std::uint16_t* joints = in.influences->joints.data();
  const float* weights = in.influences->weights.data();
  const bool normals = !in.normals.empty(), tangents = !in.tangents.empty();
  const bool scaled = palette.has_scale();
  for (std::size_t v = begin; v < end; ++v) {
    V4 real{}, dual{}, scale{};
    // The heaviest influence picks the hemisphere: q and -q are one rotation, blending needs one sign.
    // (Selected without branches: which influence is heaviest is unpredictable from vertex to vertex.)
    int heaviest = 0;
    float heaviest_w = weights[v * kPerVertex];
    for (int k = 1; k < kPerVertex; ++k) {
      const float wk = weights[v * kPerVertex + k];
      const bool more = wk > heaviest_w;
      heaviest = more ? k : heaviest;
      heaviest_w = more ? wk : heaviest_w;
    }
    const V4 pivot = load4(palette.dual_quaternion(joints[v * kPerVertex + heaviest]));
    for (int k = 0; k < kPerVertex; ++k) {
      const float* dq = palette.dual_quaternion(joints[v * kPerVertex + k]);
      float w = weights[v * kPerVertex + k];
      const V4 r = load4(dq);
      const V4 d = r * pivot;
      w = std::copysign(w, d[0] + d[1] + d[2] + d[3]);
      real += w * r;
      dual += w * load4(dq + 4);
      if (scaled) scale += std::fabs(w) * load4(dq + 8);
    }
    const V4 rr = real * real;
    const float inv = 1.0f / sqrt_nonnegative(rr[0] + rr[1] + rr[2] + rr[3]);
    real *= inv;
    dual *= inv;
    const V4 rv{real[0], real[1], real[2], 0.0f}, dv{dual[0], dual[1], dual[2], 0.0f};
    const V4 translation = 2.0f * (real[3] * dv - dual[3] * rv + cross3(rv, dv));
    // The blended rotation as matrix columns: two vertex transforms then cost what LBS's do.
    const float x = real[0], y = real[1], z = real[2], w = real[3];
    const V4 r0{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y), 0.0f};
    const V4 r1{2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x), 0.0f};
    const V4 r2{2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y), 0.0f};
    const float* p = in.positions.data() + v * 3;
    const V4 s = scaled ? scale : V4{1.0f, 1.0f, 1.0f, 1.0f};
    const V4 inv_s = scaled ? 1.0f / s : s;
    store3(out.positions.data() + v * 3, r0 * (s[0] * p[0]) + r1 * (s[1] * p[1]) + r2 * (s[2] * p[2]) + translation);
    if (normals) {
      // The inverse transpose of a diagonal scale divides by it.
      const float* n = in.normals.data() + v * 3;
      store3(out.normals.data() + v * 3,
             normalised3(r0 * (n[0] * inv_s[0]) + r1 * (n[1] * inv_s[1]) + r2 * (n[2] * inv_s[2])));
    }
    if (tangents) {
      const float* t = in.tangents.data() + v * 4;
      store3(out.tangents.data() + v * 4, normalised3(r0 * (s[0] * t[0]) + r1 * (s[1] * t[1]) + r2 * (s[2] * t[2])));
      out.tangents[v * 4 + 3] = t[3];
    }
  }
}

// Eight vertices at a time, one per lane: skin_dual_quaternion's operations, in its order, on
// vectors whose lanes are vertices (every step is one IEEE operation per lane, so each vertex gets
// the bits the per-vertex loop gives it). The palette rows a vertex reads are transposed in
// registers; what costs the per-vertex loop most (horizontal sums, building vectors from lanes) is
// gone.
typedef float V8 __attribute__((vector_size(32)));
typedef int I8 __attribute__((vector_size(32)));
// GCC warns that passing V8 by value has another ABI without AVX; these helpers are internal and
// inlined, so no call crosses an ABI boundary (the warning comes at the end of the file, where the
// templates are instantiated, so it stays off to the end).
#pragma GCC diagnostic ignored "-Wpsabi"

inline V8 select8(const I8& mask, const V8& a, const V8& b) {
  return reinterpret_cast<V8>((reinterpret_cast<I8>(a) & mask) | (reinterpret_cast<I8>(b) & ~mask));
}

// Rows r[0..7] of 4 floats into 4 columns of 8 lanes (lane v = row v).
inline void transpose8x4(const float* const r[8], V8 out[4]) {
  const V8 p0 = __builtin_shufflevector(load4(r[0]), load4(r[4]), 0, 1, 2, 3, 4, 5, 6, 7);
  const V8 p1 = __builtin_shufflevector(load4(r[1]), load4(r[5]), 0, 1, 2, 3, 4, 5, 6, 7);
  const V8 p2 = __builtin_shufflevector(load4(r[2]), load4(r[6]), 0, 1, 2, 3, 4, 5, 6, 7);
  const V8 p3 = __builtin_shufflevector(load4(r[3]), load4(r[7]), 0, 1, 2, 3, 4, 5, 6, 7);
  const V8 t0 = __builtin_shufflevector(p0, p1, 0, 8, 1, 9, 4, 12, 5, 13);
  const V8 t1 = __builtin_shufflevector(p0, p1, 2, 10, 3, 11, 6, 14, 7, 15);
  const V8 t2 = __builtin_shufflevector(p2, p3, 0, 8, 1, 9, 4, 12, 5, 13);
  const V8 t3 = __builtin_shufflevector(p2, p3, 2, 10, 3, 11, 6, 14, 7, 15);
  out[0] = __builtin_shufflevector(t0, t2, 0, 1, 8, 9, 4, 5, 12, 13);
  out[1] = __builtin_shufflevector(t0, t2, 2, 3, 10, 11, 6, 7, 14, 15);
  out[2] = __builtin_shufflevector(t1, t3, 0, 1, 8, 9, 4, 5, 12, 13);
  out[3] = __builtin_shufflevector(t1, t3, 2, 3, 10, 11, 6, 7, 14, 15);
}

// Component c of 8 consecutive 4-float elements, and back (tangents).
template <int kStride>
inline V8 load_component8(const float* p, int c) {
  return V8{p[c],
            p[kStride + c],
            p[2 * kStride + c],
            p[3 * kStride + c],
            p[4 * kStride + c],
            p[5 * kStride + c],
            p[6 * kStride + c],
            p[7 * kStride + c]};
}
template <int kStride>
inline void store_xyz8(float* p, const V8 v[3]) {
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) p[i * kStride + c] = v[c][i];
}

// 8 consecutive x, y, z triples (24 floats: three 8-float loads) into x, y and z lanes, by
// shuffles rather than 24 element loads; store_xyz8_packed is the way back.
inline void load_xyz8_packed(const float* p, V8 v[3]) {
  V8 a, b, c;  // x0 y0 z0 x1 y1 z1 x2 y2 | z2 x3 y3 z3 x4 y4 z4 x5 | y5 z5 x6 y6 z6 x7 y7 z7
  std::memcpy(&a, p, sizeof a);
  std::memcpy(&b, p + 8, sizeof b);
  std::memcpy(&c, p + 16, sizeof c);
  v[0] = __builtin_shufflevector(__builtin_shufflevector(a, b, 0, 3, 6, 9, 12, 15, 0, 0), c, 0, 1, 2, 3, 4, 5, 10, 13);
  v[1] = __builtin_shufflevector(__builtin_shufflevector(a, b, 1, 4, 7, 10, 13, 0, 0, 0), c, 0, 1, 2, 3, 4, 8, 11, 14);
  v[2] = __builtin_shufflevector(__builtin_shufflevector(a, b, 2, 5, 8, 11, 14, 0, 0, 0), c, 0, 1, 2, 3, 4, 9, 12, 15);
}
inline void store_xyz8_packed(float* p, const V8 v[3]) {
  const V8 a = __builtin_shufflevector(__builtin_shufflevector(v[0], v[1], 0, 8, 0, 1, 9, 0, 2, 10), v[2], 0, 1, 8, 3,
                                       4, 9, 6, 7);
  const V8 b = __builtin_shufflevector(__builtin_shufflevector(v[0], v[1], 0, 3, 11, 0, 4, 12, 0, 5), v[2], 10, 1, 2,
                                       11, 4, 5, 12, 7);
  const V8 c = __builtin_shufflevector(__builtin_shufflevector(v[0], v[1], 13, 0, 6, 14, 0, 7, 15, 0), v[2], 0, 13, 2,
                                       3, 14, 5, 6, 15);
  std::memcpy(p, &a, sizeof a);
  std::memcpy(p + 8, &b, sizeof b);
  std::memcpy(p + 16, &c, sizeof c);
}

// Correctly rounded square roots of 8 lanes (two SSE square roots: available in every clone).
inline V8 sqrt8(const V8& x) {
#if defined(__SSE__)
  const __m128 lo = _mm_sqrt_ps(reinterpret_cast<__m128>(V4(__builtin_shufflevector(x, x, 0, 1, 2, 3))));
  const __m128 hi = _mm_sqrt_ps(reinterpret_cast<__m128>(V4(__builtin_shufflevector(x, x, 4, 5, 6, 7))));
  return __builtin_shufflevector(reinterpret_cast<V4>(lo), reinterpret_cast<V4>(hi), 0, 1, 2, 3, 4, 5, 6, 7);
#else
  return V8{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3]),
            std::sqrt(x[4]), std::sqrt(x[5]), std::sqrt(x[6]), std::sqrt(x[7])};
#endif
}

// normalised3 lane by lane.
inline void normalised3_8(V8 v[3]) {
  const V8 len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const I8 positive = len2 > V8{};
  const V8 inv = 1.0f / sqrt8(len2);
  for (int c = 0; c < 3; ++c) v[c] = select8(positive, v[c] * inv, v[c]);
}

// One block of 8 vertices: the weighted dual quaternions of their influences, summed on the heaviest
// influence's hemisphere and normalised (real, dual), and the blended scale when kScaled.
template <int kPerVertex, bool kScaled>
[[gnu::always_inline]] inline void blend_block8(const SkinInput& in, const SkinPalette& palette, std::size_t v0,
                                                V8 real[4], V8 dual[4], V8 scale[3]) {
  static_assert(kPerVertex % 4 == 0);
  const std::uint16_t* joints = in.influences->joints.data();
  const float* weights = in.influences->weights.data();
  const I8 sign_bit = I8{} + std::numeric_limits<int>::min();
  // Weights, influence by influence: rows of 4 per vertex transposed.
  V8 w[kPerVertex];
  for (int k = 0; k < kPerVertex; k += 4) {
    const float* rows[8];
    for (int i = 0; i < 8; ++i) rows[i] = weights + (v0 + i) * kPerVertex + k;
    transpose8x4(rows, w + k);
  }
  // The palette rows of every influence: rotation (x y z w) and dual part, lanes = vertices.
  V8 r[kPerVertex][4], d[kPerVertex][4], sc[kPerVertex][4];
  for (int k = 0; k < kPerVertex; ++k) {
    const float* rows[8];
    for (int i = 0; i < 8; ++i) rows[i] = palette.dual_quaternion(joints[(v0 + i) * kPerVertex + k]);
    transpose8x4(rows, r[k]);
    for (int i = 0; i < 8; ++i) rows[i] += 4;
    transpose8x4(rows, d[k]);
    if constexpr (kScaled) {
      for (int i = 0; i < 8; ++i) rows[i] += 4;
      transpose8x4(rows, sc[k]);
    }
  }
  // The heaviest influence's rotation picks the hemisphere (first of equal weights, as the loop).
  V8 heaviest_w = w[0];
  V8 pivot[4] = {r[0][0], r[0][1], r[0][2], r[0][3]};
  for (int k = 1; k < kPerVertex; ++k) {
    const I8 more = w[k] > heaviest_w;
    heaviest_w = select8(more, w[k], heaviest_w);
    for (int c = 0; c < 4; ++c) pivot[c] = select8(more, r[k][c], pivot[c]);
  }
  for (int k = 0; k < kPerVertex; ++k) {
    const V8 dot = r[k][0] * pivot[0] + r[k][1] * pivot[1] + r[k][2] * pivot[2] + r[k][3] * pivot[3];
    // std::copysign(w, dot)
    const V8 wk =
        reinterpret_cast<V8>((reinterpret_cast<I8>(w[k]) & ~sign_bit) | (reinterpret_cast<I8>(dot) & sign_bit));
    for (int c = 0; c < 4; ++c) real[c] += wk * r[k][c];
    for (int c = 0; c < 4; ++c) dual[c] += wk * d[k][c];
    if constexpr (kScaled) {
      const V8 abs_w = reinterpret_cast<V8>(reinterpret_cast<I8>(wk) & ~sign_bit);
      for (int c = 0; c < 3; ++c) scale[c] += abs_w * sc[k][c];
    }
  }
  const V8 rr_sum = real[0] * real[0] + real[1] * real[1] + real[2] * real[2] + real[3] * real[3];
  const V8 inv = 1.0f / sqrt8(rr_sum);
  for (int c = 0; c < 4; ++c) {
    real[c] *= inv;
    dual[c] *= inv;
  }
}

// Writes the block's skinned positions, normals and tangents from its blended dual quaternion.
template <bool kScaled>
[[gnu::always_inline]] inline void write_block8(const SkinInput& in, const SkinOutput& out, std::size_t v0,
                                                const V8 real[4], const V8 dual[4], const V8 scale[3]) {
  const bool normals = !in.normals.empty(), tangents = !in.tangents.empty();
  const V8 x = real[0], y = real[1], z = real[2], rw = real[3];
  const V8 cross[3] = {y * dual[2] - z * dual[1], z * dual[0] - x * dual[2], x * dual[1] - y * dual[0]};
  V8 translation[3];
  for (int c = 0; c < 3; ++c) translation[c] = 2.0f * (rw * dual[c] - dual[3] * real[c] + cross[c]);
  const V8 m[3][3] = {{1.0f - 2.0f * (y * y + z * z), 2.0f * (x * y + rw * z), 2.0f * (x * z - rw * y)},
                      {2.0f * (x * y - rw * z), 1.0f - 2.0f * (x * x + z * z), 2.0f * (y * z + rw * x)},
                      {2.0f * (x * z + rw * y), 2.0f * (y * z - rw * x), 1.0f - 2.0f * (x * x + y * y)}};
  // m[j] is the j-th column (skin_dual_quaternion's r0, r1, r2); the scale multiplies the input first.
  const auto rotate = [&](const V8 a[3], V8 result[3]) {
    for (int c = 0; c < 3; ++c) result[c] = m[0][c] * a[0] + m[1][c] * a[1] + m[2][c] * a[2];
  };
  const auto load_xyz8 = [](const float* src, V8 dst[3], auto stride) {
    for (int c = 0; c < 3; ++c) dst[c] = load_component8<decltype(stride)::value>(src, c);
  };
  using Four = std::integral_constant<int, 4>;
  V8 p[3], q[3];
  load_xyz8_packed(in.positions.data() + v0 * 3, p);
  if constexpr (kScaled)
    for (int c = 0; c < 3; ++c) p[c] = scale[c] * p[c];
  rotate(p, q);
  for (int c = 0; c < 3; ++c) q[c] += translation[c];
  store_xyz8_packed(out.positions.data() + v0 * 3, q);
  if (normals) {
    // The inverse transpose of a diagonal scale divides by it.
    load_xyz8_packed(in.normals.data() + v0 * 3, p);
    if constexpr (kScaled)
      for (int c = 0; c < 3; ++c) p[c] = p[c] * (1.0f / scale[c]);
    rotate(p, q);
    normalised3_8(q);
    store_xyz8_packed(out.normals.data() + v0 * 3, q);
  }
  if (tangents) {
    load_xyz8(in.tangents.data() + v0 * 4, p, Four{});
    if constexpr (kScaled)
      for (int c = 0; c < 3; ++c) p[c] = scale[c] * p[c];
    rotate(p, q);
    normalised3_8(q);
    store_xyz8<4>(out.tangents.data() + v0 * 4, q);
    for (int i = 0; i < 8; ++i) out.tangents[(v0 + i) * 4 + 3] = in.tangents[(v0 + i) * 4 + 3];
  }
}

template <int kPerVertex, bool kScaled>
ANIM_AVX2_CLONES void skin_dual_quaternion8(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out,
                                            std::size_t begin, std::size_t end) {
  for (std::size_t v0 = begin; v0 + 8 <= end; v0 += 8) {
    V8 real[4] = {}, dual[4] = {}, scale[3] = {};
    blend_block8<kPerVertex, kScaled>(in, palette, v0, real, dual, scale);
    write_block8<kScaled>(in, out, v0, real, dual, scale);
  }
}

}  // namespace

WeightNormalisation normalise_weights(Influences& influences, std::size_t joint_count) {
  WeightNormalisation report;
  const int n = influences.per_vertex;
  const std::size_t vertices = influences.vertex_count();
  for (std::size_t v = 0; v < vertices; ++v) {
    float* w = influences.weights.data() + v * n;
    double sum = 0;
    for (int k = 0; k < n; ++k) {
      if (!(w[k] > 0.0f)) w[k] = 0.0f;
      sum += w[k];
    }
    if (sum == 0) {
      if (report.zero_sum_vertices++ == 0) report.first_zero_sum_vertex = v;
      influences.joints[v * n] = static_cast<std::uint16_t>(joint_count);
      w[0] = 1.0f;
      continue;
    }
    if (std::fabs(sum - 1.0) > 1e-6) ++report.rescaled_vertices;
    const float scale = static_cast<float>(1.0 / sum);
    for (int k = 0; k < n; ++k) w[k] *= scale;
  }
  return report;
}

void joint_matrices(const glm::mat4& inverse_mesh_global, std::span<const glm::mat4> joint_globals,
                    std::span<const glm::mat4> inverse_binds, std::span<glm::mat4> out) {
  assert(joint_globals.size() == inverse_binds.size() && out.size() == joint_globals.size());
  for (std::size_t j = 0; j < joint_globals.size(); ++j)
    out[j] = inverse_mesh_global * joint_globals[j] * inverse_binds[j];
}

void apply_morph_targets(std::span<float> base, std::span<const std::span<const float>> targets,
                         std::span<const float> weights) {
  for (std::size_t k = 0; k < targets.size() && k < weights.size(); ++k) {
    if (weights[k] == 0.0f) continue;
    assert(targets[k].size() == base.size());
    const float w = weights[k];
    const float* t = targets[k].data();
    for (std::size_t i = 0; i < base.size(); ++i) base[i] += w * t[i];
  }
}

SkinPalette::SkinPalette(std::span<const glm::mat4> joint_matrices, SkinMethod method)
    : method_(method), count_(joint_matrices.size()) {
  const std::size_t slots = count_ + 1;  // + the identity for vertices without influence
  auto matrix = [&](std::size_t j) { return j < count_ ? joint_matrices[j] : glm::mat4(1.0f); };
  if (method == SkinMethod::kLinear) {
    matrices_.resize(slots * 16);
    for (std::size_t j = 0; j < slots; ++j)
      std::memcpy(matrices_.data() + j * 16, &matrix(j)[0][0], 16 * sizeof(float));
    bool common = true;
    float first = 0;
    for (std::size_t j = 0; j < count_ && common; ++j) {
      float s = 0;
      common = similarity_scale(glm::mat3(joint_matrices[j]), s);
      if (j == 0) first = s;
      common = common && std::fabs(s - first) <= 1e-5f * first;
    }
    if (!common) {
      normal_matrices_.resize(slots * 12);
      for (std::size_t j = 0; j < slots; ++j) {
        const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(matrix(j))));
        for (int c = 0; c < 3; ++c)
          for (int r = 0; r < 4; ++r) normal_matrices_[j * 12 + c * 4 + r] = r < 3 ? nm[c][r] : 0.0f;
      }
    }
    return;
  }
  dual_.resize(slots * 12);
  for (std::size_t j = 0; j < slots; ++j) {
    const Transform t = from_matrix(matrix(j));
    const glm::quat r = glm::normalize(t.rotation);
    const glm::vec3 tv = t.translation;
    const glm::vec3 rv(r.x, r.y, r.z);
    const glm::vec3 dv = 0.5f * (r.w * tv + glm::cross(tv, rv));
    const float dw = -0.5f * glm::dot(tv, rv);
    const float values[12] = {r.x, r.y, r.z, r.w, dv.x, dv.y, dv.z, dw, t.scale.x, t.scale.y, t.scale.z, 0.0f};
    std::memcpy(dual_.data() + j * 12, values, sizeof values);
    if (glm::length(t.scale - glm::vec3(1.0f)) > 1e-6f) has_scale_ = true;
  }
}

void skin_vertices(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out, std::size_t begin,
                   std::size_t end) {
  assert(in.influences && in.influences->vertex_count() * 3 == in.positions.size());
  assert(out.positions.size() == in.positions.size());
  const int per = in.influences->per_vertex;
  if (palette.method() == SkinMethod::kDualQuaternion) {
    // Whole blocks of eight vertices in lanes, the rest one by one: both give the same bits.
    const std::size_t blocks_end = begin + (end - begin) / 8 * 8;
    const bool scaled = palette.has_scale();
    if (per == 8) {
      scaled ? skin_dual_quaternion8<8, true>(in, palette, out, begin, blocks_end)
             : skin_dual_quaternion8<8, false>(in, palette, out, begin, blocks_end);
      skin_dual_quaternion<8>(in, palette, out, blocks_end, end);
    } else {
      scaled ? skin_dual_quaternion8<4, true>(in, palette, out, begin, blocks_end)
             : skin_dual_quaternion8<4, false>(in, palette, out, begin, blocks_end);
      skin_dual_quaternion<4>(in, palette, out, blocks_end, end);
    }
    return;
  }
  const bool separate = palette.separate_normal_matrices() && !in.normals.empty();
  if (per == 8)
    separate ? skin_linear<8, true>(in, palette, out, begin, end) : skin_linear<8, false>(in, palette, out, begin, end);
  else
    separate ? skin_linear<4, true>(in, palette, out, begin, end) : skin_linear<4, false>(in, palette, out, begin, end);
}

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& job) {
  std::size_t n = threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  n = std::min(n, count);
  if (n <= 1) {
    for (std::size_t i = 0; i < count; ++i) job(i);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  auto block = [&](std::size_t b) {
    for (std::size_t i = count * b / n; i < count * (b + 1) / n; ++i) job(i);
  };
  for (std::size_t b = 1; b < n; ++b) pool.emplace_back(block, b);
  block(0);
  for (auto& t : pool) t.join();
}

void skin_vertices_parallel(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out, int threads) {
  // Below this a thread costs more to start than it saves.
  constexpr std::size_t kVerticesPerBlock = 16384;
  const std::size_t vertices = in.positions.size() / 3;
  const std::size_t blocks = (vertices + kVerticesPerBlock - 1) / kVerticesPerBlock;
  if (blocks <= 1) {
    skin_vertices(in, palette, out, 0, vertices);
    return;
  }
  parallel_for(blocks, threads, [&](std::size_t b) {
    skin_vertices(in, palette, out, b * kVerticesPerBlock, std::min(vertices, (b + 1) * kVerticesPerBlock));
  });
}

}  // namespace anim
