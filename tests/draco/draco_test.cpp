// Tests for libanim/gltf/draco: decoding the Draco assets, encode/decode round trips, and rejection of bad input.
#include "libanim/gltf/draco.h"
#include "libanim/gltf/accessor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/near.h"

namespace anim {
namespace {

using nlohmann::json;

// Accessor min/max come from the exporter and Draco's dequantised values can overshoot them by
// up to half a quantisation step; a thousandth of the largest extent covers 10+ bit positions.
constexpr double kBoundsFraction = 1e-3;
// The assets' weights decode to sums of 1 within float rounding, although their accessors' min/max
// (-0.004 .. 1.004) suggest quantisation slop; allow a few 12-bit steps in case an encoder adds it.
constexpr float kWeightSumTolerance = 1e-3f;
// Normalized UNSIGNED_BYTE weights: each of 4 components is rounded on its own.
constexpr int kByteWeightSumTolerance = 4;

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  return 0;
}

template <typename T>
T load(const std::vector<std::uint8_t>& bytes, std::size_t element) {
  T v;
  std::memcpy(&v, bytes.data() + element * sizeof(T), sizeof(T));
  return v;
}

// One KHR_draco_mesh_compression primitive of an asset, with what its JSON declares.
struct DracoPrimitive {
  std::string where;  // "mesh 0 primitive 0" for messages
  std::vector<std::uint8_t> compressed;
  std::vector<DracoAttributeRequest> requests;
  std::map<std::string, json> accessors;  // semantic -> accessor
  std::size_t index_count = 0;
  std::size_t joint_count = 0;  // joints of the skin that uses the mesh; 0 when unskinned
};

struct DracoAsset {
  json gltf;
  std::vector<DracoPrimitive> primitives;
};

DracoAsset load_asset(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(ANIM_ASSETS_DIR) / relative;
  DracoAsset asset;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  asset.gltf = json::parse(in);
  const json& g = asset.gltf;

  std::vector<std::vector<std::uint8_t>> buffers;
  for (const json& b : g["buffers"]) buffers.push_back(read_bytes(path.parent_path() / b["uri"].get<std::string>()));

  std::map<std::size_t, std::size_t> mesh_joints;
  for (const json& node : g.value("nodes", json::array()))
    if (node.contains("mesh") && node.contains("skin"))
      mesh_joints[node["mesh"].get<std::size_t>()] = g["skins"][node["skin"].get<std::size_t>()]["joints"].size();

  for (std::size_t m = 0; m < g["meshes"].size(); ++m) {
    const json& primitives = g["meshes"][m]["primitives"];
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const json& prim = primitives[p];
      if (!prim.contains("extensions") || !prim["extensions"].contains("KHR_draco_mesh_compression")) continue;
      const json& ext = prim["extensions"]["KHR_draco_mesh_compression"];
      DracoPrimitive out;
      out.where = relative + " mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const json& view = g["bufferViews"][ext["bufferView"].get<std::size_t>()];
      const auto& buffer = buffers.at(view["buffer"].get<std::size_t>());
      const std::size_t offset = view.value("byteOffset", std::size_t{0});
      const std::size_t length = view["byteLength"].get<std::size_t>();
      EXPECT_LE(offset + length, buffer.size()) << out.where;
      out.compressed.assign(buffer.begin() + offset, buffer.begin() + offset + length);
      for (const auto& [semantic, id] : ext["attributes"].items()) {
        const json& accessor = g["accessors"][prim["attributes"][semantic].get<std::size_t>()];
        out.accessors[semantic] = accessor;
        out.requests.push_back({semantic, id.get<int>(), accessor["componentType"].get<int>(),
                                components_of(accessor["type"].get<std::string>()),
                                accessor.value("normalized", false)});
      }
      out.index_count = g["accessors"][prim["indices"].get<std::size_t>()]["count"].get<std::size_t>();
      out.joint_count = mesh_joints.count(m) ? mesh_joints[m] : 0;
      asset.primitives.push_back(std::move(out));
    }
  }
  return asset;
}

