// anim-error: how far another file's animations move the nodes from an original's, in world space.
// The measure behind bench/compress_peers.sh: both files are read by the tools' own loader
// (tools/common: URI policy, Draco, validation at load), every animation of ORIGINAL is matched in
// OTHER by name (else index), every node by name (else by its place in the hierarchy and its local
// transform, see match_nodes), and both are sampled at --hz with libanim's sampler and FK
// (gltf/scene_pose). Printed as JSON on stdout:
//   {"model_size", "hz", "distance", "nodes", "nodes_matched", "nodes_unmatched": [names],
//    "nodes_added", "bytes_original", "bytes_other", "animations": [{"index", "other_index", "name",
//    "duration_s", "samples", "bytes_original", "bytes_other", "max_error", "max_error_relative",
//    "worst_node", "worst_time_s", "far_error", "far_error_relative"}], "max_error",
//    "max_error_relative", "far_error", "far_error_relative"}
// max_error: the largest distance between a node's world origin in ORIGINAL and in OTHER at any
// sample; far_error: the same for the points `distance` away from the origin along the node's six
// world axis directions (scale removed), which shows rotation errors on leaf joints that no origin
// moves with. model_size: ORIGINAL's, as anim-compress takes it (gltf/scene_io.h model_size: the
// diagonal of the box around every node's rest origin and every mesh's bounds). Animation bytes: count x element size
// of the distinct accessors used as a sampler input or output (an accessor shared by samplers counted once).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "tools/common/tool.h"

namespace {

using namespace anim;

// Samples per animation are bounded: a 10-hour clip at 240 Hz is refused rather than ground through.
constexpr double kMaxSamples = 1e7;

std::size_t component_bytes(int component_type) {
  switch (component_type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    default:
      return 4;  // 5125, 5126 (parse_document validated the type)
  }
}

std::size_t type_components(const std::string& type) {
  static const std::map<std::string, std::size_t> kComponents = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                                 {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
  const auto it = kComponents.find(type);
  return it == kComponents.end() ? 0 : it->second;
}

std::size_t accessor_bytes(const Document& doc, int index) {
  const Json& a = doc.json["accessors"][static_cast<std::size_t>(index)];
  return a.value("count", std::size_t{0}) * type_components(a.value("type", std::string())) *
         component_bytes(a.value("componentType", 5126));
}

// The distinct sampler accessors of the given animations (all of them when `only` is -1).
std::set<int> sampler_accessors(const Document& doc, int only) {
  std::set<int> used;
  if (!doc.json.contains("animations")) return used;
  const Json& animations = doc.json["animations"];
  for (std::size_t a = 0; a < animations.size(); ++a) {
    if (only >= 0 && static_cast<int>(a) != only) continue;
    for (const Json& s : animations[a].value("samplers", Json::array())) {
      used.insert(s.value("input", -1));
      used.insert(s.value("output", -1));
    }
  }
  used.erase(-1);
  return used;
}

std::size_t animation_bytes(const Document& doc, int only) {
  std::size_t total = 0;
  for (const int index : sampler_accessors(doc, only)) total += accessor_bytes(doc, index);
  return total;
}

std::string animation_name(const Document& doc, int index) {
  return doc.json["animations"][static_cast<std::size_t>(index)].value("name", std::string());
}

// OTHER's animation for ORIGINAL's animation `index`: the only one with the same non-empty name,
// else the same index; -1 when neither exists.
int match_animation(const Document& original, const Document& other, int index) {
  const std::string name = animation_name(original, index);
  const int count = static_cast<int>(count_of(other.json, "animations"));
  if (!name.empty()) {
    int found = -1;
    for (int i = 0; i < count; ++i)
      if (animation_name(other, i) == name) found = found == -1 ? i : -2;
    if (found >= 0) return found;
  }
  return index < count ? index : -1;
}

bool same_matrix(const glm::mat4& a, const glm::mat4& b) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::abs(a[c][r] - b[c][r]) > 1e-5f * (1.0f + std::abs(a[c][r]))) return false;
  return true;
}

