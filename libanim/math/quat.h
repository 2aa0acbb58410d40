// Quaternion kernels on glTF's component order (x, y, z, w): the one slerp of libanim (sampling,
// blending, compression, IK) and the one angle between two rotations.
// Invariants: slerp_shortest_xyzw gives a unit quaternion for any finite input (a zero or NaN
// blend gives the identity); its weights come from the polynomials of lanes.h, which
// libanim/sample/clip_sampler.cpp runs on four lanes with the same IEEE operations, so the SIMD
// sampler and sample_track agree to the bit.
#pragma once

#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/math/lanes.h"

namespace anim {

// Above this |dot| of two unit quaternions (an arc below 0.0141 rad: a rotation below 1.62 degrees
// between the keys) slerp is replaced by normalised lerp. nlerp turns away from slerp by at most
// 4.5e-8 rad there (about arc^3 / 60), less than float's half-ulp at 1 (6e-8), so the switch cannot
// show in a float result, while below it the sine weights of a small arc would only add rounding.
// (0.9995, three.js's choice and libanim's blending's until both shared this one, lets nlerp
// differ by 5.1e-7 rad, over four ulps.)
inline constexpr float kNlerpMinDot = 0.9999f;

// Normalises q (x, y, z, w) in place; a zero (or NaN) quaternion becomes the identity, so every
// output is a rotation.
inline void normalize_xyzw(float* q) {
  const float len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(len2 > 0.0f)) {
    q[0] = q[1] = q[2] = 0.0f;
    q[3] = 1.0f;
    return;
  }
  const float inv = 1.0f / std::sqrt(len2);
  q[0] *= inv;
  q[1] *= inv;
  q[2] *= inv;
  q[3] *= inv;
}

// Whether slerp between keys whose |dot| is abs_dot is a normalised lerp (see kNlerpMinDot).
inline bool slerp_is_lerp(float abs_dot) { return abs_dot > kNlerpMinDot; }

// The arc between two unit quaternions whose |dot| is abs_dot (half the rotation angle).
template <class F>
inline F slerp_arc(F abs_dot) {
  return lanes::acos_unit(abs_dot);
}

// Slerp's weights at u along an arc, for a float or four lanes: sin((1 - u) arc) and sin(u arc),
// without the common 1 / sin(arc) (normalising the blend removes any common factor, and the
// division was the longest step of a latency-bound chain).
template <class F>
inline void slerp_weights(F u, F arc, F& w0, F& w1) {
  w0 = lanes::sin_half_pi((1.0f - u) * arc);
  w1 = lanes::sin_half_pi(u * arc);
}

// Shortest-path spherical interpolation from a to b at u in [0, 1], as glTF LINEAR specifies for
// rotations; a and b (x, y, z, w) need not be exactly unit, the result is.
inline void slerp_shortest_xyzw(const float* a, const float* b, float u, float* out) {
  float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  float sign = 1.0f;
  if (d < 0.0f) {  // q and -q are the same rotation; -b is the one within 90 degrees of a
    d = -d;
    sign = -1.0f;
  }
  float w0;
  float w1;
  if (slerp_is_lerp(d)) {
    w0 = 1.0f - u;
    w1 = u;
  } else {
    slerp_weights(u, slerp_arc(d), w0, w1);
  }
  w1 *= sign;
  out[0] = w0 * a[0] + w1 * b[0];
  out[1] = w0 * a[1] + w1 * b[1];
  out[2] = w0 * a[2] + w1 * b[2];
  out[3] = w0 * a[3] + w1 * b[3];
  normalize_xyzw(out);
}

// The same on GLM quaternions.
glm::quat slerp_shortest(const glm::quat& a, const glm::quat& b, float u);

// The angle (radians, 0..pi) of the rotation that takes a to b: 2 atan2(|v|, |w|) of conj(a) * b
// in double. atan2 keeps every digit near 0, where 2 acos |dot| loses half of them (acos's slope
// is infinite at 1), and near pi alike. a and b need not be unit (they are normalised first); a zero
// quaternion gives 0.
double quat_angle_rad(const glm::dquat& a, const glm::dquat& b);
double quat_angle_rad(const glm::quat& a, const glm::quat& b);
// The same on glTF's order (x, y, z, w).
double quat_angle_rad(const float* a_xyzw, const float* b_xyzw);

}  // namespace anim