const DecodedAttribute* find_attribute(const DecodedMesh& mesh, const std::string& semantic) {
  for (const DecodedAttribute& a : mesh.attributes)
    if (a.semantic == semantic) return &a;
  return nullptr;
}

// Reads component c of vertex v as a double, whatever its glTF type (not normalized).
double component_value(const DecodedAttribute& a, std::size_t v, int c) {
  const std::size_t e = v * a.components + c;
  switch (a.component_type) {
    case kComponentByte:
      return load<std::int8_t>(a.bytes, e);
    case kComponentUnsignedByte:
      return load<std::uint8_t>(a.bytes, e);
    case kComponentShort:
      return load<std::int16_t>(a.bytes, e);
    case kComponentUnsignedShort:
      return load<std::uint16_t>(a.bytes, e);
    case kComponentUnsignedInt:
      return load<std::uint32_t>(a.bytes, e);
    default:
      return load<float>(a.bytes, e);
  }
}

class DracoAssetTest : public ::testing::TestWithParam<const char*> {};

TEST_P(DracoAssetTest, DecodesAsTheJsonDeclares) {
  const DracoAsset asset = load_asset(GetParam());
  ASSERT_FALSE(asset.primitives.empty());
  for (const DracoPrimitive& prim : asset.primitives) {
    SCOPED_TRACE(prim.where);
    EXPECT_TRUE(has_draco_magic(prim.compressed));
    const Result<DecodedMesh> decoded = decode_draco_mesh(prim.compressed, prim.requests);
    ASSERT_TRUE(decoded) << decoded.error().message;
    const DecodedMesh& mesh = *decoded;

    EXPECT_EQ(mesh.vertex_count, prim.accessors.at("POSITION")["count"].get<std::size_t>());
    EXPECT_EQ(mesh.indices.size(), prim.index_count);
    for (std::uint32_t index : mesh.indices) ASSERT_LT(index, mesh.vertex_count);

    ASSERT_EQ(mesh.attributes.size(), prim.requests.size());
    for (std::size_t i = 0; i < prim.requests.size(); ++i) {
      const DecodedAttribute& a = mesh.attributes[i];
      EXPECT_EQ(a.semantic, prim.requests[i].semantic);
      EXPECT_EQ(mesh.vertex_count, prim.accessors.at(a.semantic)["count"].get<std::size_t>()) << a.semantic;
      EXPECT_EQ(a.bytes.size(),
                mesh.vertex_count * a.components * static_cast<std::size_t>(component_size(a.component_type)))
          << a.semantic;
    }

    const DecodedAttribute* position = find_attribute(mesh, "POSITION");
    ASSERT_NE(position, nullptr);
    const json& accessor = prim.accessors.at("POSITION");
    double extent = 0;
    for (int c = 0; c < 3; ++c)
      extent = std::max(extent, accessor["max"][c].get<double>() - accessor["min"][c].get<double>());
    const double slack = kBoundsFraction * extent;
    for (std::size_t v = 0; v < mesh.vertex_count; ++v)
      for (int c = 0; c < 3; ++c) {
        const double x = component_value(*position, v, c);
        ASSERT_GE(x, accessor["min"][c].get<double>() - slack) << "vertex " << v << " component " << c;
        ASSERT_LE(x, accessor["max"][c].get<double>() + slack) << "vertex " << v << " component " << c;
      }

    if (const DecodedAttribute* weights = find_attribute(mesh, "WEIGHTS_0")) {
      ASSERT_EQ(weights->component_type, kComponentFloat);
      for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        double sum = 0;
        for (int c = 0; c < weights->components; ++c) sum += component_value(*weights, v, c);
        ASSERT_NEAR(sum, 1.0, kWeightSumTolerance) << "vertex " << v;
      }
    }
    if (const DecodedAttribute* joints = find_attribute(mesh, "JOINTS_0")) {
      ASSERT_GT(prim.joint_count, 0u);
      for (std::size_t v = 0; v < mesh.vertex_count; ++v)
        for (int c = 0; c < joints->components; ++c)
          ASSERT_LT(component_value(*joints, v, c), static_cast<double>(prim.joint_count)) << "vertex " << v;
    }
  }
}

