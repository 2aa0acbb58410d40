// The load-time glTF checks of the JSON alone (validate.h): the depth scan of the text, one pass over
// the parsed JSON, the node hierarchy; validate_data.cpp checks the buffers' bytes.
#include "libanim/gltf/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <type_traits>
#include <utility>

#include "libanim/core/format.h"
#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/constants.h"

namespace anim {
namespace {

Error bad(std::string message, std::string pointer) {
  return make_error(ErrorCode::kBadInput, std::move(message), std::move(pointer));
}

std::string at(const std::string& where, const char* key) { return where + "/" + key; }
std::string at(const std::string& where, std::size_t index) { return where + "/" + std::to_string(index); }

// "a string", "an array", ... for messages.
std::string a_type(const Json& value) {
  const std::string name = value.type_name();
  const bool vowel = !name.empty() && std::string_view("aeiou").find(name[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + name;
}

Error wrong_type(const char* key, const char* expected, const Json& value, const std::string& where) {
  return bad(std::string("'") + key + "' must be " + expected + ", not " + a_type(value), at(where, key));
}

const Json* find(const Json& object, const char* key) {
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

bool is_index_value(const Json& v) {
  return v.is_number_unsigned() || (v.is_number_integer() && v.get<long long>() >= 0);
}

// A non-negative integer property: nullopt when absent (an error when `required`).
Result<std::optional<std::size_t>> get_size(const Json& object, const char* key, const std::string& where,
                                            bool required = false) {
  const Json* v = find(object, key);
  if (!v) {
    if (required) return bad(std::string("missing required property '") + key + "'", where);
    return std::optional<std::size_t>{};
  }
  if (!is_index_value(*v)) return bad(std::string("'") + key + "' must be a non-negative integer", at(where, key));
  return std::optional<std::size_t>{v->get<std::size_t>()};
}

// An index into a collection of `count` objects: nullopt when absent (an error when `required`).
Result<std::optional<std::size_t>> get_index(const Json& object, const char* key, const std::string& where,
                                             std::size_t count, const char* noun, bool required = false) {
  auto v = get_size(object, key, where, required);
  if (!v) return v.error();
  if (*v && **v >= count)
    return bad(std::string("'") + key + "' " + std::to_string(**v) + " is out of range (" + std::to_string(count) +
                   " " + noun + ")",
               at(where, key));
  return v;
}

// An index at position `k` of an array (children, joints, scene nodes).
Result<std::size_t> element_index(const Json& array, std::size_t k, const std::string& where, std::size_t count,
                                  const char* what) {
  const Json& v = array[k];
  if (!is_index_value(v))
    return bad(std::string("must be a ") + what + " index, not " + (v.is_number() ? v.dump() : a_type(v)),
               at(where, k));
  const auto i = v.get<std::size_t>();
  if (i >= count)
    return bad(
        std::string(what) + " " + std::to_string(i) + " is out of range (" + std::to_string(count) + " " + what + "s)",
        at(where, k));
  return i;
}

// A property of one JSON type (`is` tells which): nullptr when absent (an error when `required`).
Result<const Json*> get_typed(const Json& object, const char* key, const std::string& where, bool required,
                              bool (Json::*is)() const noexcept, const char* expected) {
  const Json* v = find(object, key);
  if (!v) {
    if (required) return bad(std::string("missing required property '") + key + "'", where);
    return v;
  }
  if (!((*v).*is)()) return wrong_type(key, expected, *v, where);
  return v;
}

Result<const Json*> get_array(const Json& object, const char* key, const std::string& where, bool required = false,
                              bool non_empty = false) {
  auto v = get_typed(object, key, where, required, &Json::is_array, "an array");
  if (v && *v && non_empty && (*v)->empty()) return bad(std::string("'") + key + "' must not be empty", at(where, key));
  return v;
}

Result<const Json*> get_object(const Json& object, const char* key, const std::string& where, bool required = false) {
  return get_typed(object, key, where, required, &Json::is_object, "an object");
}

Result<const Json*> get_string(const Json& object, const char* key, const std::string& where, bool required = false) {
  return get_typed(object, key, where, required, &Json::is_string, "a string");
}

Result<void> check_bool(const Json& object, const char* key, const std::string& where) {
  const Json* v = find(object, key);
  if (v && !v->is_boolean()) return wrong_type(key, "true or false", *v, where);
  return {};
}

// An array of finite numbers; `size` 0 accepts any length.
Result<const Json*> get_numbers(const Json& object, const char* key, const std::string& where, std::size_t size) {
  auto a = get_array(object, key, where);
  if (!a) return a.error();
  if (!*a) return a;
  if (size != 0 && (*a)->size() != size)
    return bad(std::string("'") + key + "' must hold " + std::to_string(size) + " numbers, not " +
                   std::to_string((*a)->size()),
               at(where, key));
  for (std::size_t i = 0; i < (*a)->size(); ++i) {
    const Json& v = (**a)[i];
    if (!v.is_number()) return bad("must be a number, not " + a_type(v), at(at(where, key), i));
    // libanim computes in float: a double past float's range would become infinite there.
    if (!(std::fabs(v.get<double>()) <= std::numeric_limits<float>::max()))
      return bad("must be a finite number within float range, not " + v.dump(), at(at(where, key), i));
  }
  return a;
}

// The accessor facts the later checks need, gathered once.
struct AccessorInfo {
  int component_type = 0;
  int components = 0;
  std::string type;
  bool normalized = false;
  std::size_t count = 0;
  bool has_view = false;
  bool has_bounds = false;
  std::size_t total_offset = 0;  // bufferView byteOffset + accessor byteOffset
  bool strided = false;          // its bufferView has a byteStride
};

bool is_unsigned_int_type(int ct) {
  return ct == kComponentUnsignedByte || ct == kComponentUnsignedShort || ct == kComponentUnsignedInt;
}

// A componentType for messages: glTF's name, or "unknown".
const char* component_name(int ct) {
  const char* name = component_type_name(ct);
  return name ? name : "unknown";
}

std::string format_of(const AccessorInfo& a) {
  return a.type + " " + (a.normalized ? "normalized " : "") + component_name(a.component_type);
}

// One accepted (componentType, normalized) pair of an attribute or sampler output.
struct Component {
  int type;
  bool normalized;
};

class Validator {
 public:
  explicit Validator(const Json& json) : json_(json) {
    for (const char* c : {"nodes", "meshes", "skins", "accessors", "bufferViews", "buffers", "animations", "scenes",
                          "cameras", "images", "textures", "samplers", "materials"})
      counts_[c] = count_of(json, c);
    if (const Json* used = find(json, "extensionsUsed"); used && used->is_array())
      for (const Json& e : *used)
        if (e.is_string()) used_.insert(e.get<std::string>());
    quantized_ = extension_used("KHR_mesh_quantization");
  }

  Result<void> run() {
    ANIM_TRY(check_collections());
    ANIM_TRY(check_extension_lists());
    ANIM_TRY(check_buffers());
    ANIM_TRY(check_buffer_views());
    ANIM_TRY(check_accessors());
    ANIM_TRY(check_images_textures_materials());
    ANIM_TRY(check_meshes());
    ANIM_TRY(check_nodes());
    ANIM_TRY(check_scenes());
    ANIM_TRY(check_skins());
    ANIM_TRY(check_animations());
    return {};
  }

 private:
  std::size_t count(const char* collection) const { return counts_.at(collection); }
  const Json& item(const char* collection, std::size_t i) const { return json_[collection][i]; }

  bool extension_used(const std::string& name) const { return used_.count(name) > 0; }

  // Every top-level collection an array of objects with a string name and an object of extensions.
  Result<void> check_collections() const {
    for (const auto& [collection, n] : counts_) {
      const Json* c = find(json_, collection.c_str());
      if (c && !c->is_array()) return wrong_type(collection.c_str(), "an array", *c, "");
      for (std::size_t i = 0; i < n; ++i) {
        const std::string where = pointer_to(collection.c_str(), i);
        const Json& o = (*c)[i];
        if (!o.is_object()) return bad("must be an object, not " + a_type(o), where);
        ANIM_TRY(get_string(o, "name", where));
        ANIM_TRY(get_object(o, "extensions", where));
      }
    }
    for (const char* key : {"extensions", "asset"}) ANIM_TRY(get_object(json_, key, ""));
    return {};
  }

  Result<void> check_extension_lists() const {
    for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
      auto a = get_array(json_, list, "");
      if (!a) return a.error();
      if (!*a) continue;
      for (std::size_t i = 0; i < (*a)->size(); ++i) {
        const Json& e = (**a)[i];
        if (!e.is_string()) return bad("an extension name must be a string, not " + a_type(e), at(at("", list), i));
        if (std::string_view(list) == "extensionsRequired" && !extension_used(e.get_ref<const std::string&>()))
          return bad("'" + e.get<std::string>() + "' is required but not in extensionsUsed", at(at("", list), i));
      }
    }
    return {};
  }

  Result<void> check_buffers() {
    byte_length_.resize(count("buffers"));
    for (std::size_t i = 0; i < count("buffers"); ++i) {
      const std::string where = pointer_to("buffers", i);
      const Json& buffer = item("buffers", i);
      auto length = get_size(buffer, "byteLength", where, true);
      if (!length) return length.error();
      byte_length_[i] = **length;
      ANIM_TRY(get_string(buffer, "uri", where));
    }
    return {};
  }

  Result<void> check_buffer_views() const {
    for (std::size_t i = 0; i < count("bufferViews"); ++i) {
      const std::string where = pointer_to("bufferViews", i);
      const Json& view = item("bufferViews", i);
      auto buffer = get_index(view, "buffer", where, count("buffers"), "buffers", true);
      if (!buffer) return buffer.error();
      auto offset = get_size(view, "byteOffset", where);
      if (!offset) return offset.error();
      auto length = get_size(view, "byteLength", where, true);
      if (!length) return length.error();
      const std::size_t o = offset->value_or(0), l = **length, size = byte_length_[**buffer];
      if (o > size || l > size - o)
        return bad("bufferView [" + std::to_string(o) + ", " + std::to_string(o + l) + ") lies outside its buffer of " +
                       std::to_string(size) + " bytes",
                   where);
      auto stride = get_size(view, "byteStride", where);
      if (!stride) return stride.error();
      if (*stride && (**stride < 4 || **stride > 252 || **stride % 4 != 0))
        return bad("byteStride must be a multiple of 4 in [4, 252]", at(where, "byteStride"));
      auto target = get_size(view, "target", where);
      if (!target) return target.error();
      if (*target && **target != 34962 && **target != 34963)
        return bad("'target' must be 34962 (ARRAY_BUFFER) or 34963 (ELEMENT_ARRAY_BUFFER)", at(where, "target"));
    }
    return {};
  }

  Result<void> check_accessors() {
    accessors_.resize(count("accessors"));
    for (std::size_t i = 0; i < count("accessors"); ++i) {
      const std::string where = pointer_to("accessors", i);
      const Json& acc = item("accessors", i);
      AccessorInfo& a = accessors_[i];
      auto n = get_size(acc, "count", where, true);
      if (!n) return n.error();
      if (**n == 0) return bad("'count' must be at least 1", at(where, "count"));
      a.count = **n;
      const Json* ct = find(acc, "componentType");
      if (!ct) return bad("missing required property 'componentType'", where);
      if (!ct->is_number_integer()) return wrong_type("componentType", "an integer", *ct, where);
      a.component_type = ct->get<int>();
      if (component_size(a.component_type) == 0 || ct->get<long long>() != a.component_type)
        return bad("unknown componentType " + ct->dump() + " (5120, 5121, 5122, 5123, 5125 or 5126)",
                   at(where, "componentType"));
      const Json* type = find(acc, "type");
      if (!type || !type->is_string()) return bad("missing required property 'type'", where);
      a.type = type->get<std::string>();
      a.components = type_components(a.type);
      if (a.components == 0) return bad("unknown type '" + a.type + "'", at(where, "type"));
      ANIM_TRY(check_bool(acc, "normalized", where));
      a.normalized = acc.value("normalized", false);
      if (a.normalized && (a.component_type == kComponentFloat || a.component_type == kComponentUnsignedInt))
        return bad(std::string("'normalized' is only for BYTE, UNSIGNED_BYTE, SHORT and UNSIGNED_SHORT, not ") +
                       component_name(a.component_type),
                   at(where, "normalized"));
      for (const char* bound : {"min", "max"}) {
        auto b = get_numbers(acc, bound, where, static_cast<std::size_t>(a.components));
        if (!b) return b.error();
      }
      a.has_bounds = acc.contains("min") && acc.contains("max");
      auto view = get_index(acc, "bufferView", where, count("bufferViews"), "bufferViews");
      if (!view) return view.error();
      auto offset = get_size(acc, "byteOffset", where);
      if (!offset) return offset.error();
      auto layout = accessor_layout(json_, i);
      if (!layout) return layout.error();
      const auto csize = static_cast<std::size_t>(component_size(a.component_type));
      if (*view) {
        a.has_view = true;
        const Json& v = item("bufferViews", **view);
        const std::size_t view_offset = v.value("byteOffset", std::size_t{0});
        const std::size_t view_length = v["byteLength"].get<std::size_t>();
        const std::size_t o = offset->value_or(0);
        a.total_offset = view_offset + o;
        a.strided = v.contains("byteStride");
        if (o % csize != 0 || a.total_offset % csize != 0)
          return bad("byteOffset " + std::to_string(o) + " (at " + std::to_string(a.total_offset) +
                         " in the buffer) is not a multiple of the component size " + std::to_string(csize),
                     at(where, "byteOffset"));
        if (layout->stride < layout->element_size)
          return bad("its bufferView's byteStride " + std::to_string(layout->stride) +
                         " is less than the element size " + std::to_string(layout->element_size),
                     where);
        // Overflow-safe: the last element starts at o + (count - 1) * stride.
        const bool fits = o <= view_length && (a.count - 1) <= (view_length - o) / layout->stride &&
                          layout->element_size <= view_length - o - (a.count - 1) * layout->stride;
        if (!fits)
          return bad(std::to_string(a.count) + " elements of " + std::to_string(layout->element_size) +
                         " bytes (stride " + std::to_string(layout->stride) + ") from byteOffset " + std::to_string(o) +
                         " do not fit: bufferView " + std::to_string(**view) + " has " + std::to_string(view_length) +
                         " bytes",
                     where);
      } else if (*offset) {
        return bad("'byteOffset' without a 'bufferView'", at(where, "byteOffset"));
      }
      ANIM_TRY(check_sparse(acc, a, *layout, where));
    }
    return {};
  }

  Result<void> check_sparse(const Json& acc, const AccessorInfo& a, const AccessorLayout& layout,
                            const std::string& accessor_where) const {
    auto sparse = get_object(acc, "sparse", accessor_where);
    if (!sparse) return sparse.error();
    if (!*sparse) return {};
    const std::string where = at(accessor_where, "sparse");
    auto n = get_size(**sparse, "count", where, true);
    if (!n) return n.error();
    if (**n == 0 || **n > a.count)
      return bad("sparse count " + std::to_string(**n) + " must be in [1, " + std::to_string(a.count) +
                     "] (the accessor's count)",
                 at(where, "count"));
    for (const char* part : {"indices", "values"}) {
      const std::string pw = at(where, part);
      const Json* p = find(**sparse, part);
      if (!p || !p->is_object()) return bad("missing sparse." + std::string(part), pw);
      ANIM_TRY(get_object(*p, "extensions", pw));
      auto view = get_index(*p, "bufferView", pw, count("bufferViews"), "bufferViews", true);
      if (!view) return view.error();
      auto offset = get_size(*p, "byteOffset", pw);
      if (!offset) return offset.error();
      std::size_t element = layout.element_size;
      if (std::string_view(part) == "indices") {
        const Json* ct = find(*p, "componentType");
        if (!ct || !ct->is_number_integer() || !is_unsigned_int_type(ct->get<int>()) ||
            ct->get<long long>() != ct->get<int>())
          return bad("sparse indices' componentType must be 5121, 5123 or 5125 (unsigned integers)",
                     at(pw, "componentType"));
        element = static_cast<std::size_t>(component_size(ct->get<int>()));
      }
      const Json& v = item("bufferViews", **view);
      if (v.contains("byteStride")) return bad("a sparse bufferView must not have a byteStride", at(pw, "bufferView"));
      const std::size_t view_length = v["byteLength"].get<std::size_t>();
      const std::size_t o = offset->value_or(0);
      if (o > view_length || **n > (view_length - o) / element)
        return bad("sparse " + std::string(part) + " need " + std::to_string(**n) + " x " + std::to_string(element) +
                       " bytes from byteOffset " + std::to_string(o) + ", but bufferView " + std::to_string(**view) +
                       " has " + std::to_string(view_length),
                   pw);
    }
    return {};
  }

  // textures -> images and samplers; materials -> textures; only their indices (libanim passes them through).
  Result<void> check_images_textures_materials() const {
    for (std::size_t i = 0; i < count("images"); ++i) {
      const std::string where = pointer_to("images", i);
      const Json& image = item("images", i);
      ANIM_TRY(get_index(image, "bufferView", where, count("bufferViews"), "bufferViews"));
      ANIM_TRY(get_string(image, "uri", where));
      ANIM_TRY(get_string(image, "mimeType", where));
      if (image.contains("bufferView") && image.contains("uri"))
        return bad("an image has a 'uri' or a 'bufferView', not both", where);
      if (!image.contains("bufferView") && !image.contains("uri"))
        return bad("an image needs a 'uri' or a 'bufferView'", where);
      if (image.contains("bufferView") && !image.contains("mimeType"))
        return bad("an image in a bufferView needs a 'mimeType'", where);
    }
    for (std::size_t i = 0; i < count("textures"); ++i) {
      const std::string where = pointer_to("textures", i);
      ANIM_TRY(get_index(item("textures", i), "source", where, count("images"), "images"));
      ANIM_TRY(get_index(item("textures", i), "sampler", where, count("samplers"), "samplers"));
    }
    for (std::size_t i = 0; i < count("materials"); ++i) {
      const std::string where = pointer_to("materials", i);
      const Json& m = item("materials", i);
      ANIM_TRY(texture_info(m, "normalTexture", where));
      ANIM_TRY(texture_info(m, "occlusionTexture", where));
      ANIM_TRY(texture_info(m, "emissiveTexture", where));
      auto pbr = get_object(m, "pbrMetallicRoughness", where);
      if (!pbr) return pbr.error();
      if (*pbr) {
        ANIM_TRY(texture_info(**pbr, "baseColorTexture", at(where, "pbrMetallicRoughness")));
        ANIM_TRY(texture_info(**pbr, "metallicRoughnessTexture", at(where, "pbrMetallicRoughness")));
      }
    }
    return {};
  }

  Result<void> texture_info(const Json& object, const char* key, const std::string& where) const {
    auto info = get_object(object, key, where);
    if (!info) return info.error();
    if (*info) ANIM_TRY(get_index(**info, "index", at(where, key), count("textures"), "textures", true));
    return {};
  }

  // The accessor index at object[key] (validated in range); nullopt when absent.
  Result<std::optional<std::size_t>> accessor_ref(const Json& object, const char* key, const std::string& where,
                                                  bool required = false) const {
    return get_index(object, key, where, count("accessors"), "accessors", required);
  }

  // Every value of an object of semantic -> accessor index (mesh attributes, morph targets, instancing).
  Result<void> accessor_map(const Json& map, const std::string& where) const {
    for (const auto& [semantic, value] : map.items()) {
      const std::string w = pointer_append(where, semantic);
      if (!is_index_value(value)) return bad(semantic + " must be an accessor index, not " + a_type(value), w);
      if (value.get<std::size_t>() >= count("accessors"))
        return bad(semantic + " names accessor " + std::to_string(value.get<std::size_t>()) + ", but the file has " +
                       std::to_string(count("accessors")),
                   w);
    }
    return {};
  }

  // The formats glTF allows a vertex attribute (KHR_mesh_quantization widens some); empty: any.
  std::vector<Component> attribute_components(const std::string& semantic, bool target) const {
    const Component f{kComponentFloat, false};
    const Component b{kComponentByte, false}, bn{kComponentByte, true}, ub{kComponentUnsignedByte, false},
        ubn{kComponentUnsignedByte, true}, s{kComponentShort, false}, sn{kComponentShort, true},
        us{kComponentUnsignedShort, false}, usn{kComponentUnsignedShort, true};
    if (semantic == "POSITION") return quantized_ ? std::vector{f, b, bn, ub, ubn, s, sn, us, usn} : std::vector{f};
    if (semantic == "NORMAL" || semantic == "TANGENT") return quantized_ ? std::vector{f, bn, sn} : std::vector{f};
    if (target) return {};
    if (semantic.starts_with("TEXCOORD_"))
      return quantized_ ? std::vector{f, b, bn, ub, ubn, s, sn, us, usn} : std::vector{f, ubn, usn};
    if (semantic.starts_with("COLOR_")) return {f, ubn, usn};
    if (semantic.starts_with("JOINTS_")) return {ub, us};
    if (semantic.starts_with("WEIGHTS_")) return {f, ubn, usn};
    return {};
  }

  static std::vector<std::string> attribute_types(const std::string& semantic, bool target) {
    if (semantic == "POSITION" || semantic == "NORMAL") return {"VEC3"};
    if (semantic == "TANGENT") return {target ? "VEC3" : "VEC4"};
    if (target) return {};
    if (semantic.starts_with("TEXCOORD_")) return {"VEC2"};
    if (semantic.starts_with("COLOR_")) return {"VEC3", "VEC4"};
    if (semantic.starts_with("JOINTS_") || semantic.starts_with("WEIGHTS_")) return {"VEC4"};
    return {};
  }

  static bool format_allowed(const AccessorInfo& a, const std::vector<std::string>& types,
                             const std::vector<Component>& components) {
    const bool type_ok = types.empty() || std::find(types.begin(), types.end(), a.type) != types.end();
    const bool component_ok =
        components.empty() || std::any_of(components.begin(), components.end(), [&](const Component& c) {
          return c.type == a.component_type && c.normalized == a.normalized;
        });
    return type_ok && component_ok;
  }

  // A primitive's attributes (or one morph target): formats, equal counts, 4-byte aligned vertex data.
  Result<void> check_vertex_accessors(const Json& map, const std::string& where, bool target,
                                      std::optional<std::size_t>& vertex_count) const {
    ANIM_TRY(accessor_map(map, where));
    for (const auto& [semantic, value] : map.items()) {
      const std::string w = pointer_append(where, semantic);
      const AccessorInfo& a = accessors_[value.get<std::size_t>()];
      if (!format_allowed(a, attribute_types(semantic, target), attribute_components(semantic, target)))
        return bad(
            semantic + " cannot be " + format_of(a) + " (accessor " + std::to_string(value.get<std::size_t>()) + ")",
            w);
      if (a.has_view && a.total_offset % 4 != 0)
        return bad(semantic + ": vertex data must start on a 4-byte boundary (accessor " +
                       std::to_string(value.get<std::size_t>()) + " starts at byte " + std::to_string(a.total_offset) +
                       ")",
                   w);
      if (vertex_count && a.count != *vertex_count)
        return bad(semantic + " has " + std::to_string(a.count) + " elements, the other attributes " +
                       std::to_string(*vertex_count),
                   w);
      vertex_count = a.count;
      if (semantic == "POSITION" && !target && !a.has_bounds)
        return bad("a POSITION accessor needs 'min' and 'max'", pointer_to("accessors", value.get<std::size_t>()));
    }
    return {};
  }

  Result<void> check_meshes() {
    mesh_targets_.assign(count("meshes"), 0);
    for (std::size_t m = 0; m < count("meshes"); ++m) {
      const std::string where = pointer_to("meshes", m);
      const Json& mesh = item("meshes", m);
      auto prims = get_array(mesh, "primitives", where, true, true);
      if (!prims) return prims.error();
      std::optional<std::size_t> targets;
      for (std::size_t p = 0; p < (*prims)->size(); ++p) {
        const std::string pw = at(at(where, "primitives"), p);
        const Json& prim = (**prims)[p];
        if (!prim.is_object()) return bad("a primitive must be an object, not " + a_type(prim), pw);
        ANIM_TRY(get_object(prim, "extensions", pw));
        auto attributes = get_object(prim, "attributes", pw, true);
        if (!attributes) return attributes.error();
        std::optional<std::size_t> vertex_count;
        ANIM_TRY(check_vertex_accessors(**attributes, at(pw, "attributes"), false, vertex_count));
        auto indices = accessor_ref(prim, "indices", pw);
        if (!indices) return indices.error();
        if (*indices) {
          const AccessorInfo& a = accessors_[**indices];
          if (a.type != "SCALAR" || !is_unsigned_int_type(a.component_type) || a.normalized)
            return bad("indices must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, not " + format_of(a),
                       at(pw, "indices"));
          if (a.strided) return bad("the bufferView of indices must not have a byteStride", at(pw, "indices"));
        }
        auto mode = get_size(prim, "mode", pw);
        if (!mode) return mode.error();
        if (*mode && **mode > 6) return bad("'mode' must be 0 to 6, not " + std::to_string(**mode), at(pw, "mode"));
        ANIM_TRY(get_index(prim, "material", pw, count("materials"), "materials"));
        auto t = get_array(prim, "targets", pw, false, true);
        if (!t) return t.error();
        const std::size_t n = *t ? (*t)->size() : 0;
        for (std::size_t k = 0; k < n; ++k) {
          const std::string tw = at(at(pw, "targets"), k);
          const Json& target = (**t)[k];
          if (!target.is_object()) return bad("a morph target must be an object, not " + a_type(target), tw);
          ANIM_TRY(check_vertex_accessors(target, tw, true, vertex_count));
        }
        if (targets && *targets != n)
          return bad("every primitive of a mesh must have the same number of morph targets (" +
                         std::to_string(*targets) + ", here " + std::to_string(n) + ")",
                     pw);
        targets = n;
        ANIM_TRY(check_draco(prim, pw));
      }
      mesh_targets_[m] = targets.value_or(0);
      auto weights = get_numbers(mesh, "weights", where, 0);
      if (!weights) return weights.error();
      if (*weights && (*weights)->size() != mesh_targets_[m])
        return bad("'weights' holds " + std::to_string((*weights)->size()) + " values for " +
                       std::to_string(mesh_targets_[m]) + " morph targets",
                   at(where, "weights"));
    }
    return {};
  }

  Result<void> check_draco(const Json& prim, const std::string& pw) const {
    const Json* ext = find(prim, "extensions");
    if (!ext) return {};
    const std::string where = pw + "/extensions/KHR_draco_mesh_compression";
    const Json* draco = find(*ext, "KHR_draco_mesh_compression");
    if (!draco) return {};
    if (!draco->is_object()) return bad("must be an object, not " + a_type(*draco), where);
    ANIM_TRY(get_index(*draco, "bufferView", where, count("bufferViews"), "bufferViews", true));
    auto attributes = get_object(*draco, "attributes", where, true);
    if (!attributes) return attributes.error();
    for (const auto& [semantic, id] : (*attributes)->items())
      if (!is_index_value(id))
        return bad("a Draco attribute id must be a non-negative integer, not " + a_type(id),
                   pointer_append(at(where, "attributes"), semantic));
    return {};
  }

  Result<void> check_nodes() {
    for (std::size_t i = 0; i < count("nodes"); ++i) {
      const std::string where = pointer_to("nodes", i);
      const Json& node = item("nodes", i);
      auto mesh = get_index(node, "mesh", where, count("meshes"), "meshes");
      if (!mesh) return mesh.error();
      auto skin = get_index(node, "skin", where, count("skins"), "skins");
      if (!skin) return skin.error();
      if (*skin && !*mesh) return bad("a node with a 'skin' needs a 'mesh'", at(where, "skin"));
      ANIM_TRY(get_index(node, "camera", where, count("cameras"), "cameras"));
      ANIM_TRY(get_numbers(node, "translation", where, 3));
      auto rotation = get_numbers(node, "rotation", where, 4);
      if (!rotation) return rotation.error();
      if (*rotation) ANIM_TRY(check_unit_quaternion(**rotation, at(where, "rotation")));
      ANIM_TRY(get_numbers(node, "scale", where, 3));
      ANIM_TRY(get_numbers(node, "matrix", where, 16));
      if (node.contains("matrix") &&
          (node.contains("translation") || node.contains("rotation") || node.contains("scale")))
        return bad("a node has a 'matrix' or translation/rotation/scale, not both", at(where, "matrix"));
      auto weights = get_numbers(node, "weights", where, 0);
      if (!weights) return weights.error();
      if (*weights) {
        const std::size_t targets = *mesh ? mesh_targets_[**mesh] : 0;
        if ((*weights)->size() != targets || targets == 0)
          return bad("'weights' holds " + std::to_string((*weights)->size()) + " values, but the node's mesh has " +
                         std::to_string(targets) + " morph targets",
                     at(where, "weights"));
      }
      ANIM_TRY(check_instancing(node, where));
    }
    auto parents = node_parents(json_);
    if (!parents) return parents.error();
    parents_ = std::move(*parents);
    return {};
  }

  // A node rotation: components in [-1, 1] (glTF's schema) and unit length. 1e-4 is looser than a
  // validator's bound on purpose: a file it accepts is never refused here.
  static Result<void> check_unit_quaternion(const Json& q, const std::string& where) {
    double length2 = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double v = q[i].get<double>();
      if (v < -1 || v > 1) return bad("a rotation component must be in [-1, 1], not " + q[i].dump(), at(where, i));
      length2 += v * v;
    }
    if (std::fabs(std::sqrt(length2) - 1) > 1e-4)
      return bad("rotation must be a unit quaternion (length " + Json(std::sqrt(length2)).dump() + ")", where);
    return {};
  }

  Result<void> check_instancing(const Json& node, const std::string& where) const {
    const Json* ext = find(node, "extensions");
    const Json* inst = ext ? find(*ext, "EXT_mesh_gpu_instancing") : nullptr;
    if (!inst) return {};
    const std::string iw = where + "/extensions/EXT_mesh_gpu_instancing";
    if (!inst->is_object()) return bad("must be an object, not " + a_type(*inst), iw);
    auto attributes = get_object(*inst, "attributes", iw);
    if (!attributes) return attributes.error();
    if (*attributes) ANIM_TRY(accessor_map(**attributes, at(iw, "attributes")));
    return {};
  }

  Result<void> check_scenes() const {
    for (std::size_t s = 0; s < count("scenes"); ++s) {
      const std::string where = pointer_to("scenes", s);
      auto nodes = get_array(item("scenes", s), "nodes", where);
      if (!nodes) return nodes.error();
      if (!*nodes) continue;
      std::set<std::size_t> seen;
      for (std::size_t k = 0; k < (*nodes)->size(); ++k) {
        auto n = element_index(**nodes, k, at(where, "nodes"), count("nodes"), "node");
        if (!n) return n.error();
        if (!seen.insert(*n).second)
          return bad("node " + std::to_string(*n) + " is listed twice", at(at(where, "nodes"), k));
        if (parents_[*n] >= 0)
          return bad(
              "node " + std::to_string(*n) + " is a child of node " + std::to_string(parents_[*n]) + ", not a root",
              at(at(where, "nodes"), k));
      }
    }
    ANIM_TRY(get_index(json_, "scene", "", count("scenes"), "scenes"));
    return {};
  }

  Result<void> check_skins() const {
    for (std::size_t s = 0; s < count("skins"); ++s) {
      const std::string where = pointer_to("skins", s);
      const Json& skin = item("skins", s);
      auto joints = get_array(skin, "joints", where, true, true);
      if (!joints) return joints.error();
      std::set<std::size_t> seen;
      for (std::size_t k = 0; k < (*joints)->size(); ++k) {
        auto n = element_index(**joints, k, at(where, "joints"), count("nodes"), "node");
        if (!n) return n.error();
        if (!seen.insert(*n).second)
          return bad("node " + std::to_string(*n) + " is listed twice", at(at(where, "joints"), k));
      }
      ANIM_TRY(get_index(skin, "skeleton", where, count("nodes"), "nodes"));
      auto ibm = accessor_ref(skin, "inverseBindMatrices", where);
      if (!ibm) return ibm.error();
      if (*ibm) {
        const AccessorInfo& a = accessors_[**ibm];
        const std::string iw = at(where, "inverseBindMatrices");
        if (a.type != "MAT4" || a.component_type != kComponentFloat)
          return bad("inverse bind matrices must be MAT4 FLOAT, not " + format_of(a) + " (accessor " +
                         std::to_string(**ibm) + ")",
                     iw);
        if (a.count < (*joints)->size())
          return bad("accessor " + std::to_string(**ibm) + " holds " + std::to_string(a.count) +
                         " inverse bind matrices for " + std::to_string((*joints)->size()) + " joints",
                     iw);
      }
    }
    return {};
  }

  // The formats of a sampler's output for each path glTF defines (KHR_animation_pointer: any).
  static bool output_allowed(const AccessorInfo& a, const std::string& path) {
    const Component f{kComponentFloat, false};
    const std::vector<Component> normalized_ints{f,
                                                 {kComponentByte, true},
                                                 {kComponentUnsignedByte, true},
                                                 {kComponentShort, true},
                                                 {kComponentUnsignedShort, true}};
    if (path == "translation" || path == "scale") return format_allowed(a, {"VEC3"}, {f});
    if (path == "rotation") return format_allowed(a, {"VEC4"}, normalized_ints);
    if (path == "weights") return format_allowed(a, {"SCALAR"}, normalized_ints);
    return true;
  }

  Result<void> check_animations() const {
    for (std::size_t i = 0; i < count("animations"); ++i) {
      const std::string where = pointer_to("animations", i);
      const Json& animation = item("animations", i);
      auto samplers = get_array(animation, "samplers", where, true, true);
      if (!samplers) return samplers.error();
      auto channels = get_array(animation, "channels", where, true, true);
      if (!channels) return channels.error();
      for (std::size_t s = 0; s < (*samplers)->size(); ++s)
        ANIM_TRY(check_sampler((**samplers)[s], at(at(where, "samplers"), s)));
      std::set<std::pair<std::size_t, std::string>> targets;
      for (std::size_t c = 0; c < (*channels)->size(); ++c) {
        const std::string cw = at(at(where, "channels"), c);
        const Json& channel = (**channels)[c];
        if (!channel.is_object()) return bad("a channel must be an object, not " + a_type(channel), cw);
        ANIM_TRY(get_object(channel, "extensions", cw));
        auto sampler = get_index(channel, "sampler", cw, (*samplers)->size(), "samplers in this animation", true);
        if (!sampler) return sampler.error();
        auto target = get_object(channel, "target", cw, true);
        if (!target) return target.error();
        const std::string tw = at(cw, "target");
        ANIM_TRY(get_object(**target, "extensions", tw));
        auto node = get_index(**target, "node", tw, count("nodes"), "nodes");
        if (!node) return node.error();
        auto path = get_string(**target, "path", tw, true);
        if (!path) return path.error();
        const std::string p = (*path)->get<std::string>();
        // Another path may belong to an extension libanim does not know: valid, but its channels
        // could not be kept correct through an edit (track-copy would write them without a path).
        if (p != "translation" && p != "rotation" && p != "scale" && p != "weights" && p != "pointer")
          return make_error(ErrorCode::kUnsupported,
                            "channel path '" + p.substr(0, 64) +
                                "' is not translation, rotation, scale, weights or pointer (KHR_animation_pointer)",
                            at(tw, "path"));
        ANIM_TRY(check_pointer_target(**target, tw, p == "pointer"));
        if (*node && !targets.insert({**node, p}).second)
          return bad("a second channel targets node " + std::to_string(**node) + " " + p, tw);
        ANIM_TRY(check_output((**samplers)[**sampler], at(at(where, "samplers"), **sampler), p, *node, tw));
      }
    }
    return {};
  }

  // KHR_animation_pointer on a channel target: required for path "pointer", checked wherever present.
  static Result<void> check_pointer_target(const Json& target, const std::string& tw, bool required) {
    const Json* ext = find(target, "extensions");
    const Json* ap = ext ? find(*ext, "KHR_animation_pointer") : nullptr;
    const std::string aw = tw + "/extensions/KHR_animation_pointer";
    if (!ap && !required) return {};
    if (!ap || !ap->is_object()) return bad("a 'pointer' target needs the KHR_animation_pointer object", tw);
    auto pointer = get_string(*ap, "pointer", aw, true);
    if (!pointer) return pointer.error();
    if ((*pointer)->get_ref<const std::string&>().rfind('/', 0) != 0)
      return bad("'pointer' must be a JSON pointer starting with '/'", at(aw, "pointer"));
    return {};
  }

  Result<void> check_sampler(const Json& sampler, const std::string& sw) const {
    if (!sampler.is_object()) return bad("a sampler must be an object, not " + a_type(sampler), sw);
    ANIM_TRY(get_object(sampler, "extensions", sw));
    auto interpolation = get_string(sampler, "interpolation", sw);
    if (!interpolation) return interpolation.error();
    if (*interpolation) {
      const auto& s = (*interpolation)->get_ref<const std::string&>();
      if (s != "LINEAR" && s != "STEP" && s != "CUBICSPLINE")
        return bad("'interpolation' must be LINEAR, STEP or CUBICSPLINE, not '" + s + "'", at(sw, "interpolation"));
    }
    auto input = accessor_ref(sampler, "input", sw, true);
    if (!input) return input.error();
    auto output = accessor_ref(sampler, "output", sw, true);
    if (!output) return output.error();
    const AccessorInfo& in = accessors_[**input];
    if (in.type != "SCALAR" || in.component_type != kComponentFloat || in.normalized)
      return bad(
          "a sampler input must be SCALAR FLOAT, not " + format_of(in) + " (accessor " + std::to_string(**input) + ")",
          at(sw, "input"));
    if (!in.has_bounds) return bad("a sampler input accessor needs 'min' and 'max'", pointer_to("accessors", **input));
    return {};
  }

  // The output of the sampler a channel uses: a format and a count that fit the channel's path.
  Result<void> check_output(const Json& sampler, const std::string& sw, const std::string& path,
                            std::optional<std::size_t> node, const std::string& tw) const {
    const std::size_t input = sampler["input"].get<std::size_t>(), output = sampler["output"].get<std::size_t>();
    const AccessorInfo& out = accessors_[output];
    if (!output_allowed(out, path))
      return bad("the output of a " + path + " sampler cannot be " + format_of(out) + " (accessor " +
                     std::to_string(output) + ")",
                 at(sw, "output"));
    if (path != "translation" && path != "rotation" && path != "scale" && path != "weights") return {};
    const bool cubic = sampler.value("interpolation", "LINEAR") == "CUBICSPLINE";
    std::size_t per_key = cubic ? 3 : 1;
    if (path == "weights" && node) {
      const Json& n = item("nodes", *node);
      const std::size_t targets = n.contains("mesh") ? mesh_targets_[n["mesh"].get<std::size_t>()] : 0;
      if (targets == 0)
        return bad("a weights channel targets node " + std::to_string(*node) + ", which has no morph targets", tw);
      per_key *= targets;
    }
    const std::size_t keys = accessors_[input].count;
    // Division, not keys * per_key, so that no product can wrap. Without a node the number of
    // morph targets is unknown: any whole multiple.
    const bool fits = out.count % per_key == 0 &&
                      (path == "weights" && !node ? (out.count / per_key) % keys == 0 : out.count / per_key == keys);
    if (!fits)
      return bad("output accessor " + std::to_string(output) + " has " + std::to_string(out.count) + " elements, " +
                     std::to_string(keys) + " keys of " + path + (cubic ? " (CUBICSPLINE)" : "") + " need " +
                     std::to_string(keys * per_key),
                 at(sw, "output"));
    return {};
  }

  const Json& json_;
  std::map<std::string, std::size_t> counts_;
  std::set<std::string> used_;  // extensionsUsed
  bool quantized_ = false;
  std::vector<std::size_t> byte_length_;
  std::vector<AccessorInfo> accessors_;
  std::vector<std::size_t> mesh_targets_;
  std::vector<int> parents_;
};

}  // namespace

std::string pointer_append(const std::string& where, const std::string& key) {
  std::string out = where + "/";
  for (const char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

Result<void> check_json_depth(std::span<const std::uint8_t> text) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::uint8_t c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character cannot end the string
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        return bad("JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects (at byte " +
                       std::to_string(i) + ")",
                   "");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

Result<void> validate_gltf_json(const Json& json) { return Validator(json).run(); }

Result<std::size_t> implicit_accessor_bytes(const Json& json, std::size_t budget) {
  std::size_t total = 0;
  for (std::size_t i = 0; i < count_of(json, "accessors"); ++i) {
    const Json& acc = json["accessors"][i];
    if (acc.contains("bufferView")) continue;
    // Read as floats (4 bytes per component) whatever the componentType: what a reader allocates.
    const std::size_t element =
        static_cast<std::size_t>(type_components(acc["type"].get<std::string>())) * sizeof(float);
    const std::size_t n = acc["count"].get<std::size_t>();
    if (n > (budget - total) / element) {
      // kUnsupported, not kBadInput: such a file is valid glTF; the bound is libanim's.
      const std::string estimate =
          n > (SIZE_MAX - total) / element ? "more than 2^64" : std::to_string(total + n * element);
      return make_error(ErrorCode::kUnsupported,
                        "accessors without a bufferView would decode to " + estimate +
                            " bytes, more than the limit of " + std::to_string(budget) + " (kMaxDecodedBytes)",
                        pointer_to("accessors", i) + "/count");
    }
    total += n * element;
  }
  return total;
}

Result<std::vector<int>> node_parents(const Json& json) {
  const std::size_t n = count_of(json, "nodes");
  std::vector<int> parents(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("nodes", i);
    const Json& node = json["nodes"][i];
    if (!node.is_object()) return bad("a node must be an object", where);
    auto children = get_array(node, "children", where);
    if (!children) return children.error();
    if (!*children) continue;
    for (std::size_t k = 0; k < (*children)->size(); ++k) {
      const std::string cw = at(at(where, "children"), k);
      auto child = element_index(**children, k, at(where, "children"), n, "node");
      if (!child) return child.error();
      if (*child == i) return bad("a node cannot be its own child", cw);
      if (parents[*child] == static_cast<int>(i)) return bad("node " + std::to_string(*child) + " is listed twice", cw);
      if (parents[*child] >= 0)
        return bad("node " + std::to_string(*child) + " has two parents (nodes " + std::to_string(parents[*child]) +
                       " and " + std::to_string(i) + ")",
                   cw);
      parents[*child] = static_cast<int>(i);
    }
  }
  // With one parent each, a cycle is a parent chain that meets itself. Each node is walked once:
  // 1 marks the chain being walked, 2 a node whose chain is known to end at a root.
  std::vector<std::uint8_t> state(n, 0);
  std::vector<std::size_t> chain;
  for (std::size_t i = 0; i < n; ++i) {
    chain.clear();
    for (std::size_t k = i; state[k] != 2;) {
      if (state[k] == 1)
        return bad("the node hierarchy has a cycle through node " + std::to_string(k), pointer_to("nodes", k));
      state[k] = 1;
      chain.push_back(k);
      if (parents[k] < 0) break;
      k = static_cast<std::size_t>(parents[k]);
    }
    for (const std::size_t c : chain) state[c] = 2;
  }
  return parents;
}

}  // namespace anim
