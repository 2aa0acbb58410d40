// Draco (KHR_draco_mesh_compression) decoding and encoding of one mesh primitive, on top of Draco 1.5.5.
#include "libanim/gltf/draco.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>

#include "libanim/gltf/accessor.h"

namespace anim {
namespace {

// glTF bytes are little-endian and Draco stores values in native order; copying them straight
// through is only correct on a little-endian host.
static_assert(std::endian::native == std::endian::little, "Draco byte copies assume a little-endian host");

constexpr int kMaxQuantisationBits = 30;  // Draco's quantisation transform rejects more
constexpr int kMaxSpeed = 10;

// Every Draco byte-level error starts with "Draco: ", so the user sees which decoder refused.
Error bad_input(std::string message) { return bad_input_error("Draco: " + std::move(message)); }

// Calls f.template operator()<T>() with the C++ type of a glTF component type; the caller has
// already checked that component_type is one of the six.
template <typename F>
decltype(auto) with_gltf_type(int component_type, F&& f) {
  switch (component_type) {
    case kComponentByte:
      return f.template operator()<std::int8_t>();
    case kComponentUnsignedByte:
      return f.template operator()<std::uint8_t>();
    case kComponentShort:
      return f.template operator()<std::int16_t>();
    case kComponentUnsignedShort:
      return f.template operator()<std::uint16_t>();
    case kComponentUnsignedInt:
      return f.template operator()<std::uint32_t>();
    default:
      return f.template operator()<float>();
  }
}

// Same for a Draco data type; returns false for types that carry no values (invalid, count).
template <typename F>
bool with_draco_type(draco::DataType type, F&& f) {
  switch (type) {
    case draco::DT_INT8:
      f.template operator()<std::int8_t>();
      return true;
    // Draco stores bools as one byte each; read them as such.
    case draco::DT_BOOL:
    case draco::DT_UINT8:
      f.template operator()<std::uint8_t>();
      return true;
    case draco::DT_INT16:
      f.template operator()<std::int16_t>();
      return true;
    case draco::DT_UINT16:
      f.template operator()<std::uint16_t>();
      return true;
    case draco::DT_INT32:
      f.template operator()<std::int32_t>();
      return true;
    case draco::DT_UINT32:
      f.template operator()<std::uint32_t>();
      return true;
    case draco::DT_INT64:
      f.template operator()<std::int64_t>();
      return true;
    case draco::DT_UINT64:
      f.template operator()<std::uint64_t>();
      return true;
    case draco::DT_FLOAT32:
      f.template operator()<float>();
      return true;
    case draco::DT_FLOAT64:
      f.template operator()<double>();
      return true;
    default:
      return false;
  }
}

// glTF's float -> normalized integer rule: round(f * max), after clamping to the representable
// range so that quantisation overshoot (weights of -0.004) does not wrap.
template <typename Int>
Int float_to_unorm(double f) {
  const double lo = std::is_signed_v<Int> ? -1.0 : 0.0;
  const double v = std::clamp(f, lo, 1.0) * static_cast<double>(std::numeric_limits<Int>::max());
  return static_cast<Int>(std::round(v));
}

// Converts one component; false when the value cannot be represented in Dst.
template <typename Dst, typename Src>
bool convert_component(Src in, bool src_normalized, bool dst_normalized, Dst& out) {
  if constexpr (std::is_floating_point_v<Dst>) {
    if constexpr (std::is_integral_v<Src>) {
      out = static_cast<Dst>(src_normalized ? normalized_to_double(in) : static_cast<double>(in));
    } else {
      out = static_cast<Dst>(in);
    }
    return true;
  } else if constexpr (std::is_floating_point_v<Src>) {
    if (!std::isfinite(in)) return false;
    if (dst_normalized) {
      out = float_to_unorm<Dst>(static_cast<double>(in));
      return true;
    }
    const double r = std::round(static_cast<double>(in));
    if (r < static_cast<double>(std::numeric_limits<Dst>::min()) ||
        r > static_cast<double>(std::numeric_limits<Dst>::max()))
      return false;
    out = static_cast<Dst>(r);
    return true;
  } else {
    // Both integral. A normalized value stored with a different width keeps its meaning (the 0..1
    // fraction), not its integer.
    if (src_normalized && dst_normalized && !std::is_same_v<Src, Dst>) {
      out = float_to_unorm<Dst>(normalized_to_double(in));
      return true;
    }
    if (!std::in_range<Dst>(in)) return false;
    out = static_cast<Dst>(in);
    return true;
  }
}

std::string describe(double v) {
  std::string s = std::to_string(v);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

// Converts every point's value of one Draco attribute into the requested glTF format.
template <typename Dst, typename Src>
Result<std::vector<std::uint8_t>> convert_attribute(const draco::Mesh& mesh, const draco::PointAttribute& att,
                                                    const DracoAttributeRequest& request) {
  const auto num_points = static_cast<std::size_t>(mesh.num_points());
  const auto components = static_cast<std::size_t>(request.components);
  std::vector<std::uint8_t> bytes(num_points * components * sizeof(Dst));
  std::uint8_t* out = bytes.data();
  const bool src_normalized = att.normalized();
  const std::size_t num_values = att.size();
  const std::size_t element = components * sizeof(Dst);
  // Same type, the usual case: every conversion rule above is then the identity, so whole values
  // (or, with identity mapping, the whole buffer) are copied.
  if constexpr (std::is_same_v<Src, Dst>) {
    if (att.byte_stride() == static_cast<std::int64_t>(element)) {
      if (att.is_mapping_identity() && num_values >= num_points) {
        if (num_points > 0) std::memcpy(out, att.GetAddress(draco::AttributeValueIndex(0)), num_points * element);
        return bytes;
      }
      for (std::size_t p = 0; p < num_points; ++p) {
        const draco::AttributeValueIndex avi = att.mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
        if (avi.value() >= num_values)
          return bad_input(request.semantic + " of vertex " + std::to_string(p) + " maps to value " +
                           std::to_string(avi.value()) + " of " + std::to_string(num_values));
        std::memcpy(out + p * element, att.GetAddress(avi), element);
      }
      return bytes;
    }
  }
  for (std::size_t p = 0; p < num_points; ++p) {
    const draco::AttributeValueIndex avi = att.mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
    if (avi.value() >= num_values)
      return bad_input(request.semantic + " of vertex " + std::to_string(p) + " maps to value " +
                       std::to_string(avi.value()) + " of " + std::to_string(num_values));
    const std::uint8_t* src = att.GetAddress(avi);
    for (std::size_t c = 0; c < components; ++c) {
      Src in;
      std::memcpy(&in, src + c * sizeof(Src), sizeof(Src));
      Dst value;
      if (!convert_component<Dst>(in, src_normalized, request.normalized, value))
        return bad_input(request.semantic + " value " + describe(static_cast<double>(in)) + " of vertex " +
                         std::to_string(p) + " does not fit " + component_type_name(request.component_type) +
                         (request.normalized ? " normalized" : ""));
      std::memcpy(out, &value, sizeof(Dst));
      out += sizeof(Dst);
    }
  }
  return bytes;
}

Result<void> check_request(const DracoAttributeRequest& request) {
  const std::string name = request.semantic.empty() ? std::string("attribute") : request.semantic;
  if (!component_type_name(request.component_type))
    return bad_input(name + " has component type " + std::to_string(request.component_type) +
                     ", not a glTF component type");
  if (request.components < 1 || request.components > 4)
    return bad_input(name + " has " + std::to_string(request.components) + " components; Draco carries 1 to 4");
  if (request.normalized && request.component_type == kComponentFloat)
    return bad_input(name + " is FLOAT and normalized; glTF allows normalized only for integer types");
  if (request.draco_id < 0)
    return bad_input(name + " has Draco attribute id " + std::to_string(request.draco_id) + ", not a valid id");
  return {};
}

Result<DecodedAttribute> decode_attribute(const draco::Mesh& mesh, const DracoAttributeRequest& request) {
  ANIM_TRY(check_request(request));
  const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(request.draco_id));
  if (!att)
    return bad_input("attribute id " + std::to_string(request.draco_id) + " for " + request.semantic + " not found");
  if (att->num_components() != request.components)
    return bad_input("attribute id " + std::to_string(request.draco_id) + " for " + request.semantic + " has " +
                     std::to_string(att->num_components()) + " components, the accessor declares " +
                     std::to_string(request.components));

  DecodedAttribute decoded;
  decoded.semantic = request.semantic;
  decoded.component_type = request.component_type;
  decoded.components = request.components;
  decoded.normalized = request.normalized;
  std::optional<Result<std::vector<std::uint8_t>>> converted;
  const bool known = with_draco_type(att->data_type(), [&]<typename Src>() {
    with_gltf_type(request.component_type,
                   [&]<typename Dst>() { converted.emplace(convert_attribute<Dst, Src>(mesh, *att, request)); });
  });
  if (!known)
    return bad_input("attribute id " + std::to_string(request.draco_id) + " for " + request.semantic +
                     " has an unknown Draco data type " + std::to_string(static_cast<int>(att->data_type())));
  if (!*converted) return converted->error();
  decoded.bytes = std::move(converted->value());
  return decoded;
}

Result<DecodedMesh> decode_checked(std::span<const std::uint8_t> compressed,
                                   const std::vector<DracoAttributeRequest>& attributes) {
  if (compressed.empty()) return bad_input("buffer is empty");
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(compressed.data()), compressed.size());

