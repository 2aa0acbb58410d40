// Bone transforms (translation, rotation quaternion, scale) and the paper's composition rule.
//
// Multiplication order, stated once for all of libanim: GLM's column-vector convention, so a
// matrix or quaternion product A*B applies B first, then A. The paper (FRS) writes the composition
// of a child transform 1 with its parent transform 2 as "R1 = R1*R2; T1 = T1 rotated by R2, then
// + T2", applying the left factor first; in GLM's order that is
//     rotation    = parent.rotation * child.rotation
//     translation = parent.rotation * (parent.scale * child.translation) + parent.translation
//     scale       = parent.scale * child.scale
// which equals glTF's node matrix product  M_parent * M_child  (M = T * R * S) whenever the
// parent's scale is uniform. With non-uniform scale a TRS cannot represent the product exactly;
// use to_matrix() and multiply matrices then (the skeleton's FK pass does).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anim {

struct Transform {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z
  glm::vec3 scale{1.0f};
};

// parent ∘ child, as documented above: the child's transform expressed in the parent's parent space.
Transform compose(const Transform& parent, const Transform& child);

// The inverse under compose (exact for uniform scale): compose(inverse(a), a) is the identity.
Transform inverse(const Transform& t);

// glTF's node matrix T * R * S.
glm::mat4 to_matrix(const Transform& t);

// Decomposes an affine matrix without shear into TRS (rotation normalised, positive w not enforced).
// A mirroring matrix (negative determinant) comes back with a negative x scale.
Transform from_matrix(const glm::mat4& m);

// Applies the transform to a point.
glm::vec3 transform_point(const Transform& t, const glm::vec3& p);

}  // namespace anim
