// The summary behind anim-info.
#include "libanim/ops/info.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <iterator>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/json_text.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/uri.h"

namespace anim {
namespace {

// Shortest decimal of a float, as a double: reports say 0.041666668, not 0.0416666679084301.
double readable(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  double d = 0;
  std::from_chars(buf, r.ptr, d);
  return d;
}

// ---- the additions: typed reads that never throw, whatever the JSON holds ----

// object[key] as a string, "" when absent or not a string.
std::string string_or_empty(const Json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : "";
}

// object[key] as an index, nullopt when absent, negative or not an integer.
std::optional<std::size_t> index_at(const Json& object, const char* key) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(key);
  if (it == object.end() || !(it->is_number_unsigned() || (it->is_number_integer() && it->get<long long>() >= 0)))
    return std::nullopt;
  return it->get<std::size_t>();
}

// The `count` of accessor `index`, 0 when it has none (or the index is out of range).
std::size_t accessor_count(const Json& json, std::optional<std::size_t> index) {
  if (!index || *index >= count_of(json, "accessors")) return 0;
  return index_at(json["accessors"][*index], "count").value_or(0);
}

Json string_list(const Json& json, const char* key) {
  Json out = Json::array();
  if (const auto it = json.find(key); it != json.end() && it->is_array())
    for (const Json& e : *it)
      if (e.is_string()) out.push_back(e);
  return out;
}

// Nodes on the longest root-to-leaf path. read_node_tree has refused cycles, so every walk up ends;
// each node's depth is computed once (memoised), so a long chain costs its length, not its square.
std::size_t hierarchy_depth(const std::vector<int>& parents) {
  std::vector<std::size_t> depth(parents.size(), 0);
  std::vector<std::size_t> path;
  std::size_t deepest = 0;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    std::size_t n = i;
    while (depth[n] == 0) {
      path.push_back(n);
      const int p = parents[n];
      if (p < 0 || static_cast<std::size_t>(p) >= parents.size() || path.size() > parents.size()) break;
      n = static_cast<std::size_t>(p);
    }
    std::size_t d = depth[n];  // 0 when the walk stopped at a root
    for (auto it = path.rbegin(); it != path.rend(); ++it) depth[*it] = ++d;
    path.clear();
    deepest = std::max(deepest, depth[i]);
  }
  return deepest;
}

Json mesh_summary(const Json& json, std::size_t m) {
  const Json& mesh = json["meshes"][m];
  std::size_t primitives = 0, vertices = 0, indices = 0, targets = 0;
  bool draco = false;
  if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array()) {
    primitives = mesh["primitives"].size();
    for (const auto& p : mesh["primitives"]) {
      if (!p.is_object()) continue;
      draco = draco || (p.contains("extensions") && p["extensions"].is_object() &&
                        p["extensions"].contains("KHR_draco_mesh_compression"));
      if (p.contains("attributes")) vertices += accessor_count(json, index_at(p["attributes"], "POSITION"));
      indices += accessor_count(json, index_at(p, "indices"));
      if (p.contains("targets") && p["targets"].is_array()) targets = std::max(targets, p["targets"].size());
    }
  }
  return {{"index", m},
          {"name", string_or_empty(mesh, "name")},
          {"primitives", primitives},
          {"draco", draco},
          {"vertices", vertices},
          {"indices", indices},
          {"morph_targets", targets}};
}

Json image_summary(const Document& doc, std::size_t i) {
  const Json& image = doc.json["images"][i];
  const auto bytes = image_data(doc, i);
  std::string mime = string_or_empty(image, "mimeType");
  if (mime.empty()) mime = sniff_image_mime(bytes);
  Json j = {{"index", i}, {"name", string_or_empty(image, "name")}, {"mimeType", mime}, {"bytes", bytes.size()}};
  const auto size = image_size(bytes);
  j["width"] = size ? Json(size->width) : Json(nullptr);
  j["height"] = size ? Json(size->height) : Json(nullptr);
  return j;
}