// OTHER's node for each of ORIGINAL's nodes (-1: none). First the node with the same name where that
// name is unique in both files. Then, parents before children, an unmatched node takes the first free
// node of OTHER under its parent's match (or among OTHER's roots) with the same name and the same local
// matrix: gltfpack renumbers nodes and adds unnamed ones (mesh nodes with a dequantization transform),
// so unnamed nodes cannot be matched by index.
std::vector<int> match_nodes(const Document& original, const NodeTree& a_tree, const Document& other,
                             const NodeTree& b_tree) {
  const std::size_t n = a_tree.parents.size(), m = b_tree.parents.size();
  std::map<std::string, std::vector<int>> in_original, in_other;
  for (std::size_t i = 0; i < n; ++i)
    in_original[node_name(original, static_cast<int>(i))].push_back(static_cast<int>(i));
  for (std::size_t i = 0; i < m; ++i) in_other[node_name(other, static_cast<int>(i))].push_back(static_cast<int>(i));
  std::vector<int> match(n, -1);
  std::vector<bool> taken(m, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string name = node_name(original, static_cast<int>(i));
    const auto it = in_other.find(name);
    if (!name.empty() && in_original[name].size() == 1 && it != in_other.end() && it->second.size() == 1) {
      match[i] = it->second.front();
      taken[static_cast<std::size_t>(match[i])] = true;
    }
  }
  // Parents before children: a node's depth orders it (the tree has no cycles: read_node_tree checked).
  std::vector<std::pair<int, std::size_t>> by_depth;
  for (std::size_t i = 0; i < n; ++i) {
    int depth = 0;
    for (int p = a_tree.parents[i]; p >= 0; p = a_tree.parents[static_cast<std::size_t>(p)]) ++depth;
    by_depth.emplace_back(depth, i);
  }
  std::sort(by_depth.begin(), by_depth.end());
  for (const auto& [depth, i] : by_depth) {
    if (match[i] >= 0) continue;
    const int parent = a_tree.parents[i];
    if (parent >= 0 && match[static_cast<std::size_t>(parent)] < 0) continue;
    const int other_parent = parent >= 0 ? match[static_cast<std::size_t>(parent)] : -1;
    const std::string name = node_name(original, static_cast<int>(i));
    for (std::size_t j = 0; j < m; ++j) {
      if (taken[j] || b_tree.parents[j] != other_parent || node_name(other, static_cast<int>(j)) != name ||
          !same_matrix(a_tree.local_matrix[i], b_tree.local_matrix[j]))
        continue;
      match[i] = static_cast<int>(j);
      taken[j] = true;
      break;
    }
  }
  return match;
}

// The six points `distance` away from the node's origin along its world axes (scale removed).
void far_points(const glm::mat4& m, float distance, glm::vec3 (&out)[6]) {
  const glm::vec3 origin(m[3]);
  for (int axis = 0; axis < 3; ++axis) {
    glm::vec3 direction(m[axis]);
    const float length = glm::length(direction);
    direction = length > 0.0f ? direction / length : glm::vec3(0.0f);
    out[2 * axis] = origin + distance * direction;
    out[2 * axis + 1] = origin - distance * direction;
  }
}

struct Measured {
  double max_error = 0, far_error = 0, worst_time_s = 0;
  int worst_node = -1;
  std::size_t samples = 0;
};

Result<Measured> measure(const NodeTree& a_tree, const Clip& a, const NodeTree& b_tree, const Clip* b,
                         const std::vector<int>& match, double hz, float distance) {
  const double end_s = std::max(0.0f, a.end_s());
  const double steps = std::ceil(end_s * hz);
  if (steps > kMaxSamples)
    return usage_error("animation '" + a.name + "' lasts " + std::to_string(end_s) + " s: " + std::to_string(steps) +
                       " samples at --hz exceed the limit of 1e7");
  Measured m;
  const auto last = static_cast<std::size_t>(steps);
  for (std::size_t k = 0; k <= last; ++k) {
    const float t = static_cast<float>(std::min(end_s, static_cast<double>(k) / hz));
    const ScenePose pa = pose_scene(a_tree, &a, t);
    const ScenePose pb = pose_scene(b_tree, b, t);
    for (std::size_t n = 0; n < match.size(); ++n) {
      if (match[n] < 0) continue;
      const glm::mat4& wa = pa.world[n];
      const glm::mat4& wb = pb.world[static_cast<std::size_t>(match[n])];
      const double error = glm::length(glm::vec3(wa[3]) - glm::vec3(wb[3]));
      if (error > m.max_error) {
        m.max_error = error;
        m.worst_node = static_cast<int>(n);
        m.worst_time_s = t;
      }
      glm::vec3 fa[6], fb[6];
      far_points(wa, distance, fa);
      far_points(wb, distance, fb);
      for (int i = 0; i < 6; ++i) m.far_error = std::max(m.far_error, static_cast<double>(glm::length(fa[i] - fb[i])));
    }
    ++m.samples;
  }
  return m;
}

