// anim-import's scene half: an ImportedScene (FBX, Collada) into a glTF document through the glTF layer.
#include <algorithm>
#include <cmath>
#include <vector>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/mesh_write.h"
#include "libanim/gltf/node_insert.h"
#include "libanim/gltf/play_info.h"
#include "libanim/ops/common.h"
#include "libanim/ops/import.h"
#include "libanim/track/retime.h"
#include "libanim/track/track.h"

namespace anim {
namespace {

Json vec_json(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

Json node_json(const SceneNode& node, double scale) {
  Json out = {{"name", node.name}};
  const glm::dvec3 t = node.translation * scale;
  if (t != glm::dvec3(0.0)) out["translation"] = vec_json(t);
  const glm::dquat r = glm::normalize(node.rotation);
  if (r != glm::dquat(1, 0, 0, 0)) out["rotation"] = Json::array({r.x, r.y, r.z, r.w});
  if (node.scale != glm::dvec3(1.0)) out["scale"] = vec_json(node.scale);
  if (node.mesh >= 0) out["mesh"] = node.mesh;
  return out;
}

// Nodes, then a root node per skinned mesh drawing it with its skin (skin s for the s-th skinned mesh).
void add_scene_nodes(Document& doc, const ImportedScene& scene, double scale) {
  Json nodes = Json::array();
  std::vector<int> parents;
  for (const SceneNode& node : scene.nodes) {
    nodes.push_back(node_json(node, scale));
    parents.push_back(node.parent);
  }
  Json roots = link_children(nodes, parents);
  int skin = 0;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!scene.meshes[m].skinned) continue;
    roots.push_back(nodes.size());
    nodes.push_back({{"name", scene.meshes[m].name}, {"mesh", m}, {"skin", skin++}});
  }
  doc.json["scene"] = 0;
  doc.json["scenes"] = Json::array({{{"nodes", std::move(roots)}}});
  doc.json["nodes"] = std::move(nodes);
}

// Lengths times `scale`: vertices, and the inverse bind matrices as S * IBM * S^-1.
void add_meshes_and_skins(Document& doc, ImportedScene& scene, double scale) {
  Json meshes = Json::array();
  Json skins = Json::array();
  for (SceneMesh& mesh : scene.meshes) {
    for (float& p : mesh.positions) p = static_cast<float>(p * scale);
    NewPrimitive primitive{mesh.positions, mesh.normals, mesh.uvs,     mesh.joints,
                           mesh.weights,   mesh.indices, mesh.material};
    meshes.push_back({{"name", mesh.name}, {"primitives", Json::array({write_new_primitive(doc, primitive)})}});
    if (!mesh.skinned) continue;
    std::vector<float> matrices;
    for (glm::dmat4 m : mesh.skin.inverse_bind) {
      m[3] = glm::dvec4(glm::dvec3(m[3]) * scale, 1.0);
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) matrices.push_back(static_cast<float>(m[c][r]));
    }
    skins.push_back({{"name", mesh.name},
                     {"joints", mesh.skin.joints},
                     {"inverseBindMatrices", add_matrix_accessor(doc, matrices)}});
  }
  if (!meshes.empty()) doc.json["meshes"] = std::move(meshes);
  if (!skins.empty()) doc.json["skins"] = std::move(skins);
}

