// Euler-box joint limits: decomposition, containment and projection.
#include "libanim/ik/limits.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace anim {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float wrap(float a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

// The nearest point of [lo, hi] to a on the circle.
float clamp_circular(float a, float lo, float hi) {
  if (a >= lo && a <= hi) return a;
  const float to_lo = std::fabs(wrap(a - lo));
  const float to_hi = std::fabs(wrap(a - hi));
  return to_lo <= to_hi ? lo : hi;
}

}  // namespace

glm::vec3 euler_xyz(const glm::quat& q) {
  const glm::mat3 m = glm::mat3_cast(glm::normalize(q));
  // m[column][row]; for Rx(a) Ry(b) Rz(c): M02 = sin b, M12 = -sin a cos b, M22 = cos a cos b,
  // M01 = -cos b sin c, M00 = cos b cos c.
  const float sb = std::clamp(m[2][0], -1.0f, 1.0f);
  const float b = std::asin(sb);
  float a, c;
  if (std::fabs(sb) < 0.9999999f) {
    a = std::atan2(-m[2][1], m[2][2]);
    c = std::atan2(-m[1][0], m[0][0]);
  } else {
    // Gimbal lock: only a + c (or a - c) is defined; put it all in a.
    c = 0;
    a = std::atan2(m[1][2], m[1][1]);
  }
  return {a, b, c};
}

glm::quat from_euler_xyz(const glm::vec3& r) {
  return glm::angleAxis(r.x, glm::vec3(1, 0, 0)) * glm::angleAxis(r.y, glm::vec3(0, 1, 0)) *
         glm::angleAxis(r.z, glm::vec3(0, 0, 1));
}

bool within_limit(const JointLimit& limit, const glm::quat& local_rotation, float slack_rad) {
  const glm::vec3 e = euler_xyz(glm::inverse(limit.rest) * local_rotation);
  for (int i = 0; i < 3; ++i)
    if (e[i] < limit.min_rad[i] - slack_rad || e[i] > limit.max_rad[i] + slack_rad) return false;
  return true;
}

glm::quat project_to_limit(const JointLimit& limit, const glm::quat& local_rotation) {
  const glm::vec3 e = euler_xyz(glm::inverse(limit.rest) * local_rotation);
  glm::vec3 c;
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    c[i] = clamp_circular(e[i], limit.min_rad[i], limit.max_rad[i]);
    inside = inside && c[i] == e[i];
  }
  if (inside) return local_rotation;
  glm::quat r = glm::normalize(limit.rest * from_euler_xyz(c));
  // Keep the hemisphere of the input so that tracks stay continuous.
  if (glm::dot(r, local_rotation) < 0) r = -r;
  return r;
}

}  // namespace anim