Result<Json> compare(const tools::Context& ctx, const std::string& other_path, double hz,
                     std::optional<double> distance_option) {
  ANIM_TRY_ASSIGN(const Document original, ctx.read_input());
  ANIM_TRY_ASSIGN(const Document other, ctx.read_other(other_path));
  ANIM_TRY_ASSIGN(const NodeTree a_tree, read_node_tree(original));
  auto b_tree = read_node_tree(other);
  if (!b_tree) return in_file(b_tree.error(), other_path);
  const std::vector<int> match = match_nodes(original, a_tree, other, *b_tree);
  const double size = model_size(original, a_tree);
  const auto distance = static_cast<float>(distance_option.value_or(0.1 * size));
  const double relative = size > 0 ? 1.0 / size : 0.0;

  Json out = Json::object();
  out["model_size"] = size;
  out["hz"] = hz;
  out["distance"] = distance;
  out["nodes"] = match.size();
  Json unmatched = Json::array();
  std::set<int> matched_other;
  for (std::size_t n = 0; n < match.size(); ++n) {
    if (match[n] < 0)
      unmatched.push_back(node_name(original, static_cast<int>(n)));
    else
      matched_other.insert(match[n]);
  }
  out["nodes_matched"] = matched_other.size();
  out["nodes_unmatched"] = unmatched;
  out["nodes_added"] = count_of(other.json, "nodes") - matched_other.size();
  out["bytes_original"] = animation_bytes(original, -1);
  out["bytes_other"] = animation_bytes(other, -1);

  Json animations = Json::array();
  double max_error = 0, far_error = 0;
  const int count = static_cast<int>(count_of(original.json, "animations"));
  for (int i = 0; i < count; ++i) {
    ANIM_TRY_ASSIGN(const Clip a, read_clip(original, i));
    const int j = match_animation(original, other, i);
    Clip b;
    if (j >= 0) {
      auto read = read_clip(other, j);
      if (!read) return in_file(read.error(), other_path);
      b = std::move(*read);
    }
    // A missing animation compares against OTHER's rest pose: the error says what was lost.
    ANIM_TRY_ASSIGN(const Measured m, measure(a_tree, a, *b_tree, j >= 0 ? &b : nullptr, match, hz, distance));
    Json entry = Json::object();
    entry["index"] = i;
    entry["other_index"] = j;
    entry["name"] = a.name;
    entry["duration_s"] = a.end_s();
    entry["samples"] = m.samples;
    entry["bytes_original"] = animation_bytes(original, i);
    entry["bytes_other"] = j >= 0 ? animation_bytes(other, j) : 0;
    entry["max_error"] = m.max_error;
    entry["max_error_relative"] = m.max_error * relative;
    entry["worst_node"] = m.worst_node >= 0 ? node_name(original, m.worst_node) : std::string();
    entry["worst_time_s"] = m.worst_time_s;
    entry["far_error"] = m.far_error;
    entry["far_error_relative"] = m.far_error * relative;
    animations.push_back(entry);
    max_error = std::max(max_error, m.max_error);
    far_error = std::max(far_error, m.far_error);
  }
  out["animations"] = animations;
  out["max_error"] = max_error;
  out["max_error_relative"] = max_error * relative;
  out["far_error"] = far_error;
  out["far_error_relative"] = far_error * relative;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  static const tools::ToolInfo info{"anim-error", "World-space error of OTHER's animations against ORIGINAL's.", "",
                                    "anim-error Fox.glb Fox.compressed.glb"};
  CLI::App app{info.summary, info.name};
  std::string original_path, other_path;
  double hz = 240;
  std::optional<double> distance;
  app.add_option("ORIGINAL", original_path, "the reference file (.gltf or .glb)")->required();
  app.add_option("OTHER", other_path, "the file to measure against it")->required();
  app.add_option("--hz", hz, "samples per second of animation")->capture_default_str()->check(CLI::Range(1.0, 1e5));
  app.add_option("--distance", distance, "far-point distance in the file's units (default: 0.1 of the model size)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  tools::IoOptions io;
  io.input = original_path;
  io.inputs = {original_path};
  const tools::Context ctx(info, io);
  const auto result = compare(ctx, other_path, hz, distance);
  if (!result) {
    const Error& e = result.error();
    std::fprintf(stderr, "anim-error: error: %s: %s%s%s\n", e.file.empty() ? original_path.c_str() : e.file.c_str(),
                 e.pointer.c_str(), e.pointer.empty() ? "" : ": ", e.message.c_str());
    return static_cast<int>(e.code);
  }
  std::printf("%s\n", result->dump(1).c_str());
  return 0;
}
