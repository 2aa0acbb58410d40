// The cubic Hermite basis of glTF's CUBICSPLINE interpolation (glTF 2.0 Appendix C), written once
// for float sampling (track.cpp, the SIMD sampler in libanim/sample) and double resampling
// (retime.cpp): value(u) = h.v0 * v0 + h.b0 * b0 + h.v1 * v1 + h.a1 * a1 for the interval's first
// value v0, its out-tangent b0, the next value v1 and the next in-tangent a1 (tangents per second).
// Invariant: the float weights are the very operations sample_track has always used, so every
// caller that multiplies them out in the same order gets the same bits.
#pragma once

namespace anim {

template <class T>
struct HermiteWeights {
  T v0, b0, v1, a1;
};

// The weights of the value at u = (t - t0) / td in [0, 1] of an interval td seconds long (the
// tangent weights carry td: glTF's tangents are per second).
template <class T>
inline HermiteWeights<T> hermite_weights(T u, T td) {
  const T u2 = u * u;
  const T u3 = u2 * u;
  return {T(2) * u3 - T(3) * u2 + T(1), td * (u3 - T(2) * u2 + u), T(-2) * u3 + T(3) * u2, td * (u3 - u2)};
}

// The weights of the derivative per second at u (the derivative of hermite_weights over t).
template <class T>
inline HermiteWeights<T> hermite_derivative_weights(T u, T td) {
  const T u2 = u * u;
  return {(T(6) * u2 - T(6) * u) / td, T(3) * u2 - T(4) * u + T(1), (T(-6) * u2 + T(6) * u) / td, T(3) * u2 - T(2) * u};
}

}  // namespace anim
