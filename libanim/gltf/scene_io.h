// The node hierarchy of a glTF document: local transforms, parents, world matrices, and skeletons
// built from skins or node subtrees.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/math/transform.h"
#include "libanim/sample/pose.h"
#include "libanim/skeleton/skeleton.h"

namespace anim {

struct NodeTree {
  std::vector<int> parents;             // -1 for scene roots
  std::vector<Transform> local;         // TRS of each node (a matrix decomposed)
  std::vector<glm::mat4> local_matrix;  // the node's own matrix (exact, as glTF defines it)
};

// Reads every node's parent and local transform. Errors: a child index out of range, a node with two
// parents, a cycle, a malformed matrix/translation/rotation/scale (each names the node).
Result<NodeTree> read_node_tree(const Document& doc);

// World matrix of every node in the rest pose (the nodes' own transforms).
std::vector<glm::mat4> world_matrices(const NodeTree& tree);

// The model's size: the diagonal of the box around every node's origin and every mesh's POSITION
// bounds (accessor min/max, placed by the node's world matrix; skinned meshes as bound, in the
// scene's space) in the rest pose, in the file's units; 1 when that box is a point (no extent to
// take a fraction of).
double model_size(const Document& doc, const NodeTree& tree);

// The rest pose of every node (node transforms as the file gives them), for apply_clip.
Pose rest_pose(const NodeTree& tree);

// The skeleton of skin `index`: its joints, each parented to its nearest ancestor joint (the local
// transform then spans the nodes between), roots' parent space = world matrix of their parent node.
Result<Skeleton> skeleton_from_skin(const Document& doc, const NodeTree& tree, int index);

// A skeleton of node `root` and all its descendants.
Result<Skeleton> skeleton_from_subtree(const Document& doc, const NodeTree& tree, int root);

}  // namespace anim
