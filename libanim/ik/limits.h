// Joint limits (the paper's "bend limits"): a box of Euler angles around the joint's rest rotation.
// Invariant of a JointLimit: -pi <= min_rad <= max_rad <= pi per axis, and the Y range lies in
// [-pi/2, pi/2], so that every rotation has one decomposition the box test can use.
//
// The angles describe the joint's local rotation relative to its rest rotation:
//     local = rest * Rx(x) * Ry(y) * Rz(z)       (GLM order: Rz applies first)
// so (0, 0, 0) is the rest pose and a hinge is a box that is flat on two axes.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anim {

struct JointLimit {
  glm::quat rest{1.0f, 0.0f, 0.0f, 0.0f};  // the rotation the angles are measured from
  glm::vec3 min_rad{0.0f};
  glm::vec3 max_rad{0.0f};
};

// (x, y, z) with q = Rx(x) * Ry(y) * Rz(z); x, z in (-pi, pi], y in [-pi/2, pi/2].
glm::vec3 euler_xyz(const glm::quat& q);
// The inverse of euler_xyz.
glm::quat from_euler_xyz(const glm::vec3& angles_rad);

// Whether the local rotation lies within the limit, allowing `slack_rad` on every axis.
bool within_limit(const JointLimit& limit, const glm::quat& local_rotation, float slack_rad = 1e-4f);

// The rotation inside the box nearest per axis (circular distance) to the given one; a rotation
// already inside comes back unchanged.
glm::quat project_to_limit(const JointLimit& limit, const glm::quat& local_rotation);

}  // namespace anim
