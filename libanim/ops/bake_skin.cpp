// The document-level skin bake: choose the nodes, read each mesh and skin once, pose the joints at
// every instant, run the skinning kernel, write the results as new meshes, then drop what the bake
// left unused (skins, weight channels).
#include "libanim/ops/bake_skin.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <thread>

#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/draco_mesh.h"
#include "libanim/gltf/primitive_write.h"
#include "libanim/gltf/prune.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/gltf/skinned_primitive.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

// More threads than this only cost memory on any machine the tools run on (each holds a frame).
constexpr int kMaxBakeThreads = 256;

std::string number_text(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// A byte count in decimal units, as --max-size reads them: "892 MB", "3.5 kB", "12 bytes".
std::string size_text(double bytes) {
  char text[64];
  if (bytes >= 1e9)
    std::snprintf(text, sizeof text, "%.3g GB", bytes / 1e9);
  else if (bytes >= 1e6)
    std::snprintf(text, sizeof text, "%.3g MB", bytes / 1e6);
  else if (bytes >= 1e3)
    std::snprintf(text, sizeof text, "%.3g kB", bytes / 1e3);
  else
    std::snprintf(text, sizeof text, "%.0f bytes", bytes);
  return text;
}

// What a refusal of too much --frames work suggests.
constexpr const char* kLessWork = "lower `fps`, bake a shorter `from_s`/`to_s` span or bake `time_s` instants";

Result<void> check_options(const BakeSkinOptions& o) {
  if (o.mode == BakeMode::kFrames) {
    if (!(std::isfinite(o.fps) && o.fps > 0 && o.fps <= 1000))
      return usage_error("`fps` must be a number in (0, 1000], not " + std::to_string(o.fps));
    if (o.time_s) return usage_error("`frames` bakes the whole animation: it cannot take `time_s`");
    if (o.draco)
      return usage_error(
          "`draco` cannot compress `frames` output (Draco reorders vertices, morph targets are not compressed)");
    if (o.max_size_bytes < 1 || o.max_size_bytes > kMaxBakeBytes)
      return usage_error("`max_size_bytes` must be 1 to " + std::to_string(kMaxBakeBytes) + " bytes (" +
                         size_text(double(kMaxBakeBytes)) + ", the most a bake may write), not " +
                         std::to_string(o.max_size_bytes));
  } else {
    // The options that shape a vertex animation mean nothing for one pose.
    if (o.from_s || o.to_s) return usage_error(std::string(o.from_s ? "`from_s`" : "`to_s`") + " needs `frames`");
    if (o.no_normals) return usage_error("`no_normals` needs `frames`");
  }
  for (const auto& [field, value] : {std::pair{"from_s", o.from_s}, std::pair{"to_s", o.to_s}})
    if (value && !std::isfinite(*value)) return usage_error(std::string("`") + field + "` must be a finite number");
  if (o.time_s && !std::isfinite(*o.time_s)) return usage_error("`time_s` must be a finite number");
  if (o.threads < 0 || o.threads > kMaxBakeThreads)
    return usage_error("`threads` must be 0 (all cores) to " + std::to_string(kMaxBakeThreads) + ", not " +
                       std::to_string(o.threads));
  return {};
}

// The options checked, with `animation` resolved where one is needed: `frames` and `time_s` left
// without one take the file's only animation (only_animation: kUsage listing them when there are
// several). The report names the animation as the input does, before the bake edits the document.
Result<BakeSkinOptions> checked_options(const Document& doc, const BakeSkinOptions& options, BakeSkinReport& report) {
  ANIM_TRY(check_options(options));
  BakeSkinOptions o = options;
  const bool needed = o.mode == BakeMode::kFrames || o.time_s;
  if (o.animation.empty() && needed) {
    ANIM_TRY_ASSIGN(const int only,
                    only_animation(doc, o.mode == BakeMode::kFrames
                                            ? "`frames` needs `animation` (the animation to bake)"
                                            : "`time_s` needs `animation` (without it the rest pose is baked)"));
    // By name when it has one: the bake looks it up again after its edits.
    const std::string name = doc.json["animations"][only].value("name", "");
    o.animation = name.empty() ? std::to_string(only) : name;
  }
  if (!o.animation.empty()) {
    ANIM_TRY_ASSIGN(report.animation, find_animation(doc, o.animation));
    report.animation_label = animation_label(doc, report.animation);
  }
  return o;
}

// One node to bake and everything its bake needs.
struct NodeBake {
  int node = -1;
  int mesh = -1;
  int skin = -1;                       // -1: a morph-only mesh (no skin): baked by its weights alone
  bool in_place = false;               // takes over the original mesh (every user of that mesh is baked)
  std::vector<Influences> influences;  // per primitive, normalised for this skin
  PrimitiveUse use() const { return skin >= 0 ? PrimitiveUse::kSkinned : PrimitiveUse::kMorphOnly; }
  std::pair<int, bool> mesh_key() const { return {mesh, skin >= 0}; }
};

// The nodes a bake chose, and what choosing them learnt about the document.
struct Selection {
  std::vector<NodeBake> bakes;
  std::vector<int> users;              // per mesh: nodes that use it
  std::string names;                   // every skinned or morphed mesh, for messages
  std::vector<char> skin_used_before;  // per skin: some mesh node used it before the bake
};

bool has_targets(const Json& mesh) {
  if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) return false;
  for (const Json& p : mesh["primitives"])
    if (p.is_object() && p.contains("targets") && p["targets"].is_array() && !p["targets"].empty()) return true;
  return false;
}

