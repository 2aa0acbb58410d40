// The summary behind anim-info.
#include "libanim/ops/info.h"

#include <charconv>
#include <cstdio>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"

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

}  // namespace

Result<Json> summarize(const Document& doc) {
  Json out = Json::object();
  auto tree = read_node_tree(doc);
  if (!tree) return tree.error();

  Json skins = Json::array();
  for (std::size_t s = 0; s < count_of(doc.json, "skins"); ++s) {
    auto skeleton = skeleton_from_skin(doc, *tree, static_cast<int>(s));
    if (!skeleton) return skeleton.error();
    const auto lengths = bone_lengths(*skeleton);
    Json joints = Json::array();
    for (std::size_t b = 0; b < skeleton->size(); ++b)
      joints.push_back({{"node", skeleton->nodes[b]},
                        {"name", skeleton->names[b]},
                        {"parent", skeleton->parents[b]},
                        {"length", readable(lengths[b])}});
    skins.push_back({{"index", s}, {"name", doc.json["skins"][s].value("name", "")}, {"joints", std::move(joints)}});
  }
  out["skins"] = std::move(skins);

  Json animations = Json::array();
  for (std::size_t a = 0; a < count_of(doc.json, "animations"); ++a) {
    auto clip = read_clip(doc, static_cast<int>(a));
    if (!clip) return clip.error();
    Json tracks = Json::array();
    for (const Channel& c : clip->channels) {
      const Track& t = clip->tracks[c.track];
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
      tracks.push_back(std::move(j));
    }
    animations.push_back({{"index", a},
                          {"name", clip->name},
                          {"start_s", readable(clip->start_s())},
                          {"end_s", readable(clip->end_s())},
                          {"duration_s", readable(clip->duration_s())},
                          {"tracks", std::move(tracks)}});
  }
  out["animations"] = std::move(animations);

  Json meshes = Json::array();
  bool any_draco = false;
  for (std::size_t m = 0; m < count_of(doc.json, "meshes"); ++m) {
    const Json& mesh = doc.json["meshes"][m];
    std::size_t primitives = 0;
    bool draco = false;
    if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array()) {
      primitives = mesh["primitives"].size();
      for (const auto& p : mesh["primitives"])
        draco = draco || (p.is_object() && p.contains("extensions") && p["extensions"].is_object() &&
                          p["extensions"].contains("KHR_draco_mesh_compression"));
    }
    any_draco = any_draco || draco;
    meshes.push_back({{"index", m},
                      {"name", mesh.is_object() ? mesh.value("name", "") : ""},
                      {"primitives", primitives},
                      {"draco", draco}});
  }
  out["meshes"] = std::move(meshes);
  out["draco"] = any_draco;
  return out;
}

std::string summary_text(const Json& summary) {
  std::string out;
  char line[512];
  auto label = [](const Json& j, const char* key, std::size_t index) {
    const std::string name = j.value(key, "");
    return name.empty() ? "#" + std::to_string(index) : name;
  };
  for (const auto& skin : summary["skins"]) {
    std::snprintf(line, sizeof line, "skin %s: %zu joints\n", label(skin, "name", skin["index"]).c_str(),
                  skin["joints"].size());
    out += line;
    for (const auto& j : skin["joints"]) {
      std::snprintf(line, sizeof line, "  %-24s node %-4d parent %-4d length %.4g\n",
                    j["name"].get<std::string>().c_str(), j["node"].get<int>(), j["parent"].get<int>(),
                    j["length"].get<double>());
      out += line;
    }
  }
  for (const auto& a : summary["animations"]) {
    std::snprintf(line, sizeof line, "animation %s: %.4g s to %.4g s (%.4g s), %zu tracks\n",
                  label(a, "name", a["index"]).c_str(), a["start_s"].get<double>(), a["end_s"].get<double>(),
                  a["duration_s"].get<double>(), a["tracks"].size());
    out += line;
    for (const auto& t : a["tracks"]) {
      const std::string node = t["node_name"].get<std::string>().empty()
                                   ? "node " + std::to_string(t["node"].get<int>())
                                   : t["node_name"].get<std::string>();
      std::snprintf(line, sizeof line, "  %-24s %-11s %-11s %4zu keys  %.4g-%.4g s\n", node.c_str(),
                    t["path"].get<std::string>().c_str(), t["interpolation"].get<std::string>().c_str(),
                    t["keys"].get<std::size_t>(), t["start_s"].get<double>(), t["end_s"].get<double>());
      out += line;
    }
  }
  for (const auto& m : summary["meshes"]) {
    std::snprintf(line, sizeof line, "mesh %s: %zu primitives%s\n", label(m, "name", m["index"]).c_str(),
                  m["primitives"].get<std::size_t>(), m["draco"].get<bool>() ? ", Draco-compressed" : "");
    out += line;
  }
  return out;
}

}  // namespace anim
