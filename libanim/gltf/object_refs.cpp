// Every object reference of a glTF document, visited in one place, and removal with renumbering.
#include "libanim/gltf/object_refs.h"

#include <algorithm>
#include <array>
#include <string>

#include "libanim/gltf/references.h"

namespace anim {
namespace {

using Visit = std::function<void(Json&)>;

// Extensions whose accessor and bufferView references gltf/references.h knows (references_fully_known)
// reference objects of an ObjectKind only where for_each_object_ref looks, except these, which block
// the kinds they name (a bit per ObjectKind).
struct Unvisited {
  std::string_view extension;
  unsigned kinds;
};
constexpr unsigned bit(ObjectKind kind) { return 1u << static_cast<unsigned>(kind); }
constexpr std::array<Unvisited, 4> kUnvisited = {{
    {"MSFT_lod", bit(ObjectKind::kNode) | bit(ObjectKind::kMaterial)},
    {"EXT_lights_image_based", bit(ObjectKind::kImage)},
    {"KHR_physics_rigid_bodies", bit(ObjectKind::kNode)},
    {"KHR_interactivity", ~0u},  // its graphs name nodes, animations, materials... by index
}};

constexpr std::array<std::string_view, 4> kImageSourceExtensions = {"KHR_texture_basisu", "EXT_texture_webp",
                                                                    "EXT_texture_avif", "MSFT_texture_dds"};

Json* member(Json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

void visit_int(Json& parent, const char* key, const Visit& visit) {
  Json* value = member(parent, key);
  if (value && value->is_number_integer()) visit(*value);
}

void visit_ints(Json& parent, const char* key, const Visit& visit) {
  Json* values = member(parent, key);
  if (!values || !values->is_array()) return;
  for (Json& v : *values)
    if (v.is_number_integer()) visit(v);
}

template <typename Fn>
void for_each_in(Json& json, const char* collection, Fn fn) {
  Json* items = member(json, collection);
  if (!items || !items->is_array()) return;
  for (Json& item : *items)
    if (item.is_object()) fn(item);
}

Json* extension(Json& object, const char* name) {
  Json* extensions = member(object, "extensions");
  return extensions ? member(*extensions, name) : nullptr;
}

// Texture infos anywhere under a material: {"index": N, ...} under a key ending in "Texture".
void visit_texture_infos(Json& value, const Visit& visit) {
  if (value.is_array()) {
    for (Json& v : value) visit_texture_infos(v, visit);
    return;
  }
  if (!value.is_object()) return;
  for (auto& [key, child] : value.items()) {
    const bool texture_key = key.size() >= 7 && key.compare(key.size() - 7, 7, "Texture") == 0;
    if (texture_key && child.is_object()) visit_int(child, "index", visit);
    visit_texture_infos(child, visit);
  }
}

// KHR_animation_pointer: "/<collection>/<index>..." with the index visited as an integer.
void visit_pointers(Json& json, const char* collection, const Visit& visit) {
  const std::string prefix = std::string("/") + collection + "/";
  for_each_in(json, "animations", [&](Json& animation) {
    for_each_in(animation, "channels", [&](Json& channel) {
      Json* target = member(channel, "target");
      Json* ap = target ? extension(*target, "KHR_animation_pointer") : nullptr;
      Json* pointer = ap ? member(*ap, "pointer") : nullptr;
      if (!pointer || !pointer->is_string()) return;
      const std::string text = pointer->get<std::string>();
      if (text.compare(0, prefix.size(), prefix) != 0) return;
      const std::size_t end = text.find('/', prefix.size());
      const std::string digits = text.substr(prefix.size(), end == std::string::npos ? end : end - prefix.size());
      if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return;
      Json index = std::stoll(digits);
      const Json before = index;
      visit(index);
      if (index != before && index.is_number_integer())
        *pointer = prefix + std::to_string(index.get<long long>()) + (end == std::string::npos ? "" : text.substr(end));
    });
  });
}

// Renumbers the references visited by `walk` after removing the flagged objects of `collection`.
Result<std::size_t> remove_flagged(Json& json, const char* collection, const std::vector<bool>& drop,
                                   const std::function<void(Json&, const Visit&)>& walk) {
  const std::size_t n = count_of(json, collection);
  if (drop.size() != n)
    return internal_error(std::string("removing ") + collection + ": " + std::to_string(drop.size()) + " flags for " +
                          std::to_string(n) + " objects");
  const auto removed = static_cast<std::size_t>(std::count(drop.begin(), drop.end(), true));
  if (removed == 0) return removed;
  std::vector<long long> new_index(n, -1);
  long long next = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!drop[i]) new_index[i] = next++;
  bool dangling = false;
  walk(json, [&](Json& ref) {
    const auto i = ref.get<long long>();
    if (i >= 0 && static_cast<std::size_t>(i) < n) dangling = dangling || new_index[i] < 0;
  });
  if (dangling) return internal_error(std::string("removing ") + collection + " would leave a reference to one");
  walk(json, [&](Json& ref) {
    const auto i = ref.get<long long>();
    if (i >= 0 && static_cast<std::size_t>(i) < n) ref = new_index[i];
  });
  Json kept = Json::array();
  Json& items = json[collection];
  for (std::size_t i = 0; i < n; ++i)
    if (!drop[i]) kept.push_back(std::move(items[i]));
  if (kept.empty())
    json.erase(collection);
  else
    items = std::move(kept);
  return removed;
}

}  // namespace

const char* collection_of(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kNode:
      return "nodes";
    case ObjectKind::kMesh:
      return "meshes";
    case ObjectKind::kSkin:
      return "skins";
    case ObjectKind::kMaterial:
      return "materials";
    case ObjectKind::kTexture:
      return "textures";
    case ObjectKind::kSampler:
      return "samplers";
    case ObjectKind::kImage:
      return "images";
    case ObjectKind::kAnimation:
      return "animations";
    case ObjectKind::kCamera:
      return "cameras";
    case ObjectKind::kScene:
      return "scenes";
    case ObjectKind::kAccessor:
      return "accessors";
    case ObjectKind::kBufferView:
      return "bufferViews";
  }
  return "";
}

