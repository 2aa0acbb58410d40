// Node lookup by name or index, joint patterns, and the one way messages name a node.
#include "libanim/gltf/node_names.h"

#include "libanim/core/glob.h"
#include "libanim/gltf/animation_io.h"

namespace anim {
namespace {

bool some_node_named(const Document& doc, const std::string& name) {
  const std::size_t n = count_of(doc.json, "nodes");
  for (std::size_t i = 0; i < n; ++i)
    if (node_name(doc, static_cast<int>(i)) == name) return true;
  return false;
}

std::string not_an_index(const Document& doc, const std::string& text) {
  const std::size_t n = count_of(doc.json, "nodes");
  return " (and " + text + " is not a node index: " + std::to_string(n) + " node" + (n == 1 ? "" : "s") + ")";
}

}  // namespace

std::string node_label(int index, const std::string& name) {
  return name.empty() ? "node " + std::to_string(index) : "'" + name + "'";
}

std::string node_label(const Document& doc, int index) {
  return node_label(index, node_name(doc, index));  // node_name is "" out of range
}

std::optional<int> parse_node_index(const std::string& text) {
  // Nine digits always fit an int; no glTF file has a billion nodes.
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoi(text);
}

Result<int> find_node(const Document& doc, const std::string& text, const std::string& option) {
  const std::size_t n = count_of(doc.json, "nodes");
  if (!text.empty())
    for (std::size_t i = 0; i < n; ++i)
      if (node_name(doc, static_cast<int>(i)) == text) return static_cast<int>(i);
  const auto index = parse_node_index(text);
  if (index && static_cast<std::size_t>(*index) < n) return *index;
  return make_error(ErrorCode::kUsage, option + ": no node named '" + text + "'" + not_an_index(doc, text), "/nodes");
}

bool node_matches(const Document& doc, int node, const std::string& pattern) {
  if (node < 0 || static_cast<std::size_t>(node) >= count_of(doc.json, "nodes")) return false;
  if (glob_match(pattern, node_name(doc, node))) return true;
  const auto index = parse_node_index(pattern);
  return index && *index == node && !some_node_named(doc, pattern);
}

std::vector<int> match_nodes(const Document& doc, const std::string& pattern) {
  std::vector<int> out;
  const std::size_t n = count_of(doc.json, "nodes");
  for (std::size_t i = 0; i < n; ++i)
    if (node_matches(doc, static_cast<int>(i), pattern)) out.push_back(static_cast<int>(i));
  return out;
}

std::string no_node_matches(const Document& doc, const std::string& pattern, const std::string& noun) {
  return "no " + noun + " matches '" + pattern + "'" + not_an_index(doc, pattern);
}

}  // namespace anim