// KHR_mesh_quantization formats: the same Draco data delivered as normalized bytes and byte joints.
TEST_P(DracoAssetTest, DecodesIntoQuantisedFormats) {
  const DracoAsset asset = load_asset(GetParam());
  for (const DracoPrimitive& prim : asset.primitives) {
    SCOPED_TRACE(prim.where);
    std::vector<DracoAttributeRequest> requests = prim.requests;
    for (DracoAttributeRequest& r : requests) {
      if (r.semantic == "WEIGHTS_0") {
        r.component_type = kComponentUnsignedByte;
        r.normalized = true;
      } else if (r.semantic == "JOINTS_0") {
        r.component_type = kComponentUnsignedByte;
      }
    }
    const Result<DecodedMesh> quantised = decode_draco_mesh(prim.compressed, requests);
    ASSERT_TRUE(quantised) << quantised.error().message;
    const Result<DecodedMesh> reference = decode_draco_mesh(prim.compressed, prim.requests);
    ASSERT_TRUE(reference) << reference.error().message;

    const DecodedAttribute* weights = find_attribute(*quantised, "WEIGHTS_0");
    const DecodedAttribute* float_weights = find_attribute(*reference, "WEIGHTS_0");
    ASSERT_NE(weights, nullptr);
    EXPECT_TRUE(weights->normalized);
    for (std::size_t v = 0; v < quantised->vertex_count; ++v) {
      int sum = 0;
      for (int c = 0; c < 4; ++c) {
        const double f = std::clamp(component_value(*float_weights, v, c), 0.0, 1.0);
        const double b = component_value(*weights, v, c);
        ASSERT_EQ(b, std::round(f * 255.0)) << "vertex " << v << " component " << c;  // glTF: round(f * 255)
        sum += static_cast<int>(b);
      }
      ASSERT_NEAR(sum, 255, kByteWeightSumTolerance) << "vertex " << v;
    }

    const DecodedAttribute* joints = find_attribute(*quantised, "JOINTS_0");
    const DecodedAttribute* wide_joints = find_attribute(*reference, "JOINTS_0");
    ASSERT_NE(joints, nullptr);
    ASSERT_EQ(joints->bytes.size(), quantised->vertex_count * 4);
    for (std::size_t v = 0; v < quantised->vertex_count; ++v)
      for (int c = 0; c < 4; ++c) ASSERT_EQ(component_value(*joints, v, c), component_value(*wide_joints, v, c));
  }
}

INSTANTIATE_TEST_SUITE_P(Assets, DracoAssetTest,
                         ::testing::Values("CesiumMan/glTF-Draco/CesiumMan.gltf",
                                           "RiggedSimple/glTF-Draco/RiggedSimple.gltf",
                                           "RiggedFigure/glTF-Draco/RiggedFigure.gltf"));

// ---- round trips of a mesh built in code -------------------------------------------------------

constexpr int kGridSide = 24;                // vertices per side
constexpr float kGridWidth_m = 2.0f;         // x extent; y is half of it, z a gentle wave
const char* const kVertexId = "_VERTEX_ID";  // application attribute that survives reordering

