// Baked primitives written as plain accessors or as KHR_draco_mesh_compression data.
#include "libanim/gltf/primitive_write.h"

#include <algorithm>
#include <cstring>

#include "libanim/gltf/accessor.h"

namespace anim {
namespace {

constexpr const char* kTypeOfComponents[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};

// Writes a Draco-decoded attribute as a plain accessor in its own format.
int add_decoded_accessor(Document& doc, const DecodedAttribute& a, std::size_t count) {
  NewAccessor acc;
  acc.buffer_view = add_buffer_view(doc, a.bytes);
  acc.component_type = a.component_type;
  acc.normalized = a.normalized;
  acc.count = count;
  acc.type = kTypeOfComponents[a.components];
  return add_accessor(doc, acc);
}

int smallest_index_type(const std::vector<std::uint32_t>& indices) {
  const std::uint32_t max_index = indices.empty() ? 0 : *std::max_element(indices.begin(), indices.end());
  return max_index <= 0xFFFF ? kComponentUnsignedShort : kComponentUnsignedInt;
}

int add_index_accessor(Document& doc, const std::vector<std::uint32_t>& indices) {
  const int type = smallest_index_type(indices);
  NewAccessor acc;
  acc.buffer_view = add_buffer_view(doc, encode_uint_components(indices, type), kElementArrayBuffer);
  acc.component_type = type;
  acc.count = indices.size();
  return add_accessor(doc, acc);
}

bool kept_as_is(const std::string& semantic, const SkinnedPrimitive& data) {
  return !(is_influence(semantic) && data.skinned) && !is_skinned_semantic(semantic);
}

void add_float_attribute(DecodedMesh& mesh, const std::string& semantic, const std::vector<float>& values,
                         int components) {
  DecodedAttribute a;
  a.semantic = semantic;
  a.components = components;
  a.bytes.resize(values.size() * sizeof(float));
  std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  mesh.attributes.push_back(std::move(a));
}

// A plain input's other attributes (as floats) and its indices (or 0..n-1) for the encoder.
Result<void> add_plain_input(const Document& doc, const Json& original, const SkinnedPrimitive& data,
                             const std::string& where, DecodedMesh& mesh) {
  for (const auto& [semantic, acc] : original["attributes"].items()) {
    if (!kept_as_is(semantic, data)) continue;
    const std::string at = where + "/attributes/" + semantic;
    ANIM_TRY_ASSIGN(const int index, accessor_reference(doc, acc, {"SCALAR", "VEC2", "VEC3", "VEC4"}, semantic, at));
    ANIM_TRY_ASSIGN(const std::vector<float> values, read_accessor_floats(doc, index));
    const std::size_t components = type_components(doc.json["accessors"][index]["type"].get<std::string>());
    if (values.size() != data.vertex_count * components)
      return bad_input_error(semantic + " holds " + std::to_string(values.size() / components) +
                                 " elements, POSITION " + std::to_string(data.vertex_count),
                             at);
    add_float_attribute(mesh, semantic, values, static_cast<int>(components));
  }
  if (!original.contains("indices")) {
    mesh.indices.resize(data.vertex_count);
    for (std::size_t i = 0; i < data.vertex_count; ++i) mesh.indices[i] = static_cast<std::uint32_t>(i);
    return {};
  }
  ANIM_TRY_ASSIGN(const int index,
                  accessor_reference(doc, original["indices"], {"SCALAR"}, "indices", where + "/indices"));
  ANIM_TRY_ASSIGN(mesh.indices, read_accessor_uints(doc, index));
  for (const std::uint32_t i : mesh.indices)
    if (i >= data.vertex_count)
      return bad_input_error(
          "index " + std::to_string(i) + " names no vertex (POSITION has " + std::to_string(data.vertex_count) + ")",
          where + "/indices");
  return {};
}

// The mesh the encoder compresses: the moved attributes, then every other attribute but the influences.
Result<DecodedMesh> draco_input(const Document& doc, const Json& original, const SkinnedPrimitive& data,
                                const VertexAttributes& moved, const std::string& where) {
  DecodedMesh mesh;
  mesh.vertex_count = data.vertex_count;
  add_float_attribute(mesh, "POSITION", moved.positions, 3);
  if (!moved.normals.empty()) add_float_attribute(mesh, "NORMAL", moved.normals, 3);
  if (!moved.tangents.empty()) add_float_attribute(mesh, "TANGENT", moved.tangents, 4);
  if (!data.draco) {
    ANIM_TRY(add_plain_input(doc, original, data, where, mesh));
    return mesh;
  }
  for (const DecodedAttribute& a : data.decoded.attributes)
    if (kept_as_is(a.semantic, data))
      add_float_attribute(mesh, a.semantic, decode_components(a.bytes, a.component_type, a.normalized), a.components);
  mesh.indices = data.decoded.indices;
  return mesh;
}

// Appends the accessor (no bufferView: the data is in the Draco buffer) that declares decoded
// attribute `a`.
int add_draco_attribute_accessor(Document& doc, const DecodedAttribute& a, std::size_t vertex_count) {
  NewAccessor acc;
  acc.count = vertex_count;
  acc.type = kTypeOfComponents[a.components];
  if (a.semantic == "POSITION")
    component_bounds(decode_components(a.bytes, a.component_type, a.normalized), 3, acc.min, acc.max);
  return add_accessor(doc, acc);
}

}  // namespace

Json write_plain_primitive(Document& doc, const Json& original, const SkinnedPrimitive& data,
                           const VertexAttributes& moved) {
  Json prim = original;
  Json& attributes = prim["attributes"];
  for (auto it = attributes.begin(); it != attributes.end();)
    it = is_influence(it.key()) && data.skinned ? attributes.erase(it) : std::next(it);
  if (data.draco) {
    for (const DecodedAttribute& a : data.decoded.attributes)
      if (!is_influence(a.semantic) && !is_skinned_semantic(a.semantic))
        attributes[a.semantic] = add_decoded_accessor(doc, a, data.vertex_count);
    if (prim.contains("indices")) prim["indices"] = add_index_accessor(doc, data.decoded.indices);
    prim["extensions"].erase(kDracoExtension);
    if (prim["extensions"].empty()) prim.erase("extensions");
  }
  attributes["POSITION"] = add_float_accessor(doc, moved.positions, "VEC3", true);
  if (!moved.normals.empty()) attributes["NORMAL"] = add_float_accessor(doc, moved.normals, "VEC3", false);
  if (!moved.tangents.empty()) attributes["TANGENT"] = add_float_accessor(doc, moved.tangents, "VEC4", false);
  prim.erase("targets");
  return prim;
}

Result<Json> write_draco_primitive(Document& doc, const Json& original, const SkinnedPrimitive& data,
                                   const VertexAttributes& moved, const DracoEncodeOptions& options,
                                   const std::string& where) {
  ANIM_TRY_ASSIGN(const DecodedMesh mesh, draco_input(doc, original, data, moved, where));
  auto encoded = encode_draco_mesh(mesh, options);
  if (!encoded) return make_error(encoded.error().code, encoded.error().message, where);
  // The accessors must declare what a decoder produces, which Draco's vertex merging changes.
  std::vector<DracoAttributeRequest> requests;
  for (std::size_t i = 0; i < mesh.attributes.size(); ++i)
    requests.push_back({mesh.attributes[i].semantic, encoded->attribute_ids[i].second, kComponentFloat,
                        mesh.attributes[i].components, false});
  auto decoded = decode_draco_mesh(encoded->bytes, requests);
  if (!decoded) return internal_error("Draco output does not decode: " + decoded.error().message, where);
  Json prim = original;
  prim.erase("targets");
  prim["attributes"] = Json::object();
  Json ids = Json::object();
  for (std::size_t i = 0; i < decoded->attributes.size(); ++i) {
    const DecodedAttribute& a = decoded->attributes[i];
    prim["attributes"][a.semantic] = add_draco_attribute_accessor(doc, a, decoded->vertex_count);
    ids[a.semantic] = encoded->attribute_ids[i].second;
  }
  NewAccessor indices;
  indices.component_type = smallest_index_type(decoded->indices);
  indices.count = decoded->indices.size();
  prim["indices"] = add_accessor(doc, indices);
  if (!prim.contains("extensions") || !prim["extensions"].is_object()) prim["extensions"] = Json::object();
  prim["extensions"][kDracoExtension] = {{"bufferView", add_buffer_view(doc, encoded->bytes)}, {"attributes", ids}};
  return prim;
}

std::vector<float> xyz_delta(std::span<const float> to, std::span<const float> from, int stride,
                             std::size_t vertex_count) {
  std::vector<float> d(vertex_count * 3);
  for (std::size_t v = 0; v < vertex_count; ++v)
    for (int c = 0; c < 3; ++c) d[v * 3 + c] = to[v * stride + c] - from[v * stride + c];
  return d;
}

Json write_morph_target(Document& doc, const VertexAttributes& now, const VertexAttributes& base,
                        std::size_t vertex_count, TargetAttributes what) {
  auto delta = [&](const std::vector<float>& to, const std::vector<float>& from, int stride) {
    return xyz_delta(to, from, stride, vertex_count);
  };
  Json target = Json::object();
  target["POSITION"] = add_float_accessor(doc, delta(now.positions, base.positions, 3), "VEC3", true);
  if (what == TargetAttributes::kPositions) return target;
  if (!now.normals.empty())
    target["NORMAL"] = add_float_accessor(doc, delta(now.normals, base.normals, 3), "VEC3", false);
  if (!now.tangents.empty())
    target["TANGENT"] = add_float_accessor(doc, delta(now.tangents, base.tangents, 4), "VEC3", false);
  return target;
}

Json write_stored_morph_target(Document& doc, const std::array<const StoredAttribute*, 3>& attributes) {
  static constexpr const char* kSemantics[] = {"POSITION", "NORMAL", "TANGENT"};
  Json target = Json::object();
  for (std::size_t a = 0; a < attributes.size(); ++a)
    if (attributes[a])
      target[kSemantics[a]] =
          add_float_accessor(doc, attributes[a]->range, "VEC3", attributes[a]->min, attributes[a]->max);
  return target;
}

}  // namespace anim