std::string mesh_name(const Json& mesh) {
  return mesh.is_object() && mesh.contains("name") && mesh["name"].is_string() ? mesh["name"].get<std::string>() : "";
}

// Node i, when it is one to bake (nullopt when not); a skinned or morphed mesh joins `s.names`.
Result<std::optional<NodeBake>> select_node(const Document& doc, const BakeSkinOptions& options, std::size_t i,
                                            Selection& s, BakeSkinReport& report) {
  const Json& node = doc.json["nodes"][i];
  if (!node.contains("mesh")) return std::optional<NodeBake>{};
  const std::string where = pointer_to("nodes", i);
  const std::size_t mesh_count = s.users.size();
  if (!node["mesh"].is_number_integer() || node["mesh"].get<long long>() < 0 ||
      node["mesh"].get<std::size_t>() >= mesh_count)
    return bad_input_error("mesh is not a mesh of this file", where + "/mesh");
  const int mesh = node["mesh"].get<int>();
  ++s.users[mesh];
  // A mesh with morph targets and no skin is baked by its weights alone.
  const bool skinned = node.contains("skin");
  if (!skinned && !has_targets(doc.json["meshes"][mesh])) return std::optional<NodeBake>{};
  if (skinned && (!node["skin"].is_number_integer() || node["skin"].get<long long>() < 0 ||
                  node["skin"].get<std::size_t>() >= s.skin_used_before.size()))
    return bad_input_error("skin is not a skin of this file", where + "/skin");
  const std::string name = mesh_name(doc.json["meshes"][mesh]);
  const std::string shown = name.empty() ? "#" + std::to_string(mesh) : "'" + name + "'";
  if (s.names.find(shown) == std::string::npos) s.names += (s.names.empty() ? "" : ", ") + shown;
  if (!options.mesh.empty() && name != options.mesh) return std::optional<NodeBake>{};
  if (!skinned && options.mode == BakeMode::kFrames) {
    // Its weights animation is already vertex animation that every viewer plays: kept.
    report.warnings.push_back({"mesh " + shown +
                                   " has morph targets and no skin: its weights animation is already "
                                   "vertex animation, so `frames` keeps it as it is",
                               where,
                               {}});
    return std::optional<NodeBake>{};
  }
  NodeBake b;
  b.node = static_cast<int>(i);
  b.mesh = mesh;
  b.skin = skinned ? node["skin"].get<int>() : -1;
  return std::optional<NodeBake>{std::move(b)};
}

// A baked node takes over its mesh when every user of that mesh is baked (the first such node).
void mark_in_place(Selection& s) {
  std::vector<int> baked_users(s.users.size(), 0);
  for (const NodeBake& b : s.bakes) ++baked_users[b.mesh];
  std::vector<char> taken(s.users.size(), 0);
  for (NodeBake& b : s.bakes)
    if (baked_users[b.mesh] == s.users[b.mesh] && !taken[b.mesh]) {
      b.in_place = true;
      taken[b.mesh] = 1;
    }
}

Result<Selection> select_nodes(const Document& doc, const BakeSkinOptions& options, BakeSkinReport& report) {
  const std::size_t node_count = count_of(doc.json, "nodes");
  Selection s;
  s.users.assign(count_of(doc.json, "meshes"), 0);
  s.skin_used_before.assign(count_of(doc.json, "skins"), 0);
  for (std::size_t i = 0; i < node_count; ++i) {
    ANIM_TRY_ASSIGN(std::optional<NodeBake> b, select_node(doc, options, i, s, report));
    if (b) s.bakes.push_back(std::move(*b));
  }
  if (s.names.empty())
    return unsupported_error("nothing to bake: no node has a skin or a mesh with morph targets", "/nodes");
  // Only skins the bake leaves unused are dropped, not those the input itself left unused.
  for (std::size_t i = 0; i < node_count; ++i)
    if (doc.json["nodes"][i].contains("mesh") && doc.json["nodes"][i].contains("skin"))
      s.skin_used_before[doc.json["nodes"][i]["skin"].get<std::size_t>()] = 1;  // range-checked above
  mark_in_place(s);
  return s;
}

// The animation to pose (none: the rest pose) and the instants to bake.
struct BakeTimes {
  std::optional<Clip> clip;
  int animation = -1;
  std::vector<float> times;
};

// The one instant of a kInstant bake: --time clamped to the animation, with a warning.
float instant_time(const BakeSkinOptions& options, const BakeTimes& b, BakeSkinReport& report) {
  double t = b.clip ? b.clip->start_s() : 0.0;
  if (options.time_s) {
    t = *options.time_s;
    const double lo = b.clip->start_s(), hi = b.clip->end_s();
    if (t < lo || t > hi) {
      const double clamped = std::clamp(t, lo, hi);
      char text[200];
      std::snprintf(text, sizeof text,
                    "`time_s` %.6g s is outside the animation (%.6g s to %.6g s): clamped, baking %.6g s", t, lo, hi,
                    clamped);
      report.warnings.push_back({text, pointer_to("animations", b.animation), {}});
      t = clamped;
    }
  }
  report.time_s = t;
  return static_cast<float>(t);
}