void for_each_object_ref(Json& json, ObjectKind kind, const Visit& visit) {
  switch (kind) {
    case ObjectKind::kNode:
      for_each_in(json, "scenes", [&](Json& scene) { visit_ints(scene, "nodes", visit); });
      for_each_in(json, "nodes", [&](Json& node) { visit_ints(node, "children", visit); });
      for_each_in(json, "skins", [&](Json& skin) {
        visit_ints(skin, "joints", visit);
        visit_int(skin, "skeleton", visit);
      });
      for_each_in(json, "animations", [&](Json& animation) {
        for_each_in(animation, "channels", [&](Json& channel) {
          if (Json* target = member(channel, "target")) visit_int(*target, "node", visit);
        });
      });
      break;
    case ObjectKind::kMesh:
      for_each_in(json, "nodes", [&](Json& node) { visit_int(node, "mesh", visit); });
      break;
    case ObjectKind::kSkin:
      for_each_in(json, "nodes", [&](Json& node) { visit_int(node, "skin", visit); });
      break;
    case ObjectKind::kMaterial:
      for_each_in(json, "meshes", [&](Json& mesh) {
        for_each_in(mesh, "primitives", [&](Json& primitive) {
          visit_int(primitive, "material", visit);
          if (Json* variants = extension(primitive, "KHR_materials_variants"))
            for_each_in(*variants, "mappings", [&](Json& mapping) { visit_int(mapping, "material", visit); });
        });
      });
      break;
    case ObjectKind::kTexture:
      for_each_in(json, "materials", [&](Json& material) { visit_texture_infos(material, visit); });
      break;
    case ObjectKind::kSampler:
      for_each_in(json, "textures", [&](Json& texture) { visit_int(texture, "sampler", visit); });
      break;
    case ObjectKind::kImage:
      for_each_in(json, "textures", [&](Json& texture) {
        visit_int(texture, "source", visit);
        for (const std::string_view name : kImageSourceExtensions)
          if (Json* ext = extension(texture, std::string(name).c_str())) visit_int(*ext, "source", visit);
      });
      break;
    case ObjectKind::kAnimation:
      break;
    case ObjectKind::kCamera:
      for_each_in(json, "nodes", [&](Json& node) { visit_int(node, "camera", visit); });
      break;
    case ObjectKind::kScene:
      visit_int(json, "scene", visit);
      break;
    case ObjectKind::kAccessor:
      for_each_accessor_ref(json, visit);
      return;  // no KHR_animation_pointer path names an accessor
    case ObjectKind::kBufferView:
      for_each_buffer_view_ref(json, visit);
      return;
  }
  visit_pointers(json, collection_of(kind), visit);
}

std::string_view unvisited_reference_extension(const Json& json, ObjectKind kind) {
  auto used = json.find("extensionsUsed");
  if (used == json.end() || !used->is_array()) return {};
  for (const Json& name : *used) {
    if (!name.is_string()) continue;
    const auto& s = name.get_ref<const std::string&>();
    const auto exception =
        std::find_if(kUnvisited.begin(), kUnvisited.end(), [&](const Unvisited& u) { return u.extension == s; });
    const bool blocks = exception != kUnvisited.end()
                            ? (exception->kinds & bit(kind)) != 0
                            : !references_fully_known(Json{{"extensionsUsed", Json::array({s})}});
    if (blocks) return s;
  }
  return {};
}

std::vector<bool> referenced_objects(Json& json, ObjectKind kind) {
  const std::size_t n = count_of(json, collection_of(kind));
  std::vector<bool> used(n, false);
  for_each_object_ref(json, kind, [&](Json& ref) {
    const auto i = ref.get<long long>();
    if (i >= 0 && static_cast<std::size_t>(i) < n) used[i] = true;
  });
  return used;
}

Result<std::size_t> remove_objects(Json& json, ObjectKind kind, const std::vector<bool>& drop) {
  return remove_flagged(json, collection_of(kind), drop,
                        [kind](Json& j, const Visit& visit) { for_each_object_ref(j, kind, visit); });
}

}  // namespace anim
