// Forward kinematics as the paper defines it: turning one joint by a rotation given in world, model,
// parent or local space, after first converting the rotation into the joint's parent space.
//
// A joint turns about its own origin: its local rotation changes, its translation does not, and its
// children (whose translations live in its frame) swing about it. The paper stores a bone relative to
// its parent and says "rotating a bone turns its translation and its rotation"; in glTF's hierarchy the
// children's translations are what turns, which the node tree does for us.
// Conversions are exact when the parent chain's scale is uniform; under non-uniform scale only the
// rotation part of the frames is used.
#pragma once

#include <optional>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anim {

enum class RotationSpace {
  kWorld,   // the scene's coordinates
  kModel,   // the frame the skeleton's root joint is defined in (the paper's model space)
  kParent,  // the joint's parent frame: the rotation premultiplies the local rotation
  kLocal,   // the joint's own frame: the rotation postmultiplies the local rotation
};

const char* rotation_space_name(RotationSpace space);
std::optional<RotationSpace> parse_rotation_space(const std::string& text);

// Where the joint sits: the world rotation of its parent and of the model frame (both unit).
struct JointFrames {
  glm::quat parent_world{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat model_world{1.0f, 0.0f, 0.0f, 0.0f};
};

// The same rotation expressed in the joint's parent space (for kLocal: conjugated by the local rotation).
glm::quat rotation_in_parent_space(const glm::quat& rotation, RotationSpace space, const JointFrames& frames,
                                   const glm::quat& local_rotation);

// The joint's new local rotation after turning by `rotation` given in `space`.
glm::quat turn_local(const glm::quat& local_rotation, const glm::quat& rotation, RotationSpace space,
                     const JointFrames& frames);

// The rotation part of an affine matrix (unit quaternion), scale and mirroring removed.
glm::quat rotation_of(const glm::mat4& m);

}  // namespace anim