// The span --frames bakes: `from_s`/`to_s` (default the animation's start and end), each inside the
// animation and from before to (clip_span).
Result<std::pair<double, double>> frame_span(const BakeSkinOptions& options, const BakeTimes& b) {
  return clip_span(*b.clip, options.from_s, options.to_s, pointer_to("animations", b.animation));
}

Result<std::vector<float>> frame_grid(const BakeSkinOptions& options, const BakeTimes& b) {
  ANIM_TRY_ASSIGN(const auto span, frame_span(options, b));
  const auto [start, end] = span;
  // The frame count is checked as a double before it becomes an integer (key times may span
  // 3e38 s); the rest of the work is checked once the meshes are read.
  const double steps_d = std::floor((end - start) * options.fps + 1e-6);
  if (!(steps_d + 2 <= static_cast<double>(kMaxKeysPerTrack)))
    return usage_error("`frames` at " + number_text(options.fps) + " fps over " + number_text(end - start) +
                           " s would bake " + number_text(steps_d + 1) + " frames, more than the " +
                           std::to_string(kMaxKeysPerTrack) + " keys a track may have; " + kLessWork,
                       pointer_to("animations", b.animation));
  // The one grid of every fps option (track/frame_grid.h): the exact end is always the last frame.
  return frame_key_times(start, end, options.fps);
}

Result<BakeTimes> bake_times(const Document& doc, const BakeSkinOptions& options, BakeSkinReport& report) {
  BakeTimes b;
  if (!options.animation.empty()) {
    ANIM_TRY_ASSIGN(b.animation, find_animation(doc, options.animation));
    ANIM_TRY_ASSIGN(b.clip, read_clip(doc, b.animation));
  }
  if (options.mode == BakeMode::kInstant) {
    b.times.push_back(instant_time(options, b, report));
    return b;
  }
  ANIM_TRY_ASSIGN(b.times, frame_grid(options, b));
  report.frame_count = b.times.size();
  return b;
}

// Every mesh and skin the bakes use, each read once. Keyed by (mesh, skinned): a mesh used with
// and without a skin is read both ways.
struct BakeInputs {
  std::map<std::pair<int, bool>, std::vector<SkinnedPrimitive>> meshes;
  std::map<int, SkinBinding> skins;
  const std::vector<SkinnedPrimitive>& primitives(const NodeBake& b) const { return meshes.at(b.mesh_key()); }
};

Result<std::vector<SkinnedPrimitive>> read_mesh(const Document& doc, int index, PrimitiveUse use) {
  const Json& mesh = doc.json["meshes"][index];
  if (!mesh.contains("primitives") || !mesh["primitives"].is_array())
    return bad_input_error("a mesh needs 'primitives'", pointer_to("meshes", index));
  std::vector<SkinnedPrimitive> prims;
  for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
    ANIM_TRY_ASSIGN(SkinnedPrimitive data, read_skinned_primitive(doc, index, p, use));
    prims.push_back(std::move(data));
  }
  return prims;
}

// One primitive's influences checked against the skin and normalised (a warning for zero sums,
// given once per mesh: `warn`).
Result<Influences> influences_for(const SkinnedPrimitive& d, const SkinBinding& skin, const NodeBake& b, std::size_t p,
                                  bool warn, BakeSkinReport& report) {
  const std::string where = primitive_pointer(b.mesh, p);
  ANIM_TRY_ASSIGN(SkinInfluences read,
                  read_influences(d, skin.joints.size(), where,
                                  pointer_to("skins", b.skin) + " (of " + pointer_to("nodes", b.node) + ")"));
  const WeightNormalisation& norm = read.normalisation;
  if (norm.zero_sum_vertices > 0 && warn)
    report.warnings.push_back({std::to_string(norm.zero_sum_vertices) + " vertices (the first is vertex " +
                                   std::to_string(norm.first_zero_sum_vertex) +
                                   ") have weights summing to 0; they keep their unskinned position",
                               where + "/attributes/WEIGHTS_0",
                               {}});
  return std::move(read.influences);
}

// Reads the meshes and skins once and validates the influences against every skin that uses them.
Result<BakeInputs> read_inputs(const Document& doc, std::vector<NodeBake>& bakes, BakeSkinReport& report) {
  BakeInputs in;
  for (NodeBake& b : bakes) {
    if (b.skin >= 0 && !in.skins.count(b.skin)) {
      ANIM_TRY_ASSIGN(SkinBinding s, read_skin_binding(doc, b.skin));
      in.skins.emplace(b.skin, std::move(s));
    }
    const bool first_use = !in.meshes.count(b.mesh_key());
    if (first_use) {
      ANIM_TRY_ASSIGN(std::vector<SkinnedPrimitive> prims, read_mesh(doc, b.mesh, b.use()));
      in.meshes.emplace(b.mesh_key(), std::move(prims));
    }
    if (b.skin < 0) continue;  // morph-only: no influences
    const auto& prims = in.primitives(b);
    for (std::size_t p = 0; p < prims.size(); ++p) {
      ANIM_TRY_ASSIGN(Influences inf, influences_for(prims[p], in.skins.at(b.skin), b, p, first_use, report));
      b.influences.push_back(std::move(inf));
    }
  }
  return in;
}