Json sizes_summary(const Document& doc, const Json& images) {
  Json buffers = Json::array();
  std::size_t buffers_total = 0, images_total = 0;
  for (std::size_t b = 0; b < count_of(doc.json, "buffers"); ++b) {
    const Json& buffer = doc.json["buffers"][b];
    const std::size_t bytes = index_at(buffer, "byteLength").value_or(0);
    buffers_total += bytes;
    buffers.push_back({{"index", b}, {"name", string_or_empty(buffer, "name")}, {"bytes", bytes}});
  }
  for (const Json& image : images) images_total += image["bytes"].get<std::size_t>();
  return {{"json", json_text(doc.json).size()},
          {"buffers", std::move(buffers)},
          {"buffers_total", buffers_total},
          {"images_total", images_total}};
}

std::uint32_t big_endian32(std::span<const std::uint8_t> b, std::size_t at) {
  return std::uint32_t{b[at]} << 24 | std::uint32_t{b[at + 1]} << 16 | std::uint32_t{b[at + 2]} << 8 |
         std::uint32_t{b[at + 3]};
}

std::uint32_t big_endian16(std::span<const std::uint8_t> b, std::size_t at) {
  return std::uint32_t{b[at]} << 8 | std::uint32_t{b[at + 1]};
}

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

bool is_png(std::span<const std::uint8_t> b) {
  return b.size() >= 8 && std::equal(std::begin(kPngSignature), std::end(kPngSignature), b.begin());
}

bool is_jpeg(std::span<const std::uint8_t> b) { return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF; }

// PNG: the signature, then IHDR first (the PNG spec requires it), width and height big-endian in
// [1, 2^31 - 1].
std::optional<ImageSize> png_size(std::span<const std::uint8_t> b) {
  if (b.size() < 24 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) return std::nullopt;
  const std::uint32_t w = big_endian32(b, 16), h = big_endian32(b, 20);
  if (w == 0 || h == 0 || w > 0x7FFFFFFFu || h > 0x7FFFFFFFu) return std::nullopt;
  return ImageSize{w, h};
}

// JPEG: marker segments from SOI until the first start-of-frame (SOF0-15 but DHT C4, JPG C8, DAC CC),
// whose payload is precision(1) height(2) width(2). Each segment's length moves forward by >= 2 bytes,
// so the walk ends within the input.
std::optional<ImageSize> jpeg_size(std::span<const std::uint8_t> b) {
  std::size_t pos = 2;
  while (pos < b.size()) {
    if (b[pos] != 0xFF) return std::nullopt;
    while (pos < b.size() && b[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= b.size()) return std::nullopt;
    const std::uint8_t marker = b[pos++];
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length: TEM, RSTn, SOI
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;           // EOI or scan data before any frame
    if (b.size() - pos < 2) return std::nullopt;
    const std::size_t length = big_endian16(b, pos);
    if (length < 2 || length > b.size() - pos) return std::nullopt;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (length < 7) return std::nullopt;
      const std::uint32_t h = big_endian16(b, pos + 3), w = big_endian16(b, pos + 5);
      // A height of 0 means "given later by a DNL marker": not cheaply known.
      if (w == 0 || h == 0) return std::nullopt;
      return ImageSize{w, h};
    }
    pos += length;
  }
  return std::nullopt;
}

// ---- the summary, one section at a time ----

