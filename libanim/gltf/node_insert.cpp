// insert_parent_node: the new node replaces the child in every list that names it as a child or root.
#include "libanim/gltf/node_insert.h"

namespace anim {
namespace {

// Replaces `from` by `to` in a JSON array of node indices; whether it was there.
bool replace_in(Json& list, int from, int to) {
  if (!list.is_array()) return false;
  bool found = false;
  for (Json& entry : list)
    if (entry.is_number_integer() && entry.get<int>() == from) {
      entry = to;
      found = true;
    }
  return found;
}

}  // namespace

int insert_parent_node(Document& doc, int child, const std::string& name) {
  Json& nodes = doc.json["nodes"];
  const int index = static_cast<int>(nodes.size());
  for (Json& node : nodes)
    if (node.contains("children")) replace_in(node["children"], child, index);
  if (doc.json.contains("scenes"))
    for (Json& scene : doc.json["scenes"])
      if (scene.contains("nodes")) replace_in(scene["nodes"], child, index);
  if (doc.json.contains("skins"))
    for (Json& skin : doc.json["skins"])
      if (skin.contains("skeleton") && skin["skeleton"].is_number_integer() && skin["skeleton"].get<int>() == child)
        skin["skeleton"] = index;
  Json node = Json::object();
  if (!name.empty()) node["name"] = name;
  node["children"] = Json::array({child});
  nodes.push_back(std::move(node));
  return index;
}

Json link_children(Json& nodes, std::span<const int> parents) {
  Json roots = Json::array();
  for (std::size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] < 0) {
      roots.push_back(i);
      continue;
    }
    Json& p = nodes[static_cast<std::size_t>(parents[i])];
    if (!p.contains("children")) p["children"] = Json::array();
    p["children"].push_back(i);
  }
  return roots;
}

}  // namespace anim
