// The ground part of a transform: travel without the up component, and the twist about up.
#include "libanim/math/ground.h"

#include <cassert>
#include <cmath>

namespace anim {

glm::quat twist_about(const glm::quat& q, const glm::vec3& up) {
  assert(std::fabs(glm::length(up) - 1.0f) < 1e-4f);
  const glm::vec3 axis(q.x, q.y, q.z);
  const glm::vec3 along = glm::dot(axis, up) * up;
  glm::quat twist(q.w, along.x, along.y, along.z);
  const float length = glm::length(twist);
  if (!(length > 1e-9f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  twist = twist / length;
  return twist.w < 0 ? -twist : twist;
}

double twist_angle_rad(const glm::quat& twist, const glm::vec3& up) {
  const double s = glm::dot(glm::vec3(twist.x, twist.y, twist.z), up);
  return 2.0 * std::atan2(s, static_cast<double>(twist.w));
}

Transform ground_part(const Transform& t, const glm::vec3& up, GroundAxes axes, GroundYaw yaw) {
  Transform ground;
  ground.translation = axes == GroundAxes::kAll ? t.translation : t.translation - glm::dot(t.translation, up) * up;
  if (yaw == GroundYaw::kYes) ground.rotation = twist_about(t.rotation, up);
  return ground;
}

}  // namespace anim