// Each skin with its joints: node, name, parent (a joint index, and that joint's node) and bone length.
Result<Json> skins_summary(const Document& doc, const NodeTree& tree) {
  Json skins = Json::array();
  for (std::size_t s = 0; s < count_of(doc.json, "skins"); ++s) {
    auto skeleton = skeleton_from_skin(doc, tree, static_cast<int>(s));
    if (!skeleton) return skeleton.error();
    const auto lengths = bone_lengths(*skeleton);
    Json joints = Json::array();
    for (std::size_t b = 0; b < skeleton->size(); ++b) {
      const int parent = skeleton->parents[b];
      joints.push_back({{"node", skeleton->nodes[b]},
                        {"name", skeleton->names[b]},
                        {"parent", parent},
                        {"parent_node", parent < 0 ? -1 : skeleton->nodes[static_cast<std::size_t>(parent)]},
                        {"length", readable(lengths[b])}});
    }
    skins.push_back({{"index", s}, {"name", doc.json["skins"][s].value("name", "")}, {"joints", std::move(joints)}});
  }
  return skins;
}

// One track of animation `a`: its node, path (and KHR_animation_pointer pointer), interpolation, keys, span.
Json track_summary(const Document& doc, std::size_t a, const Channel& c, const Track& t) {
  Json j = {{"node", c.node}, {"node_name", node_name(doc, c.node)}, {"path", path_name(c.path)}};
  if (c.path == TrackPath::kPointer) {
    const Json& target = doc.json["animations"][a]["channels"][c.source]["target"];
    j["pointer"] = target.contains("extensions") && target["extensions"].contains("KHR_animation_pointer")
                       ? target["extensions"]["KHR_animation_pointer"].value("pointer", "")
                       : "";
  }
  j["interpolation"] = interpolation_name(t.interpolation);
  j["keys"] = t.key_count();
  j["start_s"] = readable(t.start_s());
  j["end_s"] = readable(t.end_s());
  return j;
}

// Animation `a`: span, tracks, play info, and the bytes of its keyframe data.
Result<Json> animation_summary(const Document& doc, std::size_t a) {
  const int index = static_cast<int>(a);
  ANIM_TRY_ASSIGN(const Clip clip, read_clip(doc, index));
  Json tracks = Json::array();
  for (const Channel& c : clip.channels) tracks.push_back(track_summary(doc, a, c, clip.tracks[c.track]));
  ANIM_TRY_ASSIGN(const auto play, read_play_info(doc, index));
  return Json{{"index", a},
              {"name", clip.name},
              {"start_s", readable(clip.start_s())},
              {"end_s", readable(clip.end_s())},
              {"duration_s", readable(clip.duration_s())},
              {"tracks", std::move(tracks)},
              {"mode", play ? Json(play_mode_name(play->mode)) : Json(nullptr)},
              {"weight", play ? Json(play->weight) : Json(nullptr)},
              {"bytes", animation_data_bytes(doc, index)}};
}

// Each scene with its root nodes (indices that are no valid index are left out).
Json scenes_summary(const Json& json) {
  Json scenes = Json::array();
  for (std::size_t s = 0; s < count_of(json, "scenes"); ++s) {
    const Json& scene = json["scenes"][s];
    Json roots = Json::array();
    if (scene.is_object() && scene.contains("nodes") && scene["nodes"].is_array())
      for (const Json& n : scene["nodes"])
        if (n.is_number_unsigned() || (n.is_number_integer() && n.get<long long>() >= 0)) roots.push_back(n);
    scenes.push_back({{"index", s}, {"name", string_or_empty(scene, "name")}, {"nodes", std::move(roots)}});
  }
  return scenes;
}

// ---- the text table, one section at a time ----

// printf into a string: every line of the table is short (names are cut by the buffer, never overrun).
template <typename... Args>
std::string line_of(const char* format, Args... args) {
  char line[512];
  std::snprintf(line, sizeof line, format, args...);
  return line;
}

// An object's name, or "#index" when it has none.
std::string label_of(const Json& j) {
  const std::string name = j.value("name", "");
  return name.empty() ? "#" + std::to_string(j["index"].get<std::size_t>()) : name;
}

std::string joined(const Json& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n.get<std::string>();
  return text.empty() ? std::string("none") : text;
}