// The work and the output the bake asks for, refused before anything is allocated for it:
// every frame reads each primitive's vertices and morph targets; every frame but the first (the
// base) may become one morph target (positions, and normals and tangents unless `no_normals`),
// and the one-hot weights hold frames x targets floats and the key times. The output is checked
// against `max_size_bytes` (at most kMaxBakeBytes, see check_options).
Result<void> check_work(const std::vector<NodeBake>& bakes, const BakeInputs& in, const BakeTimes& t,
                        const BakeSkinOptions& options) {
  const std::size_t frame_count = t.times.size();
  const std::string where = t.animation >= 0 ? pointer_to("animations", t.animation) : std::string();
  double vertex_work = 0, target_bytes = 0;
  std::size_t vertex_total = 0;
  for (const NodeBake& b : bakes)
    for (const SkinnedPrimitive& d : in.primitives(b)) {
      const double v = static_cast<double>(d.vertex_count);
      vertex_total += d.vertex_count;
      vertex_work += v * (1.0 + static_cast<double>(target_array_count(d)));
      const bool shading = !options.no_normals;
      target_bytes +=
          v * 4.0 * (3.0 + (shading && !d.normals.empty() ? 3.0 : 0.0) + (shading && !d.tangents.empty() ? 3.0 : 0.0));
    }
  const double frames = static_cast<double>(frame_count);
  const double targets = frame_count > 0 ? frames - 1 : 0;
  const double work = frames * vertex_work;
  const std::string what = std::to_string(frame_count) + " frame" + (frame_count == 1 ? "" : "s") + " of " +
                           std::to_string(vertex_total) + " vertices";
  if (work > static_cast<double>(kMaxBakeVertexWork))
    return usage_error("the bake would make " + number_text(work) + " vertex updates (" + what +
                           ", morph targets included), more than the " + number_text(double(kMaxBakeVertexWork)) +
                           " a bake may do; " + kLessWork,
                       where);
  if (options.mode != BakeMode::kFrames) return {};
  const double weight_bytes = frames * targets * 4.0 + frames * 4.0;
  const double bytes = targets * target_bytes + weight_bytes;
  if (bytes > static_cast<double>(options.max_size_bytes)) {
    const double per_vertex = vertex_total > 0 ? target_bytes / static_cast<double>(vertex_total) : 0.0;
    return usage_error("`frames` would write about " + size_text(bytes) + " (" + number_text(targets) +
                           " morph targets x " + std::to_string(vertex_total) + " vertices x " +
                           number_text(per_vertex) + " bytes, and " + size_text(weight_bytes) + " of weights for " +
                           std::to_string(frame_count) + " frames), more than `max_size_bytes` " +
                           size_text(double(options.max_size_bytes)) +
                           ": use a lower `fps`, a shorter `from_s`/`to_s` span, `no_normals` or a larger "
                           "`max_size_bytes`",
                       where);
  }
  return {};
}

// Unit normals (3 floats each) and tangents (xyz of 4) after morphing, as skinning leaves them.
void renormalise(std::vector<float>& v, int stride) {
  for (std::size_t i = 0; i + stride <= v.size(); i += stride) {
    const glm::vec3 d(v[i], v[i + 1], v[i + 2]);
    const float len = glm::length(d);
    if (len > 0.0f)
      for (int c = 0; c < 3; ++c) v[i + c] /= len;
  }
}

// base + sum of w[k] x targets[k] over vertices of `stride` floats (tangent targets move xyz; w,
// the handedness, is not a morphable quantity).
void morph(std::vector<float>& base, const std::vector<std::vector<float>>& targets, const std::vector<float>& w,
           int stride, std::size_t vertex_count) {
  if (targets.empty() || base.empty()) return;
  std::vector<std::span<const float>> spans(targets.begin(), targets.end());
  if (stride == 3) {
    apply_morph_targets(base, spans, w);
    return;
  }
  std::vector<float> xyz(vertex_count * 3);
  for (std::size_t v = 0; v < vertex_count; ++v)
    for (int c = 0; c < 3; ++c) xyz[v * 3 + c] = base[v * 4 + c];
  apply_morph_targets(xyz, spans, w);
  for (std::size_t v = 0; v < vertex_count; ++v)
    for (int c = 0; c < 3; ++c) base[v * 4 + c] = xyz[v * 3 + c];
}