// Materials and their base-colour textures; an external image read through `read_uri` (inside the
// asset's folder), or left out with a warning.
void add_materials(Document& doc, const ImportedScene& scene, const UriReader& read_uri,
                   std::vector<Warning>& warnings) {
  std::vector<int> textures(scene.images.size(), -1);
  for (std::size_t i = 0; i < scene.images.size(); ++i) {
    const SceneImage& image = scene.images[i];
    Bytes bytes = image.bytes;
    if (image.external_path.empty()) {
      // embedded: its bytes as they are
    } else if (!read_uri) {
      warnings.push_back(make_warning("texture '" + image.external_path + "' is a file of its own: left out"));
      continue;
    } else if (Result<Bytes> read = read_uri(image.external_path); read) {
      bytes = std::move(*read);
    } else {
      warnings.push_back(make_warning("texture '" + image.external_path + "': " + read.error().message + ": left out"));
      continue;
    }
    const int index = add_buffer_image(doc, bytes, image.mime_type);
    if (!doc.json.contains("textures")) doc.json["textures"] = Json::array();
    doc.json["textures"].push_back({{"source", index}});
    textures[i] = static_cast<int>(doc.json["textures"].size() - 1);
  }
  if (scene.materials.empty()) return;
  Json materials = Json::array();
  for (const SceneMaterial& material : scene.materials) {
    const glm::dvec4 c = material.base_color;
    Json pbr = {{"baseColorFactor", Json::array({c.r, c.g, c.b, c.a})}, {"metallicFactor", 0.0}};
    if (material.base_color_image >= 0 && textures[static_cast<std::size_t>(material.base_color_image)] >= 0)
      pbr["baseColorTexture"] = {{"index", textures[static_cast<std::size_t>(material.base_color_image)]}};
    Json out = {{"name", material.name}, {"pbrMetallicRoughness", std::move(pbr)}};
    if (c.a < 1.0) out["alphaMode"] = "BLEND";
    materials.push_back(std::move(out));
  }
  doc.json["materials"] = std::move(materials);
}

Clip scene_clip(SceneAnimation& animation, double scale) {
  Clip clip;
  clip.name = animation.name;
  for (SceneTrack& track : animation.tracks) {
    const bool rotation = track.path == SceneTrack::Path::kRotation;
    if (track.path == SceneTrack::Path::kTranslation)
      for (float& v : track.values) v = static_cast<float>(v * scale);
    const TrackPath path = rotation                                       ? TrackPath::kRotation
                           : track.path == SceneTrack::Path::kTranslation ? TrackPath::kTranslation
                                                                          : TrackPath::kScale;
    clip.channels.push_back({static_cast<int>(clip.tracks.size()), track.node, path, -1});
    clip.tracks.push_back(linear_track(track.times_s, rotation ? ValueKind::kQuaternion : ValueKind::kVector,
                                       rotation ? 4 : 3, std::move(track.values)));
  }
  return clip;
}

}  // namespace

Result<void> scene_to_document(Document& doc, ImportedScene&& scene, const ImportOptions& options,
                               ImportReport& report) {
  const double scale = options.scale.value_or(1.0);
  report.scale = scale;
  doc.json = Json::object();
  doc.json["asset"] = {{"version", "2.0"}, {"generator", "anim-tools anim-import"}};
  for (const std::string& note : scene.notes) report.warnings.push_back(make_warning(note));
  add_scene_nodes(doc, scene, scale);
  add_meshes_and_skins(doc, scene, scale);
  add_materials(doc, scene, options.read_uri, report.warnings);
  const std::string fallback = !options.name.empty()          ? options.name
                               : !options.source_name.empty() ? options.source_name
                                                              : std::string("animation");
  for (std::size_t a = 0; a < scene.animations.size(); ++a) {
    SceneAnimation& animation = scene.animations[a];
    if (animation.name.empty() || (!options.name.empty() && scene.animations.size() == 1))
      animation.name = scene.animations.size() == 1 ? fallback : fallback + " " + std::to_string(a);
    for (const SceneTrack& track : animation.tracks) report.frames = std::max(report.frames, track.times_s.size());
    Clip clip = scene_clip(animation, scale);
    if (clip.tracks.empty()) {
      report.warnings.push_back(make_warning("animation '" + animation.name + "' keys nothing: left out"));
      continue;
    }
    if (options.fps) ANIM_TRY(resample(clip, *options.fps));
    for (const Track& track : clip.tracks) report.keys = std::max(report.keys, track.key_count());
    const int index = append_clip(doc, clip);
    write_play_info(doc, index, options.play);
    ++report.animations;
  }
  report.joints = scene.nodes.size();
  report.meshes = scene.meshes.size();
  report.skins = static_cast<std::size_t>(
      std::count_if(scene.meshes.begin(), scene.meshes.end(), [](const SceneMesh& m) { return m.skinned; }));
  return {};
}

}  // namespace anim