// The asset line, the extensions, the scenes and the node count.
std::string header_text(const Json& summary) {
  const Json& asset = summary["asset"];
  const std::string generator = asset["generator"].get<std::string>();
  std::string out = line_of("glTF %s, generator %s\n", asset["version"].get<std::string>().c_str(),
                            generator.empty() ? "unknown" : generator.c_str());
  out += "extensions used: " + joined(summary["extensionsUsed"]) +
         "; required: " + joined(summary["extensionsRequired"]) + "\n";
  for (const auto& scene : summary["scenes"]) {
    std::string roots;
    for (const auto& n : scene["nodes"]) roots += (roots.empty() ? "" : " ") + std::to_string(n.get<std::size_t>());
    out += line_of("scene %s%s: root nodes %s\n", label_of(scene).c_str(),
                   summary["scene"] == scene["index"] ? " (default)" : "", roots.empty() ? "none" : roots.c_str());
  }
  return out + line_of("nodes: %zu, hierarchy depth %zu\n", summary["node_count"].get<std::size_t>(),
                       summary["hierarchy_depth"].get<std::size_t>());
}

// A skin and its joints; both columns are node indices (the parent is the parent joint's node, "-"
// for a joint whose parent is no joint of the skin).
std::string skin_text(const Json& skin) {
  std::string out = line_of("skin %s: %zu joints\n", label_of(skin).c_str(), skin["joints"].size());
  for (const auto& j : skin["joints"]) {
    const int parent = j["parent_node"].get<int>();
    const std::string parent_text = parent < 0 ? "-" : std::to_string(parent);
    out += line_of("  %-24s node %-4d parent %-4s length %.4g\n", j["name"].get<std::string>().c_str(),
                   j["node"].get<int>(), parent_text.c_str(), j["length"].get<double>());
  }
  return out;
}

// An animation (span, tracks, play info, bytes) and its tracks.
std::string animation_text(const Json& a) {
  std::string play;
  if (a["mode"].is_string())
    play = ", " + a["mode"].get<std::string>() + " weight " + Json(a["weight"].get<double>()).dump();
  std::string out = line_of("animation %s: %.4g s to %.4g s (%.4g s), %zu tracks, %zu bytes%s\n", label_of(a).c_str(),
                            a["start_s"].get<double>(), a["end_s"].get<double>(), a["duration_s"].get<double>(),
                            a["tracks"].size(), a["bytes"].get<std::size_t>(), play.c_str());
  for (const auto& t : a["tracks"]) {
    const std::string node = t["node_name"].get<std::string>().empty() ? "node " + std::to_string(t["node"].get<int>())
                                                                       : t["node_name"].get<std::string>();
    out += line_of("  %-24s %-11s %-11s %4zu keys  %.4g-%.4g s\n", node.c_str(), t["path"].get<std::string>().c_str(),
                   t["interpolation"].get<std::string>().c_str(), t["keys"].get<std::size_t>(),
                   t["start_s"].get<double>(), t["end_s"].get<double>());
  }
  return out;
}

// Meshes, materials, the texture count and images.
std::string contents_text(const Json& summary) {
  std::string out;
  for (const auto& m : summary["meshes"])
    out += line_of("mesh %s: %zu primitives%s, %zu vertices, %zu indices, %zu morph targets\n", label_of(m).c_str(),
                   m["primitives"].get<std::size_t>(), m["draco"].get<bool>() ? ", Draco-compressed" : "",
                   m["vertices"].get<std::size_t>(), m["indices"].get<std::size_t>(),
                   m["morph_targets"].get<std::size_t>());
  for (const auto& m : summary["materials"]) out += "material " + label_of(m) + "\n";
  out += line_of("textures: %zu\n", summary["texture_count"].get<std::size_t>());
  for (const auto& i : summary["images"]) {
    const std::string size = i["width"].is_number() ? std::to_string(i["width"].get<std::uint32_t>()) + "x" +
                                                          std::to_string(i["height"].get<std::uint32_t>())
                                                    : "size unknown";
    const std::string mime = i["mimeType"].get<std::string>();
    out += line_of("image %s: %s, %s, %zu bytes\n", label_of(i).c_str(), mime.empty() ? "unknown type" : mime.c_str(),
                   size.c_str(), i["bytes"].get<std::size_t>());
  }
  return out;
}