// The skin's joint matrices for the node at this pose (glTF: inverse(node global) x joint global x
// inverse bind).
Result<SkinPalette> palette_at(const ScenePose& posed, const SkinBinding& skin, int node, SkinMethod method) {
  const glm::mat4& global = posed.world[node];
  if (!(std::fabs(glm::determinant(global)) > 1e-30f))
    return bad_input_error("the skinned mesh node's global transform is singular", pointer_to("nodes", node));
  std::vector<glm::mat4> joint_globals(skin.joints.size()), joints(skin.joints.size());
  for (std::size_t k = 0; k < skin.joints.size(); ++k) joint_globals[k] = posed.world[skin.joints[k]];
  joint_matrices(glm::inverse(global), joint_globals, skin.inverse_binds, joints);
  return SkinPalette(joints, method);
}

// One primitive at one pose: morphed, then skinned (skin == nullptr: a morph-only mesh, morphed and
// left in the node's space).
Result<VertexAttributes> skin_primitive(const Document& doc, const SkinnedPrimitive& data, const Influences* influences,
                                        const SkinBinding* skin, const ScenePose& posed, const NodeBake& bake,
                                        SkinMethod method, int threads) {
  SkinPalette palette;
  if (skin) {
    ANIM_TRY_ASSIGN(palette, palette_at(posed, *skin, bake.node, method));
  }
  VertexAttributes morphed{data.positions, data.normals, data.tangents};
  if (!data.target_positions.empty()) {
    ANIM_TRY_ASSIGN(const std::vector<float> w,
                    morph_weights_at(doc, posed.pose, bake.node, bake.mesh, data.target_positions.size()));
    morph(morphed.positions, data.target_positions, w, 3, data.vertex_count);
    morph(morphed.normals, data.target_normals, w, 3, data.vertex_count);
    morph(morphed.tangents, data.target_tangents, w, 4, data.vertex_count);
  }
  if (!skin) {
    renormalise(morphed.normals, 3);
    renormalise(morphed.tangents, 4);
    return morphed;
  }
  VertexAttributes out;
  out.positions.resize(morphed.positions.size());
  out.normals.resize(morphed.normals.size());
  out.tangents.resize(morphed.tangents.size());
  const SkinInput in{morphed.positions, morphed.normals, morphed.tangents, influences};
  skin_vertices_parallel(in, palette, SkinOutput{out.positions, out.normals, out.tangents}, threads);
  return out;
}

using FramePose = std::vector<std::vector<VertexAttributes>>;  // [bake][primitive]: the vertices at one instant

// Frames skinned between two progress reports: every thread gets work in each chunk, and a bake
// reports at most about kProgressReports times.
constexpr std::size_t kProgressReports = 100;

std::size_t frames_per_chunk(std::size_t frames, int threads) {
  const std::size_t workers =
      threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  return std::max(workers, (frames + kProgressReports - 1) / kProgressReports);
}

// What the --frames morph targets hold.
TargetAttributes target_attributes(const BakeSkinOptions& options) {
  return options.no_normals ? TargetAttributes::kPositions : TargetAttributes::kAll;
}

// Whether pose `a` of a primitive moves nothing that a morph target from pose `b` would hold
// (positions, and normals and tangent xyz unless positions only): its target would be all zeros.
bool same_target_content(const VertexAttributes& a, const VertexAttributes& b, TargetAttributes what) {
  if (a.positions != b.positions) return false;
  if (what == TargetAttributes::kPositions) return true;
  if (a.normals != b.normals || a.tangents.size() != b.tangents.size()) return false;
  for (std::size_t i = 0; i < a.tangents.size(); ++i)
    if (i % 4 != 3 && a.tangents[i] != b.tangents[i]) return false;
  return true;
}

// One attribute of a primitive's morph target at one frame: `now - base` over the xyz of each vertex
// (the values write_morph_target would write), then, once stored, where its bytes are in the frames
// buffer; POSITION also keeps its per-component bounds (glTF requires them on that accessor).
struct TargetDelta {
  bool present = false;
  std::vector<float> values;  // emptied once stored
  StoredAttribute stored;
};
// POSITION, NORMAL, TANGENT (xyz), in the order write_stored_morph_target takes them.
using StoredTarget = std::array<TargetDelta, 3>;

TargetDelta target_delta(const std::vector<float>& to, const std::vector<float>& from, int stride,
                         std::size_t vertex_count, bool with_bounds) {
  TargetDelta d;
  d.present = true;
  d.values = xyz_delta(to, from, stride, vertex_count);
  if (with_bounds) component_bounds(d.values, 3, d.stored.min, d.stored.max);
  return d;
}

// Bake b's morph target at one frame, per primitive; empty when the frame equals the base in every
// primitive (targets are per mesh, its weights, so the test spans primitives): the base itself, and
// any frame equal to it, would be an all-zero target, and a key of all-zero weights gives the same
// vertices.
std::vector<StoredTarget> frame_target(const std::vector<VertexAttributes>& now,
                                       const std::vector<VertexAttributes>& base,
                                       const std::vector<SkinnedPrimitive>& prims, TargetAttributes what) {
  bool moved = false;
  for (std::size_t p = 0; p < now.size() && !moved; ++p) moved = !same_target_content(now[p], base[p], what);
  std::vector<StoredTarget> target;
  if (!moved) return target;
  target.resize(now.size());
  for (std::size_t p = 0; p < now.size(); ++p) {
    const std::size_t n = prims[p].vertex_count;
    target[p][0] = target_delta(now[p].positions, base[p].positions, 3, n, true);
    if (what == TargetAttributes::kPositions) continue;
    if (!now[p].normals.empty()) target[p][1] = target_delta(now[p].normals, base[p].normals, 3, n, false);
    if (!now[p].tangents.empty()) target[p][2] = target_delta(now[p].tangents, base[p].tangents, 4, n, false);
  }
  return target;
}

