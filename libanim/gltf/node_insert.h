// Adding a node to the hierarchy as the new parent of an existing one, every reference kept right.
// Invariant: the new node is appended (no index changes), takes the child's place among its
// parent's children or the scenes' root nodes, and becomes the skeleton root of the skins whose
// skeleton was the child.
#pragma once

#include <string>

#include "libanim/gltf/document.h"

namespace anim {

// Inserts a node named `name`, with the identity transform, between `child` and its parent (or the
// scenes that list `child` as a root); returns its index. Precondition: `child` indexes a node and
// the hierarchy is valid (read_node_tree accepted it).
int insert_parent_node(Document& doc, int child, const std::string& name);

}  // namespace anim