  // Asked separately so that a point cloud gets its own message instead of a generic decode failure.
  {
    draco::DecoderBuffer probe;
    probe.Init(reinterpret_cast<const char*>(compressed.data()), compressed.size());
    auto type = draco::Decoder::GetEncodedGeometryType(&probe);
    if (!type.ok()) return bad_input("not a Draco buffer: " + type.status().error_msg_string());
    if (type.value() == draco::POINT_CLOUD) return bad_input("the buffer holds a point cloud, not a triangle mesh");
    if (type.value() != draco::TRIANGULAR_MESH) return bad_input("the buffer holds no triangle mesh");
  }

  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return bad_input("cannot decode mesh: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!mesh) return bad_input("cannot decode mesh");

  DecodedMesh result;
  result.vertex_count = mesh->num_points();
  const std::uint32_t num_faces = mesh->num_faces();
  result.indices.resize(static_cast<std::size_t>(num_faces) * 3);
  for (std::uint32_t f = 0; f < num_faces; ++f) {
    const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t index = face[k].value();
      if (index >= result.vertex_count)
        return bad_input("face " + std::to_string(f) + " refers to vertex " + std::to_string(index) + " of " +
                         std::to_string(result.vertex_count));
      result.indices[static_cast<std::size_t>(f) * 3 + k] = index;
    }
  }

