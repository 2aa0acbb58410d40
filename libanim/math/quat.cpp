// The one slerp on GLM quaternions and the one angle between rotations (see quat.h).
#include "libanim/math/quat.h"

namespace anim {

glm::quat slerp_shortest(const glm::quat& a, const glm::quat& b, float u) {
  const float xa[4] = {a.x, a.y, a.z, a.w};
  const float xb[4] = {b.x, b.y, b.z, b.w};
  float out[4];
  slerp_shortest_xyzw(xa, xb, u, out);
  return glm::quat(out[3], out[0], out[1], out[2]);
}

double quat_angle_rad(const glm::dquat& a, const glm::dquat& b) {
  const double na = glm::length(a);
  const double nb = glm::length(b);
  if (!(na > 0.0 && nb > 0.0)) return 0.0;
  const glm::dquat r = glm::conjugate(a / na) * (b / nb);
  const double v = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  return 2.0 * std::atan2(v, std::abs(r.w));
}

double quat_angle_rad(const glm::quat& a, const glm::quat& b) { return quat_angle_rad(glm::dquat(a), glm::dquat(b)); }

double quat_angle_rad(const float* a_xyzw, const float* b_xyzw) {
  return quat_angle_rad(glm::dquat(a_xyzw[3], a_xyzw[0], a_xyzw[1], a_xyzw[2]),
                        glm::dquat(b_xyzw[3], b_xyzw[0], b_xyzw[1], b_xyzw[2]));
}

}  // namespace anim
