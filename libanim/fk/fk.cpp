// Turning a joint by a rotation in world, model, parent or local space.
#include "libanim/fk/fk.h"

#include "libanim/math/transform.h"

namespace anim {

const char* rotation_space_name(RotationSpace space) {
  switch (space) {
    case RotationSpace::kWorld:
      return "world";
    case RotationSpace::kModel:
      return "model";
    case RotationSpace::kParent:
      return "parent";
    case RotationSpace::kLocal:
      return "local";
  }
  return "world";
}

bool is_mirrored(const glm::mat4& m) { return glm::determinant(glm::mat3(m)) < 0.0f; }

glm::quat reflect_x(const glm::quat& q) { return glm::quat(q.w, q.x, -q.y, -q.z); }

JointFrames frames_of(const glm::mat4& parent_world, const glm::mat4& model_world) {
  JointFrames f;
  f.parent_world = rotation_of(parent_world);
  f.parent_mirrored = is_mirrored(parent_world);
  f.model_world = rotation_of(model_world);
  f.model_mirrored = is_mirrored(model_world);
  return f;
}

glm::quat rotation_in_parent_space(const glm::quat& rotation, RotationSpace space, const JointFrames& frames,
                                   const glm::quat& local_rotation) {
  // World to parent: F^-1 * Q * F with F = R * M^k (k = 1 when mirrored), see fk.h.
  auto world_to_parent = [&frames](const glm::quat& world) {
    const glm::quat q = glm::inverse(frames.parent_world) * world * frames.parent_world;
    return glm::normalize(frames.parent_mirrored ? reflect_x(q) : q);
  };
  switch (space) {
    case RotationSpace::kWorld:
      return world_to_parent(rotation);
    case RotationSpace::kModel: {
      // Model to world: F * Q * F^-1 = R * (M^k * Q * M^k) * R^-1.
      const glm::quat in_frame = frames.model_mirrored ? reflect_x(rotation) : rotation;
      return world_to_parent(frames.model_world * in_frame * glm::inverse(frames.model_world));
    }
    case RotationSpace::kParent:
      return rotation;
    case RotationSpace::kLocal:
      return glm::normalize(local_rotation * rotation * glm::inverse(local_rotation));
  }
  return rotation;
}

glm::quat turn_local(const glm::quat& local_rotation, const glm::quat& rotation, RotationSpace space,
                     const JointFrames& frames) {
  return glm::normalize(rotation_in_parent_space(rotation, space, frames, local_rotation) * local_rotation);
}

glm::quat rotation_of(const glm::mat4& m) {
  glm::quat q = from_matrix(m).rotation;
  return glm::normalize(q);
}

}  // namespace anim