// The byte sizes: JSON, buffers (each) and images.
std::string sizes_text(const Json& sizes) {
  std::string out =
      line_of("bytes: JSON %zu (re-serialised), buffers %zu, images %zu\n", sizes["json"].get<std::size_t>(),
              sizes["buffers_total"].get<std::size_t>(), sizes["images_total"].get<std::size_t>());
  for (const auto& b : sizes["buffers"])
    out += line_of("  buffer %s: %zu bytes\n", label_of(b).c_str(), b["bytes"].get<std::size_t>());
  return out;
}

}  // namespace

std::optional<ImageSize> image_size(std::span<const std::uint8_t> bytes) {
  if (is_png(bytes)) return png_size(bytes);
  if (is_jpeg(bytes)) return jpeg_size(bytes);
  return std::nullopt;
}

std::string sniff_image_mime(std::span<const std::uint8_t> bytes) {
  const std::string mime = image_mime(bytes, "");  // the writer's sniffer: PNG, JPEG, WebP, KTX2
  return mime == "application/octet-stream" ? "" : mime;
}

Result<Json> summarize(const Document& doc, const std::string& input) {
  Json out = Json::object();
  out["input"] = input;
  auto tree = read_node_tree(doc);
  if (!tree) return tree.error();
  ANIM_TRY_ASSIGN(out["skins"], skins_summary(doc, *tree));
  Json animations = Json::array();
  for (std::size_t a = 0; a < count_of(doc.json, "animations"); ++a) {
    ANIM_TRY_ASSIGN(Json animation, animation_summary(doc, a));
    animations.push_back(std::move(animation));
  }
  out["animations"] = std::move(animations);

  Json meshes = Json::array();
  bool any_draco = false;
  for (std::size_t m = 0; m < count_of(doc.json, "meshes"); ++m) {
    meshes.push_back(mesh_summary(doc.json, m));
    any_draco = any_draco || meshes.back()["draco"].get<bool>();
  }
  out["meshes"] = std::move(meshes);
  out["draco"] = any_draco;

  const Json& asset = doc.json.contains("asset") ? doc.json["asset"] : Json::object();
  out["asset"] = {{"version", string_or_empty(asset, "version")}, {"generator", string_or_empty(asset, "generator")}};
  out["extensionsUsed"] = string_list(doc.json, "extensionsUsed");
  out["extensionsRequired"] = string_list(doc.json, "extensionsRequired");

  const auto default_scene = index_at(doc.json, "scene");
  out["scene"] = default_scene ? static_cast<long long>(*default_scene) : -1LL;
  out["scenes"] = scenes_summary(doc.json);
  out["node_count"] = tree->parents.size();
  out["hierarchy_depth"] = hierarchy_depth(tree->parents);

  Json materials = Json::array();
  for (std::size_t m = 0; m < count_of(doc.json, "materials"); ++m)
    materials.push_back({{"index", m}, {"name", string_or_empty(doc.json["materials"][m], "name")}});
  out["materials"] = std::move(materials);
  out["texture_count"] = count_of(doc.json, "textures");
  Json images = Json::array();
  for (std::size_t i = 0; i < count_of(doc.json, "images"); ++i) images.push_back(image_summary(doc, i));
  Json sizes = sizes_summary(doc, images);
  out["images"] = std::move(images);
  out["sizes"] = std::move(sizes);
  return out;
}

std::string summary_text(const Json& summary) {
  std::string out = header_text(summary);
  for (const auto& skin : summary["skins"]) out += skin_text(skin);
  for (const auto& a : summary["animations"]) out += animation_text(a);
  return out + contents_text(summary) + sizes_text(summary["sizes"]);
}

}  // namespace anim
