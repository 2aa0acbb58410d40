// The glTF node hierarchy read into transforms and skeletons.
#include "libanim/gltf/scene_io.h"

#include <cmath>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/validate.h"

namespace anim {
namespace {

Error bad(std::string message, std::string pointer) {
  return make_error(ErrorCode::kBadInput, std::move(message), std::move(pointer));
}

Result<std::vector<float>> number_array(const Json& node, const char* key, std::size_t size, const std::string& where) {
  const Json& a = node[key];
  if (!a.is_array() || a.size() != size)
    return bad(std::string("'") + key + "' must be an array of " + std::to_string(size) + " numbers",
               where + "/" + key);
  std::vector<float> out(size);
  for (std::size_t i = 0; i < size; ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
      return bad(std::string("'") + key + "' holds a value that is not a finite number",
                 where + "/" + key + "/" + std::to_string(i));
    out[i] = a[i].get<float>();
  }
  return out;
}

}  // namespace

Result<NodeTree> read_node_tree(const Document& doc) {
  const std::size_t n = count_of(doc.json, "nodes");
  NodeTree tree;
  // Children in range, one parent each, no cycle: checked in linear time (validate_structure.cpp).
  auto parents = node_parents(doc.json);
  if (!parents) return parents.error();
  tree.parents = std::move(*parents);
  tree.local.resize(n);
  tree.local_matrix.assign(n, glm::mat4(1.0f));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("nodes", i);
    const Json& node = doc.json["nodes"][i];
    if (!node.is_object()) return bad("a node must be an object", where);
    if (node.contains("matrix")) {
      auto m = number_array(node, "matrix", 16, where);
      if (!m) return m.error();
      glm::mat4 mat;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) mat[c][r] = (*m)[c * 4 + r];
      tree.local_matrix[i] = mat;
      tree.local[i] = from_matrix(mat);
    } else {
      Transform& t = tree.local[i];
      if (node.contains("translation")) {
        auto v = number_array(node, "translation", 3, where);
        if (!v) return v.error();
        t.translation = glm::vec3((*v)[0], (*v)[1], (*v)[2]);
      }
      if (node.contains("rotation")) {
        auto v = number_array(node, "rotation", 4, where);
        if (!v) return v.error();
        t.rotation = glm::quat((*v)[3], (*v)[0], (*v)[1], (*v)[2]);
      }
      if (node.contains("scale")) {
        auto v = number_array(node, "scale", 3, where);
        if (!v) return v.error();
        t.scale = glm::vec3((*v)[0], (*v)[1], (*v)[2]);
      }
      tree.local_matrix[i] = to_matrix(t);
    }
  }
  return tree;
}

namespace {

// Grows [lo, hi] by the POSITION bounds of mesh `mesh`'s primitives placed by `to_world`.
void add_mesh_bounds(const Document& doc, std::size_t mesh, const glm::mat4& to_world, glm::vec3& lo, glm::vec3& hi) {
  const Json& meshes = doc.json["meshes"];
  if (!meshes.is_array() || mesh >= meshes.size() || !meshes[mesh].is_object()) return;
  const auto primitives = meshes[mesh].find("primitives");
  if (primitives == meshes[mesh].end() || !primitives->is_array()) return;
  const std::size_t accessors = count_of(doc.json, "accessors");
  for (const Json& primitive : *primitives) {
    if (!primitive.is_object() || !primitive.contains("attributes")) continue;
    const Json& attributes = primitive["attributes"];
    if (!attributes.is_object() || !attributes.contains("POSITION") || !attributes["POSITION"].is_number_unsigned())
      continue;
    const std::size_t index = attributes["POSITION"].get<std::size_t>();
    if (index >= accessors) continue;
    const Json& accessor = doc.json["accessors"][index];
    const auto read3 = [&](const char* key, glm::vec3& out) {
      if (!accessor.is_object() || !accessor.contains(key) || !accessor[key].is_array() || accessor[key].size() != 3)
        return false;
      for (int c = 0; c < 3; ++c) {
        const Json& v = accessor[key][c];
        if (!v.is_number() || !std::isfinite(v.get<double>())) return false;
        out[c] = v.get<float>();
      }
      return true;
    };
    glm::vec3 a, b;
    if (!read3("min", a) || !read3("max", b)) continue;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::vec3 p((corner & 1) ? b.x : a.x, (corner & 2) ? b.y : a.y, (corner & 4) ? b.z : a.z);
      const glm::vec3 w(to_world * glm::vec4(p, 1.0f));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
  }
}

}  // namespace