// What skinning every frame leaves: the base pose (frame 0, the baked meshes) and, per bake, the
// frames that became morph targets with their deltas, whose bytes are already in the frames buffer:
// each frame's targets are stored as soon as it is skinned, so no frame is held as vertices after
// its chunk, and the buffer is the only copy of the targets until the writer streams it out.
struct BakedFrames {
  FramePose base;
  std::vector<std::vector<std::size_t>> target_frames;          // [bake]
  std::vector<std::vector<std::vector<StoredTarget>>> targets;  // [bake][target][primitive]
  int buffer = -1;  // the frames buffer in doc.buffers (-1: no frame became a target)
};

// The most bytes the frames buffer may take (every frame but the base a target), reserved at once so
// that the buffer never moves or doubles while it grows; check_work has bounded it by
// `max_size_bytes`. Pages reserved and never written cost no memory.
std::size_t frames_buffer_capacity(const FramePose& base, std::size_t frames, TargetAttributes what) {
  std::size_t per_frame = 0;
  for (const auto& bake : base)
    for (const VertexAttributes& a : bake) {
      const bool shading = what == TargetAttributes::kAll;
      per_frame += a.positions.size() * 4 * (1 + (shading && !a.normals.empty()) + (shading && !a.tangents.empty()));
    }
  return frames > 1 ? per_frame * (frames - 1) : 0;
}

// Appends frame f's targets (of every bake that moved) to the frames buffer, created on first use.
void store_frame(Document& doc, std::size_t f, std::vector<std::vector<StoredTarget>>&& per_bake, std::size_t capacity,
                 BakedFrames& out) {
  for (std::size_t b = 0; b < per_bake.size(); ++b) {
    if (per_bake[b].empty()) continue;
    if (out.buffer < 0) out.buffer = add_buffer(doc, capacity);
    for (StoredTarget& target : per_bake[b])
      for (TargetDelta& d : target) {
        if (!d.present) continue;
        d.stored.range = append_to_buffer(
            doc, out.buffer,
            std::span(reinterpret_cast<const std::uint8_t*>(d.values.data()), d.values.size() * sizeof(float)));
        std::vector<float>().swap(d.values);
      }
    out.target_frames[b].push_back(f);
    out.targets[b].push_back(std::move(per_bake[b]));
  }
}

// Poses and skins every node at every instant: frame 0 first (its vertices split over the threads),
// then the other frames in parallel, a chunk of them at a time, each turned into its morph targets
// by its worker and stored in frame order from this thread, which also reports progress between
// chunks.
Result<BakedFrames> skin_all(Document& doc, const NodeTree& tree, const BakeTimes& t,
                             const std::vector<NodeBake>& bakes, const BakeInputs& in, const BakeSkinOptions& options) {
  const std::size_t frames = t.times.size();
  const Clip* clip = t.clip ? &*t.clip : nullptr;
  const Document& source = doc;
  auto skin_frame = [&](std::size_t f, int vertex_threads) -> Result<FramePose> {
    const ScenePose posed = pose_scene(tree, clip, t.times[f]);
    FramePose pose(bakes.size());
    for (std::size_t b = 0; b < bakes.size(); ++b) {
      const auto& prims = in.primitives(bakes[b]);
      const bool skinned = bakes[b].skin >= 0;
      for (std::size_t p = 0; p < prims.size(); ++p) {
        ANIM_TRY_ASSIGN(VertexAttributes s,
                        skin_primitive(source, prims[p], skinned ? &bakes[b].influences[p] : nullptr,
                                       skinned ? &in.skins.at(bakes[b].skin) : nullptr, posed, bakes[b], options.method,
                                       vertex_threads));
        pose[b].push_back(std::move(s));
      }
    }
    return pose;
  };
  BakedFrames out;
  out.target_frames.resize(bakes.size());
  out.targets.resize(bakes.size());
  ANIM_TRY_ASSIGN(out.base, skin_frame(0, options.threads));
  const bool report = options.mode == BakeMode::kFrames && options.progress;
  if (frames <= 1) {
    if (report) options.progress(frames, frames);
    return out;
  }
  const TargetAttributes what = target_attributes(options);
  const std::size_t capacity = frames_buffer_capacity(out.base, frames, what);
  const std::size_t chunk = frames_per_chunk(frames, options.threads);
  std::vector<std::vector<std::vector<StoredTarget>>> chunk_targets(chunk);  // [frame in chunk][bake]
  std::vector<Error> errors(chunk);
  std::vector<char> failed(chunk, 0);
  for (std::size_t begin = 1; begin < frames; begin += chunk) {
    const std::size_t end = std::min(frames, begin + chunk);
    parallel_for(end - begin, options.threads, [&](std::size_t i) {
      auto pose = skin_frame(begin + i, 1);
      failed[i] = !pose;
      if (!pose) {
        errors[i] = pose.error();
        return;
      }
      chunk_targets[i].resize(bakes.size());
      for (std::size_t b = 0; b < bakes.size(); ++b)
        chunk_targets[i][b] = frame_target((*pose)[b], out.base[b], in.primitives(bakes[b]), what);
    });
    for (std::size_t i = 0; i < end - begin; ++i) {
      if (failed[i]) return errors[i];
      store_frame(doc, begin + i, std::move(chunk_targets[i]), capacity, out);
      chunk_targets[i].clear();
    }
    if (report) options.progress(end, frames);
  }
  return out;
}

