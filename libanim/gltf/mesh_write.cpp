// New meshes, skins and embedded images from plain arrays.
#include "libanim/gltf/mesh_write.h"

#include <algorithm>
#include <vector>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/constants.h"

namespace anim {
namespace {

int add_uint_accessor(Document& doc, std::span<const std::uint32_t> values, int component_type, const char* type,
                      std::size_t count, int target) {
  const Bytes bytes = encode_uint_components(values, component_type);
  NewAccessor accessor;
  accessor.buffer_view = add_buffer_view(doc, bytes, target);
  accessor.component_type = component_type;
  accessor.count = count;
  accessor.type = type;
  return add_accessor(doc, accessor);
}

}  // namespace

Json write_new_primitive(Document& doc, const NewPrimitive& primitive) {
  Json attributes = Json::object();
  attributes["POSITION"] = add_float_accessor(doc, primitive.positions, "VEC3", true);
  if (!primitive.normals.empty()) attributes["NORMAL"] = add_float_accessor(doc, primitive.normals, "VEC3", false);
  if (!primitive.uvs.empty()) attributes["TEXCOORD_0"] = add_float_accessor(doc, primitive.uvs, "VEC2", false);
  if (!primitive.joints.empty()) {
    const std::vector<std::uint32_t> joints(primitive.joints.begin(), primitive.joints.end());
    const int largest = static_cast<int>(*std::max_element(joints.begin(), joints.end()));
    const int type = largest < 256 ? kComponentUnsignedByte : kComponentUnsignedShort;
    attributes["JOINTS_0"] = add_uint_accessor(doc, joints, type, "VEC4", joints.size() / 4, 0);
    attributes["WEIGHTS_0"] = add_float_accessor(doc, primitive.weights, "VEC4", false);
  }
  Json out = {{"attributes", std::move(attributes)}};
  if (!primitive.indices.empty()) {
    const std::uint32_t largest = *std::max_element(primitive.indices.begin(), primitive.indices.end());
    const int type = largest < 65535 ? kComponentUnsignedShort : kComponentUnsignedInt;
    out["indices"] =
        add_uint_accessor(doc, primitive.indices, type, "SCALAR", primitive.indices.size(), kElementArrayBuffer);
  }
  if (primitive.material >= 0) out["material"] = primitive.material;
  return out;
}

int add_matrix_accessor(Document& doc, std::span<const float> matrices) {
  return add_float_accessor(doc, matrices, "MAT4", false);
}

int add_buffer_image(Document& doc, std::span<const std::uint8_t> bytes, const std::string& mime_type) {
  if (!doc.json.contains("images")) doc.json["images"] = Json::array();
  const int view = add_buffer_view(doc, bytes);
  doc.json["images"].push_back({{"bufferView", view}, {"mimeType", mime_type}});
  return static_cast<int>(doc.json["images"].size() - 1);
}

}  // namespace anim
