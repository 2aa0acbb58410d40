// The one local-to-world (FK) pass of libanim: world[k] = world[parent[k]] * local(k), roots
// local(k), over nodes listed parents first. The skeleton's model matrices, a pose's and a glTF
// node tree's world matrices and ScenePoser's per-frame update all run it.
// Invariant: the product is always world[parent] * local in that order of operands (the matrices
// are built from TRS, never composed as TRS: a TRS product is wrong under a non-uniform parent
// scale), so every caller gets the same bits for the same inputs.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/math/transform.h"

namespace anim {

// The nodes of a forest, every parent before its children (parents[k] = -1 for a root; any order
// of the input). Nodes are placed in index order, each after the ancestors not yet placed. A parent
// chain longer than the node count would be a cycle (validation at load refuses those); the walk
// stops there, so it stays bounded, and the node it stopped at comes first, as a root would.
std::vector<int> parents_first(const std::vector<int>& parents);

// The FK pass over `order` (parents first: parents_first's, the identity order of a skeleton, or a
// subset that holds every moving node's moving ancestors): world[k] for each k in order, from
// world[parent] and local(k) (a glm::mat4). Nodes outside `order` keep the world matrix they have.
template <class Order, class Local>
inline void local_to_world(const std::vector<int>& parents, const Order& order, Local local,
                           std::vector<glm::mat4>& world) {
  for (const auto node : order) {
    const std::size_t k = static_cast<std::size_t>(node);
    const int parent = parents[k];
    world[k] = parent >= 0 ? world[static_cast<std::size_t>(parent)] * local(k) : local(k);
  }
}

// World matrices of every node of a forest from local transforms (to_matrix) or matrices.
// `parents` may list nodes in any order. Does not allocate when world already has parents.size()
// entries and the parents are sorted (parents[k] < k).
void local_to_world(const std::vector<int>& parents, const std::vector<Transform>& local,
                    std::vector<glm::mat4>& world);
void local_to_world(const std::vector<int>& parents, const std::vector<glm::mat4>& local,
                    std::vector<glm::mat4>& world);

}  // namespace anim
