// Adding a node to the hierarchy as the new parent of an existing one, every reference kept right.
// Invariant: the new node is appended (no index changes), takes the child's place among its
// parent's children or the scenes' root nodes, and becomes the skeleton root of the skins whose
// skeleton was the child.
#pragma once

#include <span>
#include <string>

#include "libanim/gltf/document.h"

namespace anim {

// Inserts a node named `name`, with the identity transform, between `child` and its parent (or the
// scenes that list `child` as a root); returns its index. Precondition: `child` indexes a node and
// the hierarchy is valid (read_node_tree accepted it).
int insert_parent_node(Document& doc, int child, const std::string& name);

// Links new nodes into a tree: node i becomes a child of nodes[parents[i]] ("children" in index
// order); returns the roots (parents[i] < 0) in index order, for a scene's "nodes".
// Precondition: nodes and parents have one entry per node, each parent below nodes.size().
Json link_children(Json& nodes, std::span<const int> parents);

}  // namespace anim
