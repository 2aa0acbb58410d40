// Draco primitives of a document decoded into plain accessors.
#include "libanim/gltf/draco_mesh.h"

#include <algorithm>
#include <cstring>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/prune.h"
#include "libanim/gltf/skinned_primitive.h"

namespace anim {
namespace {

const Json* draco_extension(const Json& primitive) {
  if (!primitive.is_object()) return nullptr;
  auto ext = primitive.find("extensions");
  if (ext == primitive.end() || !ext->is_object()) return nullptr;
  auto draco = ext->find(kDracoExtension);
  return draco == ext->end() ? nullptr : &*draco;
}

// Min/max of float attribute data, as glTF requires for POSITION and as the input declared.
void set_min_max(Json& accessor, const DecodedAttribute& a) {
  if (a.component_type != kComponentFloat || a.bytes.empty()) {
    accessor.erase("min");
    accessor.erase("max");
    return;
  }
  std::vector<float> lo, hi;
  component_bounds(decode_components(a.bytes, kComponentFloat, false), a.components, lo, hi);
  accessor["max"] = hi;
  accessor["min"] = lo;
}

}  // namespace

bool is_draco_primitive(const Json& primitive) { return draco_extension(primitive) != nullptr; }

bool has_draco_meshes(const Json& json) {
  auto meshes = json.find("meshes");
  if (meshes == json.end() || !meshes->is_array()) return false;
  for (const auto& mesh : *meshes)
    if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
      for (const auto& p : mesh["primitives"])
        if (draco_extension(p)) return true;
  return false;
}

Result<DecodedMesh> decode_draco_primitive(const Document& doc, int mesh, int primitive) {
  const std::string where = primitive_pointer(mesh, primitive);
  const Json& prim = doc.json["meshes"][mesh]["primitives"][primitive];
  const Json* ext = draco_extension(prim);
  if (!ext) return internal_error("primitive is not Draco-compressed", where);
  const std::string ext_where = where + "/extensions/" + kDracoExtension;
  if (!ext->contains("attributes") || !(*ext)["attributes"].is_object())
    return bad_input_error("missing 'attributes'", ext_where);
  if (!prim.contains("attributes") || !prim["attributes"].is_object())
    return bad_input_error("missing 'attributes'", where);
  const std::size_t accessors = count_of(doc.json, "accessors");
  std::vector<DracoAttributeRequest> requests;
  for (const auto& [semantic, id] : (*ext)["attributes"].items()) {
    auto acc = prim["attributes"].find(semantic);
    if (acc == prim["attributes"].end() || !acc->is_number_integer() || acc->get<std::size_t>() >= accessors)
      return bad_input_error("Draco attribute " + semantic + " has no accessor in the primitive",
                             ext_where + "/attributes/" + semantic);
    if (!id.is_number_integer())
      return bad_input_error("Draco attribute id must be an integer", ext_where + "/attributes/" + semantic);
    const Json& a = doc.json["accessors"][acc->get<std::size_t>()];
    DracoAttributeRequest r;
    r.semantic = semantic;
    r.draco_id = id.get<int>();
    r.component_type = a.value("componentType", kComponentFloat);
    r.components = type_components(a.value("type", "VEC3"));
    r.normalized = a.value("normalized", false);
    requests.push_back(std::move(r));
  }
  auto decoded = decode_draco_mesh(buffer_view_bytes(doc, (*ext)["bufferView"].get<int>()), requests);
  if (!decoded) return make_error(decoded.error().code, decoded.error().message, ext_where);
  return decoded;
}

Result<void> decompress_draco_meshes(Document& doc) {
  const std::size_t meshes = count_of(doc.json, "meshes");
  for (std::size_t m = 0; m < meshes; ++m) {
    Json& mesh = doc.json["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      if (!draco_extension(mesh["primitives"][p])) continue;
      auto decoded = decode_draco_primitive(doc, static_cast<int>(m), static_cast<int>(p));
      if (!decoded) return decoded.error();
      Json& prim = doc.json["meshes"][m]["primitives"][p];
      for (const DecodedAttribute& a : decoded->attributes) {
        const int acc_index = prim["attributes"][a.semantic].get<int>();
        const int view = add_buffer_view(doc, a.bytes);
        Json& acc = doc.json["accessors"][acc_index];
        acc["bufferView"] = view;
        acc.erase("byteOffset");
        acc["count"] = decoded->vertex_count;
        if (acc.contains("min") || a.semantic == "POSITION") set_min_max(acc, a);
      }
      if (prim.contains("indices") && prim["indices"].is_number_integer()) {
        Json& acc = doc.json["accessors"][prim["indices"].get<std::size_t>()];
        const std::uint32_t max_index =
            decoded->indices.empty() ? 0 : *std::max_element(decoded->indices.begin(), decoded->indices.end());
        int type = acc.value("componentType", kComponentUnsignedInt);
        if ((type == kComponentUnsignedByte && max_index > 0xFF) ||
            (type == kComponentUnsignedShort && max_index > 0xFFFF))
          type = kComponentUnsignedInt;
        acc["bufferView"] = add_buffer_view(doc, encode_uint_components(decoded->indices, type), kElementArrayBuffer);
        acc.erase("byteOffset");
        acc["componentType"] = type;
        acc["count"] = decoded->indices.size();
        if (acc.contains("min") || acc.contains("max")) {
          const std::uint32_t min_index =
              decoded->indices.empty() ? 0 : *std::min_element(decoded->indices.begin(), decoded->indices.end());
          acc["min"] = Json::array({min_index});
          acc["max"] = Json::array({max_index});
        }
      }
      prim["extensions"].erase(kDracoExtension);
      if (prim["extensions"].empty()) prim.erase("extensions");
    }
  }
  set_extension_listed(doc.json, "extensionsUsed", kDracoExtension, false);
  set_extension_listed(doc.json, "extensionsRequired", kDracoExtension, false);
  return {};
}

}  // namespace anim