double model_size(const Document& doc, const NodeTree& tree) {
  const std::vector<glm::mat4> world = world_matrices(tree);
  if (world.empty()) return 1.0;
  glm::vec3 lo(world[0][3]), hi(world[0][3]);
  for (std::size_t i = 0; i < world.size(); ++i) {
    lo = glm::min(lo, glm::vec3(world[i][3]));
    hi = glm::max(hi, glm::vec3(world[i][3]));
    const Json& node = doc.json["nodes"][i];
    if (!node.is_object() || !node.contains("mesh") || !node["mesh"].is_number_unsigned()) continue;
    // glTF ignores a skinned mesh node's transform: the joints place the vertices.
    const glm::mat4 to_world = node.contains("skin") ? glm::mat4(1.0f) : world[i];
    add_mesh_bounds(doc, node["mesh"].get<std::size_t>(), to_world, lo, hi);
  }
  const double size = glm::length(glm::dvec3(hi) - glm::dvec3(lo));
  return std::isfinite(size) && size > 0 ? size : 1.0;
}

std::vector<glm::mat4> world_matrices(const NodeTree& tree) {
  std::vector<glm::mat4> world;
  local_to_world(tree.parents, tree.local_matrix, world);
  return world;
}

Pose rest_pose(const NodeTree& tree) {
  Pose pose;
  pose.local = tree.local;
  return pose;
}

namespace {

Result<Skeleton> skeleton_of_nodes(const Document& doc, const NodeTree& tree, const std::vector<int>& nodes,
                                   const std::string& where) {
  std::vector<int> bone_of(tree.parents.size(), -1);
  for (std::size_t b = 0; b < nodes.size(); ++b) {
    if (bone_of[nodes[b]] >= 0) return bad("node " + std::to_string(nodes[b]) + " is listed twice", where);
    bone_of[nodes[b]] = static_cast<int>(b);
  }
  std::vector<int> parents(nodes.size(), -1);
  std::vector<std::string> names(nodes.size());
  std::vector<Transform> rest(nodes.size());
  const auto world = world_matrices(tree);
  glm::mat4 root_parent(1.0f);
  bool root_seen = false;
  for (std::size_t b = 0; b < nodes.size(); ++b) {
    const int node = nodes[b];
    names[b] = node_name(doc, node);
    // Nearest ancestor that is a bone; the nodes in between fold into this bone's rest transform.
    glm::mat4 between = tree.local_matrix[node];
    int p = tree.parents[node];
    while (p >= 0 && bone_of[p] < 0) {
      between = tree.local_matrix[p] * between;
      p = tree.parents[p];
    }
    if (p >= 0) {
      parents[b] = bone_of[p];
      rest[b] = p == tree.parents[node] ? tree.local[node] : from_matrix(between);
    } else {
      // Model space is the frame of the first root's parent; a root under another parent gets the
      // transform between the two folded into its rest transform, so its world matrix is kept.
      const glm::mat4 parent_world = tree.parents[node] >= 0 ? world[tree.parents[node]] : glm::mat4(1.0f);
      if (!root_seen) {
        root_parent = parent_world;
        rest[b] = tree.local[node];
      } else {
        rest[b] = parent_world == root_parent
                      ? tree.local[node]
                      : from_matrix(glm::inverse(root_parent) * parent_world * tree.local_matrix[node]);
      }
      root_seen = true;
    }
  }
  auto skeleton = make_skeleton(std::move(parents), std::move(names), std::move(rest), nodes);
  if (!skeleton) return make_error(skeleton.error().code, skeleton.error().message, where);
  skeleton->root_parent = root_parent;
  return skeleton;
}

}  // namespace

Result<Skeleton> skeleton_from_skin(const Document& doc, const NodeTree& tree, int index) {
  const std::string where = pointer_to("skins", index);
  const Json& skin = doc.json["skins"][index];
  if (!skin.is_object() || !skin.contains("joints") || !skin["joints"].is_array() || skin["joints"].empty())
    return bad("a skin needs a non-empty 'joints' array", where);
  std::vector<int> nodes;
  for (std::size_t k = 0; k < skin["joints"].size(); ++k) {
    const Json& j = skin["joints"][k];
    if (!j.is_number_integer() || j.get<long long>() < 0 || j.get<std::size_t>() >= tree.parents.size())
      return bad("joint is not a node of this file", where + "/joints/" + std::to_string(k));
    nodes.push_back(j.get<int>());
  }
  return skeleton_of_nodes(doc, tree, nodes, where + "/joints");
}

Result<Skeleton> skeleton_from_subtree(const Document& doc, const NodeTree& tree, int root) {
  std::vector<int> nodes;
  std::vector<std::vector<int>> children(tree.parents.size());
  for (std::size_t i = 0; i < tree.parents.size(); ++i)
    if (tree.parents[i] >= 0) children[tree.parents[i]].push_back(static_cast<int>(i));
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    nodes.push_back(n);
    for (auto it = children[n].rbegin(); it != children[n].rend(); ++it) stack.push_back(*it);
  }
  return skeleton_of_nodes(doc, tree, nodes, pointer_to("nodes", root));
}

}  // namespace anim
