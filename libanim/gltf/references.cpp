// The accessor and bufferView references of a glTF document, visited in one place.
#include "libanim/gltf/references.h"

#include <algorithm>
#include <array>

namespace anim {
namespace {

// Extensions with no accessor or bufferView references of their own, or whose references
// for_each_*_ref visits.
constexpr std::array<std::string_view, 34> kKnownExtensions = {"KHR_draco_mesh_compression",
                                                               "KHR_mesh_quantization",
                                                               "KHR_animation_pointer",
                                                               "KHR_lights_punctual",
                                                               "KHR_materials_clearcoat",
                                                               "KHR_materials_emissive_strength",
                                                               "KHR_materials_ior",
                                                               "KHR_materials_iridescence",
                                                               "KHR_materials_sheen",
                                                               "KHR_materials_specular",
                                                               "KHR_materials_transmission",
                                                               "KHR_materials_unlit",
                                                               "KHR_materials_variants",
                                                               "KHR_materials_volume",
                                                               "KHR_materials_anisotropy",
                                                               "KHR_materials_dispersion",
                                                               "KHR_materials_diffuse_transmission",
                                                               "KHR_materials_pbrSpecularGlossiness",
                                                               "KHR_texture_transform",
                                                               "KHR_texture_basisu",
                                                               "KHR_xmp_json_ld",
                                                               "KHR_xmp",
                                                               "EXT_texture_webp",
                                                               "EXT_texture_avif",
                                                               "EXT_mesh_gpu_instancing",
                                                               "EXT_lights_image_based",
                                                               "KHR_node_visibility",
                                                               "KHR_materials_emissive",
                                                               "MSFT_texture_dds",
                                                               "MSFT_lod",
                                                               "EXT_mesh_manifold",
                                                               "KHR_implicit_shapes",
                                                               "KHR_physics_rigid_bodies",
                                                               "KHR_interactivity"};

void visit_int(Json& parent, const char* key, const std::function<void(Json&)>& visit) {
  if (parent.is_object()) {
    auto it = parent.find(key);
    if (it != parent.end() && it->is_number_integer()) visit(*it);
  }
}

void visit_values(Json& object, const std::function<void(Json&)>& visit) {
  if (!object.is_object()) return;
  for (auto& [key, value] : object.items())
    if (value.is_number_integer()) visit(value);
}

template <typename Fn>
void for_each_in(Json& json, const char* collection, Fn fn) {
  auto it = json.find(collection);
  if (it == json.end() || !it->is_array()) return;
  for (auto& item : *it)
    if (item.is_object()) fn(item);
}

}  // namespace

void for_each_accessor_ref(Json& json, const std::function<void(Json&)>& visit) {
  for_each_in(json, "meshes", [&](Json& mesh) {
    for_each_in(mesh, "primitives", [&](Json& prim) {
      if (prim.contains("attributes")) visit_values(prim["attributes"], visit);
      visit_int(prim, "indices", visit);
      for_each_in(prim, "targets", [&](Json& target) { visit_values(target, visit); });
    });
  });
  for_each_in(json, "skins", [&](Json& skin) { visit_int(skin, "inverseBindMatrices", visit); });
  for_each_in(json, "animations", [&](Json& anim) {
    for_each_in(anim, "samplers", [&](Json& sampler) {
      visit_int(sampler, "input", visit);
      visit_int(sampler, "output", visit);
    });
  });
  for_each_in(json, "nodes", [&](Json& node) {
    auto ext = node.find("extensions");
    if (ext == node.end() || !ext->is_object()) return;
    auto inst = ext->find("EXT_mesh_gpu_instancing");
    if (inst != ext->end() && inst->is_object() && inst->contains("attributes"))
      visit_values((*inst)["attributes"], visit);
  });
}

void for_each_buffer_view_ref(Json& json, const std::function<void(Json&)>& visit) {
  for_each_in(json, "accessors", [&](Json& acc) {
    visit_int(acc, "bufferView", visit);
    auto sparse = acc.find("sparse");
    if (sparse != acc.end() && sparse->is_object()) {
      if (sparse->contains("indices")) visit_int((*sparse)["indices"], "bufferView", visit);
      if (sparse->contains("values")) visit_int((*sparse)["values"], "bufferView", visit);
    }
  });
  for_each_in(json, "images", [&](Json& image) { visit_int(image, "bufferView", visit); });
  for_each_in(json, "meshes", [&](Json& mesh) {
    for_each_in(mesh, "primitives", [&](Json& prim) {
      auto ext = prim.find("extensions");
      if (ext == prim.end() || !ext->is_object()) return;
      auto draco = ext->find("KHR_draco_mesh_compression");
      if (draco != ext->end()) visit_int(*draco, "bufferView", visit);
    });
  });
}

bool references_fully_known(const Json& json) {
  auto used = json.find("extensionsUsed");
  if (used == json.end() || !used->is_array()) return true;
  for (const auto& name : *used) {
    if (!name.is_string()) return false;
    const auto& s = name.get_ref<const std::string&>();
    if (std::find(kKnownExtensions.begin(), kKnownExtensions.end(), s) == kKnownExtensions.end()) return false;
  }
  return true;
}

std::string_view unsupported_extension(const Json& json) {
  auto used = json.find("extensionsUsed");
  if (used == json.end() || !used->is_array()) return {};
  for (const auto& name : *used) {
    if (name == "EXT_meshopt_compression") return "EXT_meshopt_compression";
    if (name == "KHR_meshopt_compression") return "KHR_meshopt_compression";
  }
  return {};
}

}  // namespace anim
