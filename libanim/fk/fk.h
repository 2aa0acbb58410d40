// Forward kinematics as the paper defines it: turning one joint by a rotation given in world, model,
// parent or local space, after first converting the rotation into the joint's parent space.
//
// A joint turns about its own origin: its local rotation changes, its translation does not, and its
// children (whose translations live in its frame) swing about it. The paper stores a bone relative to
// its parent and says "rotating a bone turns its translation and its rotation"; in glTF's hierarchy the
// children's translations are what turns, which the node tree does for us.
// Conversions are exact when the parent chain's scale is uniform, mirrored frames included; under
// non-uniform scale only the rotation part and the mirroring of the frames are used.
//
// Mirrored frames: a frame F whose linear part has a negative determinant is not a rotation, and
// its rotation part R alone describes it wrongly. Decomposed as F = R * M * s (M = diag(-1, 1, 1),
// the reflection from_matrix folds into the x scale; s > 0 for uniform scale), a world rotation Q
// seen in F's coordinates is F^-1 * Q * F = M * (R^-1 * Q * R) * M: conjugating a rotation by a
// reflection is still a proper rotation, with the same angle and the axis u turned into -M * u
// (axes are pseudovectors). As a quaternion (w, x, y, z) -> (w, x, -y, -z). Taking R alone turns
// the joint by -angle about the mirrored axis: the opposite way.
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

// Where the joint sits: the world rotation of its parent and of the model frame (both unit), and
// whether each of those frames is mirrored (negative determinant; see above).
struct JointFrames {
  glm::quat parent_world{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat model_world{1.0f, 0.0f, 0.0f, 0.0f};
  bool parent_mirrored = false;
  bool model_mirrored = false;
};

// The frames of a joint whose parent and model frame have these world matrices.
JointFrames frames_of(const glm::mat4& parent_world, const glm::mat4& model_world);

// Whether an affine matrix mirrors (its linear part has a negative determinant).
bool is_mirrored(const glm::mat4& m);

// M * q * M for M = diag(-1, 1, 1): the rotation q seen through the x reflection.
glm::quat reflect_x(const glm::quat& q);

// The same rotation expressed in the joint's parent space (for kLocal: conjugated by the local rotation).
glm::quat rotation_in_parent_space(const glm::quat& rotation, RotationSpace space, const JointFrames& frames,
                                   const glm::quat& local_rotation);

// The joint's new local rotation after turning by `rotation` given in `space`.
glm::quat turn_local(const glm::quat& local_rotation, const glm::quat& rotation, RotationSpace space,
                     const JointFrames& frames);

// The rotation part of an affine matrix (unit quaternion), scale and mirroring removed.
glm::quat rotation_of(const glm::mat4& m);

}  // namespace anim