template <typename T>
DecodedAttribute make_attribute(std::string semantic, int component_type, int components, bool normalized,
                                const std::vector<T>& values) {
  DecodedAttribute a{std::move(semantic), component_type, components, normalized, {}};
  a.bytes.resize(values.size() * sizeof(T));
  std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

DecodedMesh make_grid() {
  std::vector<float> positions, normals, texcoords;
  std::vector<std::uint8_t> joints, weights;
  std::vector<std::uint16_t> ids;
  for (int j = 0; j < kGridSide; ++j)
    for (int i = 0; i < kGridSide; ++i) {
      const float u = static_cast<float>(i) / (kGridSide - 1);
      const float v = static_cast<float>(j) / (kGridSide - 1);
      const float x = u * kGridWidth_m, y = v * kGridWidth_m * 0.5f;
      const float z = 0.1f * std::sin(3.0f * x) * std::cos(2.0f * y);
      positions.insert(positions.end(), {x, y, z});
      // Normal of z = f(x, y): (-df/dx, -df/dy, 1), normalised.
      glm::vec3 n(-0.3f * std::cos(3.0f * x) * std::cos(2.0f * y), 0.2f * std::sin(3.0f * x) * std::sin(2.0f * y),
                  1.0f);
      n = glm::normalize(n);
      normals.insert(normals.end(), {n.x, n.y, n.z});
      texcoords.insert(texcoords.end(), {u, 1.0f - v});
      const auto joint = static_cast<std::uint8_t>(i * 4 / kGridSide);
      joints.insert(joints.end(), {joint, static_cast<std::uint8_t>(joint + 1), 0, 0});
      const auto w0 = static_cast<std::uint8_t>(255 - (i * 255 / (kGridSide - 1)));
      weights.insert(weights.end(), {w0, static_cast<std::uint8_t>(255 - w0), 0, 0});
      ids.push_back(static_cast<std::uint16_t>(ids.size()));
    }
  DecodedMesh mesh;
  mesh.vertex_count = ids.size();
  for (int j = 0; j + 1 < kGridSide; ++j)
    for (int i = 0; i + 1 < kGridSide; ++i) {
      const std::uint32_t a = j * kGridSide + i, b = a + 1, c = a + kGridSide, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  mesh.attributes.push_back(make_attribute("POSITION", kComponentFloat, 3, false, positions));
  mesh.attributes.push_back(make_attribute("NORMAL", kComponentFloat, 3, false, normals));
  mesh.attributes.push_back(make_attribute("TEXCOORD_0", kComponentFloat, 2, false, texcoords));
  mesh.attributes.push_back(make_attribute("JOINTS_0", kComponentUnsignedByte, 4, false, joints));
  mesh.attributes.push_back(make_attribute("WEIGHTS_0", kComponentUnsignedByte, 4, true, weights));
  mesh.attributes.push_back(make_attribute(kVertexId, kComponentUnsignedShort, 1, false, ids));
  return mesh;
}

std::vector<DracoAttributeRequest> requests_for(const DecodedMesh& mesh, const EncodedDraco& encoded) {
  std::vector<DracoAttributeRequest> requests;
  for (std::size_t i = 0; i < mesh.attributes.size(); ++i) {
    const DecodedAttribute& a = mesh.attributes[i];
    EXPECT_EQ(encoded.attribute_ids[i].first, a.semantic);
    requests.push_back({a.semantic, encoded.attribute_ids[i].second, a.component_type, a.components, a.normalized});
  }
  return requests;
}

// Decoded vertex -> original vertex, through the id attribute.
std::vector<std::size_t> original_vertex_of(const DecodedMesh& decoded) {
  const DecodedAttribute* ids = find_attribute(decoded, kVertexId);
  std::vector<std::size_t> map;
  if (!ids) return map;
  for (std::size_t v = 0; v < decoded.vertex_count; ++v)
    map.push_back(static_cast<std::size_t>(component_value(*ids, v, 0)));
  return map;
}

// A triangle as its vertices rotated to start at the smallest, so winding is kept but the starting
// corner (which Draco chooses) is not.
std::array<std::size_t, 3> canonical_triangle(std::size_t a, std::size_t b, std::size_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

std::set<std::array<std::size_t, 3>> triangles_of(const std::vector<std::uint32_t>& indices,
                                                  const std::vector<std::size_t>& to_original) {
  std::set<std::array<std::size_t, 3>> out;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    auto map = [&](std::uint32_t i) { return to_original.empty() ? std::size_t{i} : to_original.at(i); };
    out.insert(canonical_triangle(map(indices[t]), map(indices[t + 1]), map(indices[t + 2])));
  }
  return out;
}

class DracoRoundTripTest : public ::testing::TestWithParam<int> {};

TEST_P(DracoRoundTripTest, QuantisedAttributesStayWithinOneStep) {
  const DecodedMesh original = make_grid();
  DracoEncodeOptions options;
  options.speed = GetParam();
  const Result<EncodedDraco> encoded = encode_draco_mesh(original, options);
  ASSERT_TRUE(encoded) << encoded.error().message;
  EXPECT_TRUE(has_draco_magic(encoded->bytes));
  ASSERT_EQ(encoded->attribute_ids.size(), original.attributes.size());

  const Result<DecodedMesh> decoded = decode_draco_mesh(encoded->bytes, requests_for(original, *encoded));
  ASSERT_TRUE(decoded) << decoded.error().message;
  ASSERT_EQ(decoded->vertex_count, original.vertex_count);
  ASSERT_EQ(decoded->indices.size(), original.indices.size());
  const std::vector<std::size_t> to_original = original_vertex_of(*decoded);
  ASSERT_EQ(to_original.size(), decoded->vertex_count);
  EXPECT_EQ(std::set<std::size_t>(to_original.begin(), to_original.end()).size(), original.vertex_count)
      << "every original vertex appears once";
  EXPECT_EQ(triangles_of(decoded->indices, to_original), triangles_of(original.indices, {}));

  // Draco quantises over the largest extent of the attribute: the POSITION extent is the grid
  // width, texcoords span 0..1.
  const float position_step = kGridWidth_m / std::exp2(static_cast<float>(options.position_bits));
  const float texcoord_step = 1.0f / std::exp2(static_cast<float>(options.texcoord_bits));
  // Octahedral normals: two coordinates on a grid of 2 / 2^bits, stretched by up to 2 on the sphere.
  const float normal_tolerance = 4.0f / std::exp2(static_cast<float>(options.normal_bits));

  for (std::size_t v = 0; v < decoded->vertex_count; ++v) {
    const std::size_t o = to_original[v];
    for (const DecodedAttribute& a : decoded->attributes) {
      const DecodedAttribute* source = find_attribute(original, a.semantic);
      ASSERT_NE(source, nullptr);
      ASSERT_EQ(a.component_type, source->component_type);
      if (a.semantic == "NORMAL") {
        const glm::vec3 n(component_value(a, v, 0), component_value(a, v, 1), component_value(a, v, 2));
        const glm::vec3 n0(component_value(*source, o, 0), component_value(*source, o, 1),
                           component_value(*source, o, 2));
        ASSERT_TRUE(test::vec_near(n, n0, normal_tolerance)) << "vertex " << o;
        continue;
      }
      const float step = a.semantic == "POSITION" ? position_step : a.semantic == "TEXCOORD_0" ? texcoord_step : 0.0f;
      for (int c = 0; c < a.components; ++c)
        ASSERT_NEAR(component_value(a, v, c), component_value(*source, o, c), step)
            << a.semantic << " of vertex " << o << " component " << c;
    }
  }
}

TEST_P(DracoRoundTripTest, ZeroBitsIsLossless) {
  const DecodedMesh original = make_grid();
  DracoEncodeOptions options;
  options.speed = GetParam();
  options.position_bits = options.normal_bits = options.texcoord_bits = options.generic_bits = 0;
  const Result<EncodedDraco> encoded = encode_draco_mesh(original, options);
  ASSERT_TRUE(encoded) << encoded.error().message;
  const Result<DecodedMesh> decoded = decode_draco_mesh(encoded->bytes, requests_for(original, *encoded));
  ASSERT_TRUE(decoded) << decoded.error().message;
  ASSERT_EQ(decoded->vertex_count, original.vertex_count);
  const std::vector<std::size_t> to_original = original_vertex_of(*decoded);
  ASSERT_EQ(to_original.size(), decoded->vertex_count);
  EXPECT_EQ(triangles_of(decoded->indices, to_original), triangles_of(original.indices, {}));
  for (std::size_t i = 0; i < original.attributes.size(); ++i) {
    const DecodedAttribute& a = decoded->attributes[i];
    const DecodedAttribute& source = original.attributes[i];
    const std::size_t element = a.components * static_cast<std::size_t>(component_size(a.component_type));
    for (std::size_t v = 0; v < decoded->vertex_count; ++v)
      ASSERT_EQ(std::memcmp(a.bytes.data() + v * element, source.bytes.data() + to_original[v] * element, element), 0)
          << a.semantic << " of vertex " << to_original[v];
  }
}

double surface_area_m2(const DecodedMesh& mesh) {
  const DecodedAttribute* position = find_attribute(mesh, "POSITION");
  auto at = [&](std::uint32_t v) {
    return glm::dvec3(component_value(*position, v, 0), component_value(*position, v, 1),
                      component_value(*position, v, 2));
  };
  double area = 0;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::dvec3 a = at(mesh.indices[t]), b = at(mesh.indices[t + 1]), c = at(mesh.indices[t + 2]);
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  return area;
}

// Re-encoding decoded data merges the vertices that are identical in every attribute (CesiumMan
// decodes to 3572 points, of which 2612 are distinct), so vertices are matched by position.
TEST_P(DracoRoundTripTest, AssetReencodesToTheSameSurface) {
  const DracoAsset asset = load_asset("CesiumMan/glTF-Draco/CesiumMan.gltf");
  ASSERT_FALSE(asset.primitives.empty());
  const DracoPrimitive& prim = asset.primitives.front();
  const Result<DecodedMesh> first = decode_draco_mesh(prim.compressed, prim.requests);
  ASSERT_TRUE(first) << first.error().message;
  DracoEncodeOptions options;
  options.speed = GetParam();
  const Result<EncodedDraco> encoded = encode_draco_mesh(*first, options);
  ASSERT_TRUE(encoded) << encoded.error().message;
  const Result<DecodedMesh> second = decode_draco_mesh(encoded->bytes, requests_for(*first, *encoded));
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_EQ(second->indices.size(), first->indices.size());
  EXPECT_LE(second->vertex_count, first->vertex_count);

  const DecodedAttribute* p1 = find_attribute(*first, "POSITION");
  const DecodedAttribute* p2 = find_attribute(*second, "POSITION");
  const DecodedAttribute* uv1 = find_attribute(*first, "TEXCOORD_0");
  const DecodedAttribute* uv2 = find_attribute(*second, "TEXCOORD_0");
  const DecodedAttribute* j1 = find_attribute(*first, "JOINTS_0");
  const DecodedAttribute* j2 = find_attribute(*second, "JOINTS_0");
  double extent = 0;
  for (int c = 0; c < 3; ++c) {
    const json& accessor = prim.accessors.at("POSITION");
    extent = std::max(extent, accessor["max"][c].get<double>() - accessor["min"][c].get<double>());
  }
  const double position_step = extent / std::exp2(options.position_bits);
  const double texcoord_step = 1.0 / std::exp2(options.texcoord_bits);
  for (std::size_t v = 0; v < second->vertex_count; ++v) {
    bool matched = false;
    for (std::size_t u = 0; u < first->vertex_count && !matched; ++u) {
      bool same = true;
      for (int c = 0; c < 3 && same; ++c)
        same = std::fabs(component_value(*p2, v, c) - component_value(*p1, u, c)) <= position_step;
      for (int c = 0; c < 2 && same; ++c)
        same = std::fabs(component_value(*uv2, v, c) - component_value(*uv1, u, c)) <= texcoord_step;
      for (int c = 0; c < 4 && same; ++c) same = component_value(*j2, v, c) == component_value(*j1, u, c);
      matched = same;
    }
    ASSERT_TRUE(matched) << "re-encoded vertex " << v << " matches no decoded vertex";
  }
  EXPECT_NEAR(surface_area_m2(*second), surface_area_m2(*first), 1e-3 * surface_area_m2(*first));
}

INSTANTIATE_TEST_SUITE_P(Speeds, DracoRoundTripTest, ::testing::Values(0, 5, 10),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "speed" + std::to_string(info.param);
                         });

// ---- rejection -------------------------------------------------------------------------------

std::vector<std::uint8_t> cesium_man_draco() {
  return load_asset("CesiumMan/glTF-Draco/CesiumMan.gltf").primitives.at(0).compressed;
}

std::vector<DracoAttributeRequest> cesium_man_requests() {
  return load_asset("CesiumMan/glTF-Draco/CesiumMan.gltf").primitives.at(0).requests;
}

void expect_bad_input(const Result<DecodedMesh>& r, const std::string& fragment) {
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
}

TEST(DracoDecode, RejectsEmptyBuffer) { expect_bad_input(decode_draco_mesh({}, {}), "empty"); }

TEST(DracoDecode, RejectsGarbage) {
  std::vector<std::uint8_t> garbage(256);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<std::uint8_t>(i * 37 + 11);
  expect_bad_input(decode_draco_mesh(garbage, {}), "Draco");
  EXPECT_FALSE(has_draco_magic(garbage));
}

TEST(DracoDecode, RejectsGarbageAfterTheMagic) {
  std::vector<std::uint8_t> bytes = {'D', 'R', 'A', 'C', 'O'};
  for (int i = 0; i < 200; ++i) bytes.push_back(static_cast<std::uint8_t>(i * 91 + 7));
  EXPECT_TRUE(has_draco_magic(bytes));
  expect_bad_input(decode_draco_mesh(bytes, {}), "Draco");
}

TEST(DracoDecode, RejectsTruncatedBuffers) {
  const std::vector<std::uint8_t> full = cesium_man_draco();
  const std::vector<DracoAttributeRequest> requests = cesium_man_requests();
  ASSERT_TRUE(decode_draco_mesh(full, requests));
  for (std::size_t length : {std::size_t{3}, std::size_t{5}, std::size_t{11}, std::size_t{64}, full.size() / 4,
                             full.size() / 2, full.size() - 100}) {
    const std::vector<std::uint8_t> cut(full.begin(), full.begin() + length);
    const Result<DecodedMesh> r = decode_draco_mesh(cut, requests);
    EXPECT_FALSE(r) << length << " of " << full.size() << " bytes decoded";
  }
}

TEST(DracoDecode, RejectsMissingAttributeId) {
  std::vector<DracoAttributeRequest> requests = cesium_man_requests();
  for (DracoAttributeRequest& r : requests)
    if (r.semantic == "NORMAL") r.draco_id = 99;
  expect_bad_input(decode_draco_mesh(cesium_man_draco(), requests), "attribute id 99 for NORMAL not found");
}

TEST(DracoDecode, RejectsComponentCountMismatch) {
  expect_bad_input(decode_draco_mesh(cesium_man_draco(), {{"POSITION", 2, kComponentFloat, 2, false}}),
                   "has 3 components, the accessor declares 2");
}

TEST(DracoDecode, RejectsInvalidRequests) {
  const std::vector<std::uint8_t> bytes = cesium_man_draco();
  expect_bad_input(decode_draco_mesh(bytes, {{"POSITION", 2, 5124, 3, false}}), "not a glTF component type");
  expect_bad_input(decode_draco_mesh(bytes, {{"POSITION", 2, kComponentFloat, 5, false}}), "1 to 4");
  expect_bad_input(decode_draco_mesh(bytes, {{"POSITION", 2, kComponentFloat, 0, false}}), "1 to 4");
  expect_bad_input(decode_draco_mesh(bytes, {{"POSITION", 2, kComponentFloat, 3, true}}), "normalized");
  expect_bad_input(decode_draco_mesh(bytes, {{"POSITION", -1, kComponentFloat, 3, false}}), "not a valid id");
}

TEST(DracoDecode, RejectsValuesThatDoNotFit) {
  // Normals reach -1, which an unnormalized UNSIGNED_BYTE cannot hold.
  expect_bad_input(decode_draco_mesh(cesium_man_draco(), {{"NORMAL", 1, kComponentUnsignedByte, 3, false}}),
                   "does not fit UNSIGNED_BYTE");
  const DecodedMesh grid = make_grid();
  const Result<EncodedDraco> encoded = encode_draco_mesh(grid, {});
  ASSERT_TRUE(encoded) << encoded.error().message;
  const int id = encoded->attribute_ids.back().second;
  expect_bad_input(decode_draco_mesh(encoded->bytes, {{kVertexId, id, kComponentUnsignedByte, 1, false}}),
                   "does not fit UNSIGNED_BYTE");
}

// A real Draco 2.3 point cloud of 4 points (sequential encoding), made with draco::Encoder::EncodePointCloudToBuffer.
constexpr std::uint8_t kPointCloud[] = {
    0x44, 0x52, 0x41, 0x43, 0x4f, 0x02, 0x03, 0x00, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x01, 0x01, 0x00,
    0x09, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80,
    0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f};

TEST(DracoDecode, RejectsPointCloud) {
  EXPECT_TRUE(has_draco_magic(kPointCloud));
  expect_bad_input(decode_draco_mesh(kPointCloud, {{"POSITION", 0, kComponentFloat, 3, false}}), "point cloud");
}

TEST(DracoMagic, NeedsAllFiveBytes) {
  const std::uint8_t short_magic[] = {'D', 'R', 'A', 'C'};
  const std::uint8_t wrong_case[] = {'D', 'r', 'a', 'c', 'o'};
  EXPECT_FALSE(has_draco_magic(short_magic));
  EXPECT_FALSE(has_draco_magic(wrong_case));
  EXPECT_FALSE(has_draco_magic({}));
}

void expect_encode_error(const DecodedMesh& mesh, const DracoEncodeOptions& options, ErrorCode code,
                         const std::string& fragment) {
  const Result<EncodedDraco> r = encode_draco_mesh(mesh, options);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, code);
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
}