// A morph target's name: the frame's index in the bake and its time, "frame_0012_0.400s".
std::string target_name(std::size_t frame, float time_s) {
  char text[64];
  std::snprintf(text, sizeof text, "frame_%04zu_%.3fs", frame, double(time_s));
  return text;
}

// extras.targetNames, the convention Blender's importer and three.js read to name shape keys and
// morph targets: one per target, the mesh's other extras kept. A mesh left without targets loses
// the names of the targets it had (they are baked in). Extras that are no object are kept as they
// are, with a warning when names were due.
void set_target_names(Json& mesh, const std::vector<std::size_t>& frames, const BakeTimes& t, int source_mesh,
                      BakeSkinReport& report) {
  if (mesh.contains("extras") && !mesh["extras"].is_object()) {
    if (!frames.empty())
      report.warnings.push_back(
          {"the mesh's extras are not an object: the morph targets' names (targetNames) "
           "are not written",
           pointer_to("meshes", source_mesh) + "/extras",
           {}});
    return;
  }
  if (frames.empty()) {
    if (!mesh.contains("extras") || !mesh["extras"].contains("targetNames")) return;
    mesh["extras"].erase("targetNames");
    if (mesh["extras"].empty()) mesh.erase("extras");
    return;
  }
  Json names = Json::array();
  for (const std::size_t f : frames) names.push_back(target_name(f, t.times[f]));
  mesh["extras"]["targetNames"] = std::move(names);
}

// The baked mesh JSON of bake `b`: frame 0 as the primitives, each of its target frames as a morph
// target (kFrames). Accessors and bufferViews are appended primitive by primitive, base then
// targets in frame order, whatever order the frames were skinned in.
Result<Json> baked_mesh(Document& doc, const Json& original, std::size_t b, const NodeBake& bake,
                        const std::vector<SkinnedPrimitive>& prims, const BakedFrames& baked,
                        const BakeSkinOptions& options) {
  Json mesh = original;
  const auto& targets = baked.targets[b];
  for (std::size_t p = 0; p < prims.size(); ++p) {
    const Json& prim_json = original["primitives"][p];
    const VertexAttributes& first = baked.base[b][p];
    if (options.draco) {
      const std::string where = primitive_pointer(bake.mesh, p);
      if (prim_json.value("mode", 4) != 4)
        return unsupported_error("`draco` compresses triangle lists only (mode 4)", where + "/mode");
      ANIM_TRY_ASSIGN(mesh["primitives"][p],
                      write_draco_primitive(doc, prim_json, prims[p], first, *options.draco, where));
      continue;
    }
    Json prim = write_plain_primitive(doc, prim_json, prims[p], first);
    if (!targets.empty()) {
      // Frame k's target moves the frame-0 mesh to frame k.
      Json json_targets = Json::array();
      for (const std::vector<StoredTarget>& frame : targets) {
        std::array<const StoredAttribute*, 3> stored{};
        for (std::size_t a = 0; a < frame[p].size(); ++a)
          if (frame[p][a].present) stored[a] = &frame[p][a].stored;
        json_targets.push_back(write_stored_morph_target(doc, stored));
      }
      prim["targets"] = std::move(json_targets);
    }
    mesh["primitives"][p] = std::move(prim);
  }
  mesh.erase("weights");
  if (!targets.empty()) mesh["weights"] = std::vector<float>(targets.size(), 0.0f);
  return mesh;
}

// Writes every baked mesh (in place or appended) and points its node at it, without the skin.
Result<void> write_bakes(Document& doc, const std::vector<NodeBake>& bakes, const BakeInputs& in,
                         const BakedFrames& baked, const BakeTimes& t, const BakeSkinOptions& options,
                         BakeSkinReport& report) {
  // The original meshes' JSON is read before any is replaced.
  const Json original_meshes = doc.json["meshes"];
  for (std::size_t b = 0; b < bakes.size(); ++b) {
    const NodeBake& bake = bakes[b];
    const auto& prims = in.primitives(bake);
    ANIM_TRY_ASSIGN(Json mesh, baked_mesh(doc, original_meshes[bake.mesh], b, bake, prims, baked, options));
    set_target_names(mesh, baked.target_frames[b], t, bake.mesh, report);
    std::size_t vertices = 0;
    for (const SkinnedPrimitive& p : prims) vertices += p.vertex_count;
    Json& node = doc.json["nodes"][bake.node];
    node.erase("weights");
    int index = bake.mesh;
    if (bake.in_place) {
      doc.json["meshes"][bake.mesh] = std::move(mesh);
    } else {
      doc.json["meshes"].push_back(std::move(mesh));
      index = static_cast<int>(doc.json["meshes"].size() - 1);
    }
    node.erase("skin");
    node["mesh"] = index;
    report.baked.push_back({bake.node, bake.mesh, index, vertices, baked.target_frames[b].size()});
  }
  return {};
}

