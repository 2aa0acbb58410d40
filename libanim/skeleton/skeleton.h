// A skeleton: a tree of bones with rest (local) transforms, and its local-to-model matrices (fk/local_to_world).
// Invariant: bones are stored parent before child (parents[i] < i), so one forward pass computes
// every model-space transform.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/result.h"
#include "libanim/math/transform.h"

namespace anim {

struct Skeleton {
  std::vector<int> parents;           // -1 for a root; parents[i] < i
  std::vector<std::string> names;     // bone names (may be empty strings)
  std::vector<int> nodes;             // glTF node index of each bone, -1 if not from glTF
  std::vector<Transform> rest_local;  // rest pose, relative to the parent bone
  glm::mat4 root_parent{1.0f};        // model space of the roots: the world matrix of their parent node

  std::size_t size() const { return parents.size(); }
  // Index of the bone with this name, -1 if none. The first match if names repeat; an empty name
  // never matches (it means "unnamed").
  int find(const std::string& name) const;
};

// Builds a skeleton from bones given in any order: sorts them parent before child, and remaps
// parents, names, nodes and rest_local to match. The order is stable: among the bones whose parent
// is already placed, the lowest original index goes next, so sorted input comes back unchanged.
// `nodes` may be empty (every bone gets -1).
// Errors (kBadInput): size mismatch, a parent index out of range, a bone its own parent, a cycle.
Result<Skeleton> make_skeleton(std::vector<int> parents, std::vector<std::string> names,
                               std::vector<Transform> rest_local, std::vector<int> nodes = {});

// Model-space matrices of every bone for the given local pose (size() transforms):
// model[i] = model[parent] * to_matrix(local[i]), roots taking the identity as parent. root_parent is
// not applied: world = root_parent * model. Does not allocate when model already has size() entries.
void local_to_model(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<glm::mat4>& model);

// Distance from each bone's origin to its parent's origin in the rest pose, model space (0 for roots).
std::vector<float> bone_lengths(const Skeleton& skeleton);

}  // namespace anim
