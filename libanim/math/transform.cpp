// Transform composition, inversion and matrix conversion (see transform.h).
#include "libanim/math/transform.h"

#include <cassert>
#include <cmath>

namespace anim {

Transform compose(const Transform& parent, const Transform& child) {
  Transform out;
  out.rotation = parent.rotation * child.rotation;
  out.translation = parent.rotation * (parent.scale * child.translation) + parent.translation;
  out.scale = parent.scale * child.scale;
  return out;
}

Transform inverse(const Transform& t) {
  assert(t.scale.x != 0.0f && t.scale.y != 0.0f && t.scale.z != 0.0f && "inverse of a zero scale");
  Transform out;
  out.rotation = glm::conjugate(t.rotation);
  out.scale = 1.0f / t.scale;
  // Chosen so that compose(out, t).translation cancels: out.rotation * (out.scale * t.translation) + out.translation ==
  // 0.
  out.translation = -(out.rotation * (out.scale * t.translation));
  return out;
}

glm::mat4 to_matrix(const Transform& t) {
  // Built directly rather than as translate * mat4_cast * scale: this runs once per bone per frame.
  const glm::mat3 r = glm::mat3_cast(t.rotation);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(r[0] * t.scale.x, 0.0f);
  m[1] = glm::vec4(r[1] * t.scale.y, 0.0f);
  m[2] = glm::vec4(r[2] * t.scale.z, 0.0f);
  m[3] = glm::vec4(t.translation, 1.0f);
  return m;
}

Transform from_matrix(const glm::mat4& m) {
  Transform out;
  out.translation = glm::vec3(m[3]);
  glm::vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  out.scale = glm::vec3(glm::length(c0), glm::length(c1), glm::length(c2));
  assert(out.scale.x > 0.0f && out.scale.y > 0.0f && out.scale.z > 0.0f && "from_matrix of a singular matrix");
  c0 /= out.scale.x;
  c1 /= out.scale.y;
  c2 /= out.scale.z;
  // A mirroring matrix has no rotation quaternion; fold the reflection into the x scale so that
  // to_matrix(from_matrix(m)) still reproduces m.
  if (glm::dot(glm::cross(c0, c1), c2) < 0.0f) {
    out.scale.x = -out.scale.x;
    c0 = -c0;
  }
  out.rotation = glm::normalize(glm::quat_cast(glm::mat3(c0, c1, c2)));
  return out;
}

glm::vec3 transform_point(const Transform& t, const glm::vec3& p) { return t.rotation * (t.scale * p) + t.translation; }

}  // namespace anim