// One LINEAR weights channel per node with targets: key k is one-hot on frame k's target (all
// zeros for a frame without one: the base), so between keys k and k+1 the weights blend frames k
// and k+1, which is the linear interpolation of the baked vertices. Nodes whose meshes have the
// same target frames share a sampler; all share the key times.
void add_weights_channels(Document& doc, const std::vector<NodeBake>& bakes,
                          const std::vector<std::vector<std::size_t>>& target_frames, const BakeTimes& t,
                          const BakeSkinOptions& options) {
  if (std::all_of(target_frames.begin(), target_frames.end(), [](const auto& f) { return f.empty(); })) return;
  auto target = find_animation(doc, options.animation);  // the index may have moved
  if (!target) {
    doc.json["animations"].push_back(
        {{"name", t.clip->name}, {"channels", Json::array()}, {"samplers", Json::array()}});
    target = static_cast<int>(doc.json["animations"].size() - 1);
  }
  Json& anim = doc.json["animations"][*target];
  const std::size_t n = t.times.size();
  const int times_accessor = add_float_accessor(doc, t.times, "SCALAR", true);
  std::map<std::vector<std::size_t>, int> sampler_of;
  for (std::size_t b = 0; b < bakes.size(); ++b) {
    const std::vector<std::size_t>& frames = target_frames[b];
    if (frames.empty()) continue;  // a mesh that never moves: static, no channel
    auto [it, added] = sampler_of.emplace(frames, 0);
    if (added) {
      std::vector<float> one_hot(n * frames.size(), 0.0f);
      for (std::size_t j = 0; j < frames.size(); ++j) one_hot[frames[j] * frames.size() + j] = 1.0f;
      const int values = add_float_accessor(doc, one_hot, "SCALAR", false);
      anim["samplers"].push_back({{"input", times_accessor}, {"output", values}});
      it->second = static_cast<int>(anim["samplers"].size() - 1);
    }
    anim["channels"].push_back({{"sampler", it->second}, {"target", {{"node", bakes[b].node}, {"path", "weights"}}}});
  }
}

// Drops what the bake left unused and lists Draco exactly when a primitive still uses it.
Result<void> prune_after_bake(Json& json, const Selection& s, const BakeSkinOptions& options) {
  ANIM_TRY(remove_orphaned_skins(json, s.skin_used_before));
  const bool draco = has_draco_meshes(json);
  set_extension_listed(json, "extensionsUsed", kDracoExtension, draco);
  const bool was_required = json.contains("extensionsRequired") &&
                            std::find(json["extensionsRequired"].begin(), json["extensionsRequired"].end(),
                                      kDracoExtension) != json["extensionsRequired"].end();
  set_extension_listed(json, "extensionsRequired", kDracoExtension, draco && (was_required || options.draco));
  return {};
}

}  // namespace

Result<BakeSkinReport> bake_skin(Document& doc, const BakeSkinOptions& given) {
  BakeSkinReport report;
  ANIM_TRY_ASSIGN(const BakeSkinOptions options, checked_options(doc, given, report));
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  ANIM_TRY_ASSIGN(Selection selection, select_nodes(doc, options, report));
  std::vector<NodeBake>& bakes = selection.bakes;
  if (bakes.empty() && options.mode == BakeMode::kFrames && options.mesh.empty()) {
    // Only morph-only meshes, kept as they are (see the warnings); the options are still checked.
    BakeTimes b;
    ANIM_TRY_ASSIGN(b.animation, find_animation(doc, options.animation));
    ANIM_TRY_ASSIGN(b.clip, read_clip(doc, b.animation));
    ANIM_TRY(frame_span(options, b));
    return report;
  }
  if (bakes.empty())
    return usage_error("no skinned or morphed mesh named '" + options.mesh + "' (have " + selection.names + ")",
                       "/meshes");
  ANIM_TRY_ASSIGN(const BakeTimes times, bake_times(doc, options, report));
  ANIM_TRY_ASSIGN(const BakeInputs inputs, read_inputs(doc, bakes, report));
  ANIM_TRY(check_work(bakes, inputs, times, options));
  ANIM_TRY_ASSIGN(const BakedFrames baked, skin_all(doc, tree, times, bakes, inputs, options));
  ANIM_TRY(write_bakes(doc, bakes, inputs, baked, times, options, report));
  std::vector<char> baked_node(count_of(doc.json, "nodes"), 0);
  for (const NodeBake& b : bakes) baked_node[b.node] = 1;
  ANIM_TRY(remove_weight_channels(doc.json, baked_node));
  if (options.mode == BakeMode::kFrames) add_weights_channels(doc, bakes, baked.target_frames, times, options);
  ANIM_TRY(prune_after_bake(doc.json, selection, options));
  return report;
}

}  // namespace anim
