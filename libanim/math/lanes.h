// Four-float SIMD lanes (GCC/Clang vector extensions) and the polynomial acos/sin of libanim's slerp,
// written once for a float and for four lanes so that both round identically.
// Invariant: every operation here is a single IEEE-754 operation per lane (no FMA, no reciprocal
// estimates), so a lane computes exactly what the same formula on a float computes; kernels rely on
// that to keep vectorised results equal to the scalar ones bit for bit.
#pragma once

#include <cmath>
#include <cstring>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace anim::lanes {

typedef float V4 __attribute__((vector_size(16)));
typedef int M4 __attribute__((vector_size(16)));  // per-lane masks: all ones (true) or zero

inline V4 load(const float* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline M4 load(const int* p) {
  M4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, V4 v) { std::memcpy(p, &v, sizeof v); }
inline void store(int* p, M4 v) { std::memcpy(p, &v, sizeof v); }
inline V4 splat(float x) { return V4{x, x, x, x}; }

// mask ? a : b, lane by lane.
inline V4 select(M4 mask, V4 a, V4 b) {
  return reinterpret_cast<V4>((reinterpret_cast<M4>(a) & mask) | (reinterpret_cast<M4>(b) & ~mask));
}
inline V4 keep(M4 mask, V4 a) { return reinterpret_cast<V4>(reinterpret_cast<M4>(a) & mask); }  // else +0
inline int bits(M4 mask) {
#if defined(__SSE__)
  return _mm_movemask_ps(reinterpret_cast<__m128>(mask));
#else
  return (mask[0] ? 1 : 0) | (mask[1] ? 2 : 0) | (mask[2] ? 4 : 0) | (mask[3] ? 8 : 0);
#endif
}

// Correctly rounded square root (as std::sqrt on a float).
inline float sqrt_lanes(float x) { return std::sqrt(x); }
inline V4 sqrt_lanes(V4 x) {
#if defined(__SSE__)
  return reinterpret_cast<V4>(_mm_sqrt_ps(reinterpret_cast<__m128>(x)));
#else
  return V4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// acos on [0, 1], Abramowitz & Stegun 4.4.46 (absolute error <= 2e-8), Estrin's scheme (slerp is
// latency-bound). The one copy: slerp (libanim/math/quat.h) runs it on plain floats.
template <class F>
inline F acos_unit(F x) {
  const F x2 = x * x;
  const F x4 = x2 * x2;
  const F p01 = 1.5707963050f + x * -0.2145988016f;
  const F p23 = 0.0889789874f + x * -0.0501743046f;
  const F p45 = 0.0308918810f + x * -0.0170881256f;
  const F p67 = 0.0066700901f + x * -0.0012624911f;
  return sqrt_lanes(1.0f - x) * ((p01 + x2 * p23) + x4 * (p45 + x2 * p67));
}

// sin on [0, pi/2], Taylor series to x^11 (slerp runs it on plain floats too).
template <class F>
inline F sin_half_pi(F x) {
  const F y = x * x;
  const F y2 = y * y;
  const F p01 = 1.0f + y * (-1.0f / 6.0f);
  const F p23 = 1.0f / 120.0f + y * (-1.0f / 5040.0f);
  const F p45 = 1.0f / 362880.0f + y * (-1.0f / 39916800.0f);
  return x * (p01 + y2 * (p23 + y2 * p45));
}

}  // namespace anim::lanes