TEST(DracoEncode, RejectsOptionsOutOfRange) {
  const DecodedMesh grid = make_grid();
  DracoEncodeOptions options;
  options.position_bits = 31;
  expect_encode_error(grid, options, ErrorCode::kUsage, "position_bits");
  options = {};
  options.normal_bits = -1;
  expect_encode_error(grid, options, ErrorCode::kUsage, "normal_bits");
  options = {};
  options.speed = 11;
  expect_encode_error(grid, options, ErrorCode::kUsage, "speed");
}

TEST(DracoEncode, RejectsMeshWithoutTriangles) {
  DecodedMesh mesh = make_grid();
  mesh.indices.clear();
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "no triangles");
  mesh = make_grid();
  mesh.indices.pop_back();
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "whole number of triangles");
}

TEST(DracoEncode, RejectsIndexOutOfRange) {
  DecodedMesh mesh = make_grid();
  mesh.indices[7] = static_cast<std::uint32_t>(mesh.vertex_count);
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "index 7");
}

TEST(DracoEncode, RejectsAttributeOfWrongSize) {
  DecodedMesh mesh = make_grid();
  mesh.attributes[2].bytes.pop_back();
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "TEXCOORD_0 has");
}

TEST(DracoEncode, RejectsInvalidAttributeFormats) {
  DecodedMesh mesh = make_grid();
  mesh.attributes[0].normalized = true;
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "normalized");
  mesh = make_grid();
  mesh.attributes[0].component_type = 5124;
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "not a glTF component type");
  mesh = make_grid();
  mesh.attributes[0].components = 5;
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "1 to 4");
}

TEST(DracoEncode, RejectsMeshWithoutPositions) {
  DecodedMesh mesh = make_grid();
  mesh.attributes.erase(mesh.attributes.begin());
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "no POSITION");
  mesh.attributes.clear();
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "no attributes");
  mesh = make_grid();
  mesh.vertex_count = 0;
  expect_encode_error(mesh, {}, ErrorCode::kBadInput, "no vertices");
}

}  // namespace
}  // namespace anim