  result.attributes.reserve(attributes.size());
  for (const DracoAttributeRequest& request : attributes) {
    auto attribute = decode_attribute(*mesh, request);
    if (!attribute) return attribute.error();
    result.attributes.push_back(std::move(attribute).value());
  }
  return result;
}

draco::GeometryAttribute::Type draco_type_for(const std::string& semantic) {
  if (semantic == "POSITION") return draco::GeometryAttribute::POSITION;
  if (semantic == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (semantic.starts_with("TEXCOORD_")) return draco::GeometryAttribute::TEX_COORD;
  if (semantic.starts_with("COLOR_")) return draco::GeometryAttribute::COLOR;
  // JOINTS_n, WEIGHTS_n, TANGENT and application attributes ("_ID") have no Draco type of their own.
  return draco::GeometryAttribute::GENERIC;
}

draco::DataType draco_data_type(int component_type) {
  switch (component_type) {
    case kComponentByte:
      return draco::DT_INT8;
    case kComponentUnsignedByte:
      return draco::DT_UINT8;
    case kComponentShort:
      return draco::DT_INT16;
    case kComponentUnsignedShort:
      return draco::DT_UINT16;
    case kComponentUnsignedInt:
      return draco::DT_UINT32;
    default:
      return draco::DT_FLOAT32;
  }
}

int quantisation_bits_for(draco::GeometryAttribute::Type type, const DracoEncodeOptions& options) {
  switch (type) {
    case draco::GeometryAttribute::POSITION:
      return options.position_bits;
    case draco::GeometryAttribute::NORMAL:
      return options.normal_bits;
    case draco::GeometryAttribute::TEX_COORD:
      return options.texcoord_bits;
    default:
      return options.generic_bits;
  }
}

Result<void> check_options(const DracoEncodeOptions& options) {
  const std::pair<const char*, int> bits[] = {{"position_bits", options.position_bits},
                                              {"normal_bits", options.normal_bits},
                                              {"texcoord_bits", options.texcoord_bits},
                                              {"generic_bits", options.generic_bits}};
  for (const auto& [name, value] : bits)
    if (value < 0 || value > kMaxQuantisationBits)
      return usage_error(std::string("Draco: ") + name + " is " + std::to_string(value) +
                         "; use 0 (no quantisation) to " + std::to_string(kMaxQuantisationBits));
  if (options.speed < 0 || options.speed > kMaxSpeed)
    return usage_error("Draco: speed is " + std::to_string(options.speed) + "; use 0 to " + std::to_string(kMaxSpeed));
  return {};
}

Result<void> check_mesh(const DecodedMesh& mesh) {
  if (mesh.vertex_count == 0) return bad_input("the mesh has no vertices");
  if (mesh.vertex_count > std::numeric_limits<std::uint32_t>::max())
    return bad_input("the mesh has more vertices than Draco can index");
  if (mesh.indices.empty()) return bad_input("the mesh has no triangles; Draco meshes need indices");
  if (mesh.indices.size() % 3 != 0)
    return bad_input(std::to_string(mesh.indices.size()) + " indices is not a whole number of triangles");
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.vertex_count)
      return bad_input("index " + std::to_string(i) + " is " + std::to_string(mesh.indices[i]) + ", the mesh has " +
                       std::to_string(mesh.vertex_count) + " vertices");
  if (mesh.attributes.empty()) return bad_input("the mesh has no attributes");
  bool has_position = false;
  for (const DecodedAttribute& a : mesh.attributes) {
    const std::string name = a.semantic.empty() ? std::string("attribute") : a.semantic;
    if (!component_type_name(a.component_type))
      return bad_input(name + " has component type " + std::to_string(a.component_type) +
                       ", not a glTF component type");
    if (a.components < 1 || a.components > 4)
      return bad_input(name + " has " + std::to_string(a.components) + " components; Draco carries 1 to 4");
    if (a.normalized && a.component_type == kComponentFloat)
      return bad_input(name + " is FLOAT and normalized; glTF allows normalized only for integer types");
    const std::size_t expected = mesh.vertex_count * static_cast<std::size_t>(a.components) *
                                 static_cast<std::size_t>(component_size(a.component_type));
    if (a.bytes.size() != expected)
      return bad_input(name + " has " + std::to_string(a.bytes.size()) + " bytes, " +
                       std::to_string(mesh.vertex_count) + " vertices need " + std::to_string(expected));
    if (a.semantic == "POSITION") has_position = true;
  }
  // Edgebreaker derives connectivity from the position attribute.
  if (!has_position) return bad_input("the mesh has no POSITION attribute");
  return {};
}

Result<EncodedDraco> encode_checked(const DecodedMesh& mesh, const DracoEncodeOptions& options) {
  ANIM_TRY(check_options(options));
  ANIM_TRY(check_mesh(mesh));

  draco::Mesh dmesh;
  const auto num_points = static_cast<std::uint32_t>(mesh.vertex_count);
  dmesh.set_num_points(num_points);
  const std::size_t num_faces = mesh.indices.size() / 3;
  dmesh.SetNumFaces(num_faces);
  for (std::size_t f = 0; f < num_faces; ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(mesh.indices[f * 3 + k]);
    dmesh.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)), face);
  }

  std::vector<int> att_ids;
  for (const DecodedAttribute& a : mesh.attributes) {
    const draco::DataType data_type = draco_data_type(a.component_type);
    const auto stride = static_cast<std::int64_t>(draco::DataTypeLength(data_type) * a.components);
    draco::GeometryAttribute ga;
    ga.Init(draco_type_for(a.semantic), nullptr, static_cast<std::uint8_t>(a.components), data_type, a.normalized,
            stride, 0);
    const int att_id = dmesh.AddAttribute(ga, /*identity_mapping=*/true, num_points);
    if (att_id < 0) return bad_input("cannot add attribute " + a.semantic);
    draco::PointAttribute* att = dmesh.attribute(att_id);
    for (std::uint32_t p = 0; p < num_points; ++p)
      att->SetAttributeValue(draco::AttributeValueIndex(p), a.bytes.data() + static_cast<std::size_t>(p) * stride);
    att_ids.push_back(att_id);
  }

  // Shared values let edgebreaker see across UV and normal seams; without this every split vertex
  // would be its own island of connectivity and compress poorly.
  if (!dmesh.DeduplicateAttributeValues()) return bad_input("cannot deduplicate attribute values");
  dmesh.DeduplicatePointIds();

  draco::ExpertEncoder encoder(dmesh);
  encoder.SetSpeedOptions(options.speed, options.speed);
  for (std::size_t i = 0; i < mesh.attributes.size(); ++i) {
    const DecodedAttribute& a = mesh.attributes[i];
    // Draco quantises only floats; integer attributes (joints, normalized weights) stay exact.
    if (a.component_type != kComponentFloat) continue;
    const int bits = quantisation_bits_for(draco_type_for(a.semantic), options);
    if (bits > 0) encoder.SetAttributeQuantization(att_ids[i], bits);
  }

  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeToBuffer(&buffer);
  if (!status.ok()) return bad_input("cannot encode mesh: " + status.error_msg_string());

  EncodedDraco encoded;
  encoded.bytes.assign(reinterpret_cast<const std::uint8_t*>(buffer.data()),
                       reinterpret_cast<const std::uint8_t*>(buffer.data()) + buffer.size());
  for (std::size_t i = 0; i < mesh.attributes.size(); ++i)
    encoded.attribute_ids.emplace_back(mesh.attributes[i].semantic,
                                       static_cast<int>(dmesh.attribute(att_ids[i])->unique_id()));
  return encoded;
}

}  // namespace

Result<DecodedMesh> decode_draco_mesh(std::span<const std::uint8_t> compressed,
                                      const std::vector<DracoAttributeRequest>& attributes) {
  // Draco reports errors by status, but sizes read from corrupt data can still make its containers
  // throw; none of that may cross the libanim API.
  try {
    return decode_checked(compressed, attributes);
  } catch (const std::bad_alloc&) {
    return bad_input("the buffer declares more data than can be allocated");
  } catch (const std::exception& e) {
    return bad_input(std::string("cannot decode mesh: ") + e.what());
  }
}

Result<EncodedDraco> encode_draco_mesh(const DecodedMesh& mesh, const DracoEncodeOptions& options) {
  try {
    return encode_checked(mesh, options);
  } catch (const std::bad_alloc&) {
    return internal_error("Draco: out of memory while encoding");
  } catch (const std::exception& e) {
    return internal_error(std::string("Draco: cannot encode mesh: ") + e.what());
  }
}

bool has_draco_magic(std::span<const std::uint8_t> bytes) {
  static constexpr char kMagic[] = {'D', 'R', 'A', 'C', 'O'};
  return bytes.size() >= sizeof(kMagic) && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0;
}

}  // namespace anim
