// Turning a joint by a rotation in world, model, parent or local space.
#include "libanim/fk/fk.h"

#include "libanim/math/transform.h"

namespace anim {

const char* rotation_space_name(RotationSpace space) {
  switch (space) {
    case RotationSpace::kWorld: return "world";
    case RotationSpace::kModel: return "model";
    case RotationSpace::kParent: return "parent";
    case RotationSpace::kLocal: return "local";
  }
  return "world";
}

std::optional<RotationSpace> parse_rotation_space(const std::string& text) {
  for (const RotationSpace s : {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent, RotationSpace::kLocal})
    if (text == rotation_space_name(s)) return s;
  return std::nullopt;
}

glm::quat rotation_in_parent_space(const glm::quat& rotation, RotationSpace space, const JointFrames& frames,
                                   const glm::quat& local_rotation) {
  switch (space) {
    case RotationSpace::kWorld:
      return glm::normalize(glm::inverse(frames.parent_world) * rotation * frames.parent_world);
    case RotationSpace::kModel: {
      const glm::quat world = frames.model_world * rotation * glm::inverse(frames.model_world);
      return glm::normalize(glm::inverse(frames.parent_world) * world * frames.parent_world);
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
