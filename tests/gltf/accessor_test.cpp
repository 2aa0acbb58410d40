// Tests for glTF accessor reading and writing: layouts, byteStride, normalised integers, matrix column padding, sparse
// data, add_float_accessor, the component decoder and accessor_reference.
#include "libanim/gltf/accessor.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/compress/key_reduction.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::fails_with;
using test::GltfBuilder;
using test::no_files;
using test::to_bytes;

TEST(Accessor, ComponentSizes) {
  EXPECT_EQ(component_size(kComponentByte), 1);
  EXPECT_EQ(component_size(kComponentUnsignedByte), 1);
  EXPECT_EQ(component_size(kComponentShort), 2);
  EXPECT_EQ(component_size(kComponentUnsignedShort), 2);
  EXPECT_EQ(component_size(kComponentUnsignedInt), 4);
  EXPECT_EQ(component_size(kComponentFloat), 4);
  EXPECT_EQ(component_size(5124), 0);  // signed INT is not a glTF component type
  EXPECT_EQ(component_size(0), 0);
}

TEST(Accessor, TypeComponents) {
  EXPECT_EQ(type_components("SCALAR"), 1);
  EXPECT_EQ(type_components("VEC2"), 2);
  EXPECT_EQ(type_components("VEC3"), 3);
  EXPECT_EQ(type_components("VEC4"), 4);
  EXPECT_EQ(type_components("MAT2"), 4);
  EXPECT_EQ(type_components("MAT3"), 9);
  EXPECT_EQ(type_components("MAT4"), 16);
  EXPECT_EQ(type_components("vec3"), 0);
  EXPECT_EQ(type_components(""), 0);
}

// Element sizes from the glTF data alignment rule: matrix columns start on 4-byte boundaries.
TEST(Accessor, LayoutPadsMatrixColumnsOfSmallComponents) {
  struct Case {
    int component_type;
    const char* type;
    std::size_t element_size;
  };
  const Case cases[] = {{5121, "MAT2", 8},  {5121, "MAT3", 12}, {5121, "MAT4", 16}, {5123, "MAT2", 8},
                        {5122, "MAT3", 24}, {5123, "MAT4", 32}, {5126, "MAT2", 16}, {5126, "MAT3", 36},
                        {5126, "MAT4", 64}, {5121, "VEC3", 3},  {5123, "VEC3", 6},  {5126, "SCALAR", 4}};
  for (const Case& c : cases) {
    GltfBuilder b;
    b.add_accessor(-1, c.component_type, c.type, 2);
    auto layout = accessor_layout(b.json, 0);
    ASSERT_TRUE(layout) << layout.error().message;
    EXPECT_EQ(layout->element_size, c.element_size) << c.type << " of " << c.component_type;
    EXPECT_EQ(layout->stride, c.element_size) << c.type << " of " << c.component_type;
    EXPECT_EQ(layout->count, 2u);
    EXPECT_EQ(layout->components, type_components(c.type));
  }
}

TEST(Accessor, LayoutTakesTheByteStrideOfItsBufferView) {
  GltfBuilder b;
  const int view = b.add_view(Bytes(64), 16);
  b.add_accessor(view, 5126, "VEC3", 4, 0, false);
  b.add_accessor(view, 5121, "VEC4", 4, 12, true);
  auto floats = accessor_layout(b.json, 0);
  ASSERT_TRUE(floats);
  EXPECT_EQ(floats->element_size, 12u);
  EXPECT_EQ(floats->stride, 16u);
  EXPECT_FALSE(floats->normalized);
  auto bytes = accessor_layout(b.json, 1);
  ASSERT_TRUE(bytes);
  EXPECT_EQ(bytes->element_size, 4u);
  EXPECT_EQ(bytes->stride, 16u);
  EXPECT_TRUE(bytes->normalized);
  EXPECT_EQ(bytes->component_type, 5121);
}

TEST(Accessor, LayoutRejectsAnUnknownComponentType) {
  GltfBuilder b;
  b.add_accessor(-1, 5124, "SCALAR", 1);
  EXPECT_TRUE(fails_with(accessor_layout(b.json, 0), ErrorCode::kBadInput, "/accessors/0/componentType",
                         "unknown componentType"));
}

TEST(Accessor, LayoutRejectsAnUnknownType) {
  GltfBuilder b;
  b.add_accessor(-1, 5126, "VEC3", 1);
  b.add_accessor(-1, 5126, "VEC5", 1);
  EXPECT_TRUE(fails_with(accessor_layout(b.json, 1), ErrorCode::kBadInput, "/accessors/1/type", "unknown type 'VEC5'"));
}

TEST(Accessor, ReadsTightlyPackedFloats) {
  GltfBuilder b;
  const std::vector<float> values = {1.5f, -2.25f, 3.0f, 1e-30f, 4e30f, -0.0f};
  b.add_floats(values, "VEC3", 3);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto read = read_accessor_floats(doc, 0);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(*read, values);
}

TEST(Accessor, ReadsInterleavedAttributesThroughByteStride) {
  GltfBuilder b;
  // position, normal, position, normal: stride 24.
  const int view = b.add_view(to_bytes(std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}), 24);
  b.add_accessor(view, 5126, "VEC3", 2, 0);
  b.add_accessor(view, 5126, "VEC3", 2, 12);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto positions = read_accessor_floats(doc, 0);
  auto normals = read_accessor_floats(doc, 1);
  ASSERT_TRUE(positions);
  ASSERT_TRUE(normals);
  EXPECT_EQ(*positions, (std::vector<float>{1, 2, 3, 7, 8, 9}));
  EXPECT_EQ(*normals, (std::vector<float>{4, 5, 6, 10, 11, 12}));
}

TEST(Accessor, ReadsScalarsWithAStrideWiderThanAnElement) {
  GltfBuilder b;
  b.add_floats({-1, -1}, "SCALAR", 1);  // a first view, so the strided one has a byteOffset
  const int view = b.add_view(to_bytes(std::vector<float>{99, 1, 99, 2, 99, 3}), 8);
  b.add_accessor(view, 5126, "SCALAR", 3, 4);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(doc.json["bufferViews"][1]["byteOffset"], 8);
  auto read = read_accessor_floats(doc, 1);
  ASSERT_TRUE(read);
  EXPECT_EQ(*read, (std::vector<float>{1, 2, 3}));
}

TEST(Accessor, MapsNormalizedSignedIntegersToMinusOneOne) {
  GltfBuilder b;
  b.add_accessor(b.add_view(to_bytes(std::vector<std::int8_t>{-128, -127, 0, 64, 127})), 5120, "SCALAR", 5, 0, true);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::int16_t>{-32768, -32767, 16384, 32767})), 5122, "SCALAR", 4, 0,
                 true);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto bytes = read_accessor_floats(doc, 0);
  auto shorts = read_accessor_floats(doc, 1);
  ASSERT_TRUE(bytes);
  ASSERT_TRUE(shorts);
  EXPECT_EQ(*bytes, (std::vector<float>{-1.0f, -1.0f, 0.0f, 64 / 127.0f, 1.0f}));
  EXPECT_EQ(*shorts, (std::vector<float>{-1.0f, -1.0f, 16384 / 32767.0f, 1.0f}));
}

TEST(Accessor, MapsNormalizedUnsignedIntegersToZeroOne) {
  GltfBuilder b;
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint8_t>{0, 51, 255})), 5121, "SCALAR", 3, 0, true);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>{0, 65535, 32768})), 5123, "SCALAR", 3, 0, true);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto bytes = read_accessor_floats(doc, 0);
  auto shorts = read_accessor_floats(doc, 1);
  ASSERT_TRUE(bytes);
  ASSERT_TRUE(shorts);
  EXPECT_EQ(*bytes, (std::vector<float>{0.0f, 0.2f, 1.0f}));
  EXPECT_EQ(*shorts, (std::vector<float>{0.0f, 1.0f, 32768 / 65535.0f}));
}

TEST(Accessor, ReadsIntegersThatAreNotNormalizedAsTheirValues) {
  GltfBuilder b;
  b.add_accessor(b.add_view(to_bytes(std::vector<std::int8_t>{-5, 7})), 5120, "SCALAR", 2);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>{65535, 3})), 5123, "SCALAR", 2);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint32_t>{4000000000u, 1})), 5125, "SCALAR", 2);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_floats(doc, 0), (std::vector<float>{-5.0f, 7.0f}));
  EXPECT_EQ(*read_accessor_floats(doc, 1), (std::vector<float>{65535.0f, 3.0f}));
  EXPECT_EQ(*read_accessor_floats(doc, 2), (std::vector<float>{4e9f, 1.0f}));
}

TEST(Accessor, SkipsTheColumnPaddingOfByteMatrices) {
  GltfBuilder b;
  // Two MAT2 of unsigned bytes: each column 2 bytes + 2 bytes padding (filled with 99 to be seen).
  b.add_accessor(b.add_view({1, 2, 99, 99, 3, 4, 99, 99, 5, 6, 99, 99, 7, 8, 99, 99}), 5121, "MAT2", 2);
  // One MAT3 of unsigned bytes: columns of 3 bytes + 1 padding.
  b.add_accessor(b.add_view({1, 2, 3, 99, 4, 5, 6, 99, 7, 8, 9, 99}), 5121, "MAT3", 1);
  // A normalised MAT2 of signed bytes.
  b.add_accessor(b.add_view({127, 0x81, 99, 99, 0, 127, 99, 99}), 5120, "MAT2", 1, 0, true);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto mat2 = read_accessor_floats(doc, 0);
  auto mat3 = read_accessor_floats(doc, 1);
  auto normalized = read_accessor_floats(doc, 2);
  ASSERT_TRUE(mat2) << mat2.error().message;
  ASSERT_TRUE(mat3) << mat3.error().message;
  ASSERT_TRUE(normalized) << normalized.error().message;
  EXPECT_EQ(*mat2, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(*mat3, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(*normalized, (std::vector<float>{1, -1, 0, 1}));
}

TEST(Accessor, SkipsTheColumnPaddingOfShortMatrices) {
  GltfBuilder b;
  // MAT3 of shorts: columns of 6 bytes + 2 padding; MAT2 of shorts has none.
  b.add_accessor(b.add_view(to_bytes(std::vector<std::int16_t>{1, 2, 3, 99, 4, 5, 6, 99, 7, 8, 9, 99})), 5122, "MAT3",
                 1);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>{1, 2, 3, 4, 5, 6, 7, 8})), 5123, "MAT2", 2);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_floats(doc, 0), (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(*read_accessor_floats(doc, 1), (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(Accessor, ReadsFloatMatrices) {
  GltfBuilder b;
  std::vector<float> m(32);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = static_cast<float>(i) * 0.5f;
  b.add_floats(m, "MAT4", 16);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_floats(doc, 0), m);
}

TEST(Accessor, ReadsUnsignedIntegersAsTheyAre) {
  GltfBuilder b;
  b.add_accessor(b.add_view({0, 1, 2, 255}), 5121, "SCALAR", 4);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>{0, 65535})), 5123, "SCALAR", 2);
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint32_t>{4000000000u, 7})), 5125, "SCALAR", 2);
  b.add_accessor(b.add_view({0, 1, 2, 3, 4, 5, 6, 7}), 5121, "VEC4", 2);  // JOINTS_0
  b.add_accessor(b.add_view({255, 128}), 5121, "SCALAR", 2, 0, true);     // normalisation ignored
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_uints(doc, 0), (std::vector<std::uint32_t>{0, 1, 2, 255}));
  EXPECT_EQ(*read_accessor_uints(doc, 1), (std::vector<std::uint32_t>{0, 65535}));
  EXPECT_EQ(*read_accessor_uints(doc, 2), (std::vector<std::uint32_t>{4000000000u, 7}));
  EXPECT_EQ(*read_accessor_uints(doc, 3), (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(*read_accessor_uints(doc, 4), (std::vector<std::uint32_t>{255, 128}));
}

TEST(Accessor, ReadsUnsignedIntegersThroughByteStride) {
  GltfBuilder b;
  b.add_accessor(b.add_view({1, 2, 3, 4, 9, 9, 9, 9, 5, 6, 7, 8}, 8), 5121, "VEC4", 2);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_uints(doc, 0), (std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(Accessor, ReadsAnAccessorWithoutBufferViewAsZeros) {
  GltfBuilder b;
  b.add_accessor(-1, 5126, "VEC3", 2);
  b.add_accessor(-1, 5123, "SCALAR", 3);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_floats(doc, 0), std::vector<float>(6, 0.0f));
  EXPECT_EQ(*read_accessor_uints(doc, 1), std::vector<std::uint32_t>(3, 0u));
}

// Adds sparse substitution to accessor `index`: `count` entries, indices of `index_type`.
void add_sparse(GltfBuilder& b, int index, std::size_t count, int index_type, int index_view, int value_view,
                std::size_t value_offset = 0) {
  Json sparse = {{"count", count},
                 {"indices", {{"bufferView", index_view}, {"componentType", index_type}}},
                 {"values", {{"bufferView", value_view}}}};
  if (value_offset != 0) sparse["values"]["byteOffset"] = value_offset;
  b.json["accessors"][index]["sparse"] = sparse;
}

TEST(Accessor, AppliesSparseValuesOverABufferView) {
  GltfBuilder b;
  b.add_floats({0, 1, 2, 3, 4}, "SCALAR", 1);
  add_sparse(b, 0, 2, 5121, b.add_view({1, 3}), b.add_view(to_bytes(std::vector<float>{10, 30})));
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto read = read_accessor_floats(doc, 0);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(*read, (std::vector<float>{0, 10, 2, 30, 4}));
}

TEST(Accessor, AppliesSparseValuesOverZeros) {
  GltfBuilder b;
  b.add_accessor(-1, 5126, "VEC3", 4);
  // The values start after 4 bytes of something else in their view.
  add_sparse(b, 0, 2, 5123, b.add_view(to_bytes(std::vector<std::uint16_t>{0, 2})),
             b.add_view(to_bytes(std::vector<float>{-9, 1, 2, 3, 4, 5, 6})), 4);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto read = read_accessor_floats(doc, 0);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(*read, (std::vector<float>{1, 2, 3, 0, 0, 0, 4, 5, 6, 0, 0, 0}));
}

TEST(Accessor, AppliesSparseValuesWithUnsignedIntIndicesToUints) {
  GltfBuilder b;
  b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>{5, 6, 7})), 5123, "SCALAR", 3);
  add_sparse(b, 0, 1, 5125, b.add_view(to_bytes(std::vector<std::uint32_t>{2})),
             b.add_view(to_bytes(std::vector<std::uint16_t>{900})));
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_uints(doc, 0), (std::vector<std::uint32_t>{5, 6, 900}));
}

TEST(Accessor, NormalizesSparseValues) {
  GltfBuilder b;
  b.add_accessor(-1, 5121, "SCALAR", 3, 0, true);
  add_sparse(b, 0, 1, 5121, b.add_view({1}), b.add_view({255}));
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(*read_accessor_floats(doc, 0), (std::vector<float>{0.0f, 1.0f, 0.0f}));
}

// Sparse values follow the base accessor's alignment rules, so byte matrices keep their column padding.
TEST(Accessor, SkipsTheColumnPaddingOfSparseMatrixValues) {
  GltfBuilder b;
  b.add_accessor(b.add_view({1, 2, 99, 99, 3, 4, 99, 99, 5, 6, 99, 99, 7, 8, 99, 99}), 5121, "MAT2", 2);
  add_sparse(b, 0, 1, 5121, b.add_view({1}), b.add_view({10, 20, 99, 99, 30, 40, 99, 99}));
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto read = read_accessor_floats(doc, 0);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(*read, (std::vector<float>{1, 2, 3, 4, 10, 20, 30, 40}));
}

// Sparse parts are checked at load (validate_data.cpp), so read_accessor_floats never meets bad ones.
TEST(Accessor, RejectsASparseIndexOutOfRangeAtLoad) {
  GltfBuilder b;
  b.add_floats({0, 1, 2}, "SCALAR", 1);
  add_sparse(b, 0, 2, 5121, b.add_view({1, 5}), b.add_view(to_bytes(std::vector<float>{10, 50})));
  EXPECT_TRUE(fails_with(parse_document(b.glb(), no_files()), ErrorCode::kBadInput, "/accessors/0/sparse/indices",
                         "sparse index 1 is 5, past the accessor's count 3"));
}

TEST(Accessor, RejectsSparseIndicesThatAreNotUnsignedAtLoad) {
  GltfBuilder b;
  b.add_floats({0, 1, 2}, "SCALAR", 1);
  add_sparse(b, 0, 1, 5120, b.add_view({1}), b.add_view(to_bytes(std::vector<float>{10})));
  EXPECT_TRUE(fails_with(parse_document(b.glb(), no_files()), ErrorCode::kBadInput,
                         "/accessors/0/sparse/indices/componentType", "must be 5121, 5123 or 5125"));
}

TEST(Accessor, RejectsSparseDataOutsideItsBufferViewAtLoad) {
  GltfBuilder b;
  b.add_floats({0, 1, 2, 3}, "SCALAR", 1);
  // Three entries, but only two indices and two values are stored.
  add_sparse(b, 0, 3, 5121, b.add_view({0, 1}), b.add_view(to_bytes(std::vector<float>{10, 11, 12})));
  EXPECT_TRUE(fails_with(parse_document(b.glb(), no_files()), ErrorCode::kBadInput, "/accessors/0/sparse/indices",
                         "sparse indices need 3 x 1 bytes from byteOffset 0, but bufferView"));
  GltfBuilder values_short;
  values_short.add_floats({0, 1, 2, 3}, "SCALAR", 1);
  add_sparse(values_short, 0, 2, 5121, values_short.add_view({0, 1}),
             values_short.add_view(to_bytes(std::vector<float>{10})));
  EXPECT_TRUE(fails_with(parse_document(values_short.glb(), no_files()), ErrorCode::kBadInput,
                         "/accessors/0/sparse/values",
                         "sparse values need 2 x 4 bytes from byteOffset 0, but bufferView"));
}

// sparse.count * 4 bytes wraps to 0 in 64 bits: the size check must not be fooled into reading
// past the indices' bufferView.
TEST(Accessor, RejectsASparseCountWhoseByteSizeOverflows) {
  GltfBuilder b;
  b.add_accessor(-1, 5126, "SCALAR", std::size_t{1} << 62);
  // Two indices are stored; the second (5) would only be read by running past the declared range.
  add_sparse(b, 0, std::size_t{1} << 62, 5125, b.add_view(to_bytes(std::vector<std::uint32_t>{0, 5})),
             b.add_view(to_bytes(std::vector<float>{7})));
  EXPECT_TRUE(fails_with(parse_document(b.glb(), no_files()), ErrorCode::kBadInput, "/accessors/0/sparse/indices",
                         "sparse indices need 4611686018427387904 x 4 bytes"));
}

TEST(AddFloatAccessor, AppendsAnAccessorInANewBufferWithMinMax) {
  auto b = test::animated_node();
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const std::vector<float> values = {1, 5, -2, 3, -1, 0};
  const int index = add_float_accessor(doc, values, "VEC3", true);
  EXPECT_EQ(index, 2);
  EXPECT_EQ(doc.new_data_buffer, 1);
  ASSERT_EQ(doc.buffers.size(), 2u);
  EXPECT_EQ(doc.buffers[1], to_bytes(values));
  EXPECT_EQ(doc.json["buffers"][1], (Json{{"byteLength", 24}}));
  EXPECT_EQ(doc.json["bufferViews"][2], (Json{{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 24}}));
  const Json& acc = doc.json["accessors"][2];
  EXPECT_EQ(acc["bufferView"], 2);
  EXPECT_EQ(acc["componentType"], 5126);
  EXPECT_EQ(acc["count"], 2);
  EXPECT_EQ(acc["type"], "VEC3");
  EXPECT_EQ(acc["min"].get<std::vector<float>>(), (std::vector<float>{1, -1, -2}));
  EXPECT_EQ(acc["max"].get<std::vector<float>>(), (std::vector<float>{3, 5, 0}));
  auto read = read_accessor_floats(doc, index);
  ASSERT_TRUE(read);
  EXPECT_EQ(*read, values);
}

TEST(AddFloatAccessor, LeavesOutMinMaxWhenNotAsked) {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}}};
  const int index = add_float_accessor(doc, std::vector<float>{0.5f, 0.25f}, "SCALAR", false);
  EXPECT_EQ(index, 0);
  const Json& acc = doc.json["accessors"][0];
  EXPECT_FALSE(acc.contains("min"));
  EXPECT_FALSE(acc.contains("max"));
  EXPECT_EQ(acc["count"], 2);
  EXPECT_EQ(doc.json["buffers"], Json::parse(R"([{"byteLength": 8}])"));
  EXPECT_EQ(*read_accessor_floats(doc, 0), (std::vector<float>{0.5f, 0.25f}));
}

TEST(AddFloatAccessor, AlignsEachNewBufferViewTo4Bytes) {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}}};
  const std::vector<std::uint8_t> three = {1, 2, 3};
  EXPECT_EQ(add_buffer_view(doc, three), 0);
  const int index = add_float_accessor(doc, std::vector<float>{1, 2, 3, 4}, "VEC2", true);
  EXPECT_EQ(doc.json["bufferViews"][1], (Json{{"buffer", 0}, {"byteOffset", 4}, {"byteLength", 16}}));
  EXPECT_EQ(doc.json["buffers"][0]["byteLength"], 20);
  EXPECT_EQ(doc.buffers[0].size(), 20u);
  EXPECT_EQ(doc.buffers[0][3], 0);  // padding
  EXPECT_EQ(*read_accessor_floats(doc, index), (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(doc.json["accessors"][index]["min"].get<std::vector<float>>(), (std::vector<float>{1, 2}));
  EXPECT_EQ(doc.json["accessors"][index]["max"].get<std::vector<float>>(), (std::vector<float>{3, 4}));
}

// The one decoder computes in double; accessor reads used float arithmetic before, and the float
// of the double quotient must be that float quotient for every 8- and 16-bit value (output bytes
// of every tool depend on it).
template <typename Int>
void expect_float_quotient_for_every_value(int component_type) {
  const float max = static_cast<float>(std::numeric_limits<Int>::max());
  for (long long i = std::numeric_limits<Int>::min(); i <= std::numeric_limits<Int>::max(); ++i) {
    const Int c = static_cast<Int>(i);
    std::uint8_t bytes[sizeof(Int)];
    std::memcpy(bytes, &c, sizeof(Int));
    float expected = static_cast<float>(c) / max;
    if (expected < -1.0f) expected = -1.0f;
    ASSERT_EQ(static_cast<float>(read_component(bytes, component_type, true)), expected) << i;
    ASSERT_EQ(read_component(bytes, component_type, false), static_cast<double>(c)) << i;
  }
}

TEST(ReadComponent, NormalizedValuesEqualTheFloatQuotientForEvery8And16BitValue) {
  expect_float_quotient_for_every_value<std::int8_t>(kComponentByte);
  expect_float_quotient_for_every_value<std::uint8_t>(kComponentUnsignedByte);
  expect_float_quotient_for_every_value<std::int16_t>(kComponentShort);
  expect_float_quotient_for_every_value<std::uint16_t>(kComponentUnsignedShort);
}

TEST(ReadComponent, FloatsUnsignedIntsAndUnknownTypes) {
  const float f = 0.3f;
  std::uint8_t bytes[4];
  std::memcpy(bytes, &f, 4);
  EXPECT_EQ(read_component(bytes, kComponentFloat, false), static_cast<double>(f));
  const std::uint32_t u = 4000000000u;
  std::memcpy(bytes, &u, 4);
  EXPECT_EQ(read_component(bytes, kComponentUnsignedInt, true), 4000000000.0) << "UNSIGNED_INT has no normalized form";
  EXPECT_EQ(read_component_uint(bytes, kComponentUnsignedInt), u);
  EXPECT_EQ(read_component(bytes, 5124, false), 0.0);
  EXPECT_EQ(read_component_uint(bytes, 5124), 0u);
}

TEST(ReadComponent, AFloatOutsideUint32NamesNoIndex) {
  std::uint8_t bytes[4];
  for (const float f : {-1.0f, 5e9f, std::numeric_limits<float>::quiet_NaN()}) {
    std::memcpy(bytes, &f, 4);
    EXPECT_EQ(read_component_uint(bytes, kComponentFloat), 0xFFFFFFFFu) << f;
  }
  const float seven = 7.9f;
  std::memcpy(bytes, &seven, 4);
  EXPECT_EQ(read_component_uint(bytes, kComponentFloat), 7u);
}

TEST(DecodeComponents, TightlyPackedBytesAsFloatsAndIntegers) {
  const std::vector<std::uint8_t> ub = {0, 51, 255};
  EXPECT_EQ(decode_components(ub, kComponentUnsignedByte, true), (std::vector<float>{0.0f, 0.2f, 1.0f}));
  EXPECT_EQ(decode_components(ub, kComponentUnsignedByte, false), (std::vector<float>{0, 51, 255}));
  EXPECT_EQ(decode_uint_components(ub, kComponentUnsignedByte), (std::vector<std::uint32_t>{0, 51, 255}));
  const Bytes shorts = to_bytes(std::vector<std::uint16_t>{7, 65535});
  EXPECT_EQ(decode_uint_components(shorts, kComponentUnsignedShort), (std::vector<std::uint32_t>{7, 65535}));
  EXPECT_TRUE(decode_components(ub, 0, false).empty()) << "an unknown type decodes to nothing";
}

TEST(AccessorReference, AcceptsAnIndexOfAnAllowedTypeAndRefusesEveryOther) {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}}};
  const int vec3 = add_float_accessor(doc, std::vector<float>{1, 2, 3}, "VEC3", false);
  doc.json["accessors"].push_back(Json{{"componentType", kComponentFloat}, {"count", 1}});
  auto ok = accessor_reference(doc, Json(vec3), {"VEC3"}, "NORMAL", "/at");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(*ok, vec3);
  EXPECT_TRUE(accessor_reference(doc, Json(vec3), {"VEC2", "VEC3"}, "X", "/at"));
  EXPECT_TRUE(fails_with(accessor_reference(doc, Json("0"), {"VEC3"}, "NORMAL", "/at"), ErrorCode::kBadInput, "/at",
                         "NORMAL must be an accessor index"));
  EXPECT_TRUE(fails_with(accessor_reference(doc, Json(-1), {"VEC3"}, "NORMAL", "/at"), ErrorCode::kBadInput, "/at",
                         "names accessor -1, but the file has 2 accessors"));
  EXPECT_TRUE(fails_with(accessor_reference(doc, Json(2), {"VEC3"}, "NORMAL", "/at"), ErrorCode::kBadInput, "/at",
                         "names accessor 2, but the file has 2 accessors"));
  EXPECT_TRUE(fails_with(accessor_reference(doc, Json(vec3), {"SCALAR", "VEC4"}, "W", "/at"), ErrorCode::kBadInput,
                         "/at", "W must be a SCALAR or VEC4 accessor, not 'VEC3' (/accessors/0)"));
  EXPECT_TRUE(fails_with(accessor_reference(doc, Json(1), {"VEC3"}, "W", "/at"), ErrorCode::kBadInput, "/at",
                         "not an accessor without a type"));
}

TEST(Accessor, AddAccessorWritesGltfKeyOrderAndOnlyWhatIsSet) {
  Document doc;
  NewAccessor a;
  a.buffer_view = 2;
  a.component_type = kComponentShort;
  a.normalized = true;
  a.count = 5;
  a.type = "VEC4";
  a.min = {-1, -2, -3, -4};
  a.max = {1, 2, 3, 4};
  EXPECT_EQ(add_accessor(doc, a), 0);
  EXPECT_EQ(doc.json["accessors"][0].dump(),
            R"({"bufferView":2,"componentType":5122,"normalized":true,"count":5,"type":"VEC4",)"
            R"("max":[1.0,2.0,3.0,4.0],"min":[-1.0,-2.0,-3.0,-4.0]})");
  NewAccessor plain;
  plain.count = 3;
  EXPECT_EQ(add_accessor(doc, plain), 1);
  EXPECT_EQ(doc.json["accessors"][1].dump(), R"({"componentType":5126,"count":3,"type":"SCALAR"})")
      << "no bufferView, normalized, min or max when unset";
}

TEST(Accessor, AFloatAccessorOverStoredBytesMatchesOneMadeFromTheValues) {
  const std::vector<float> values = {1, -2, 3, 4, 5, -6};
  Document from_values;
  const int a = add_float_accessor(from_values, values, "VEC3", true);
  Document stored;
  const int buffer = add_buffer(stored, 64);
  const BufferRange range =
      append_to_buffer(stored, buffer, std::span(reinterpret_cast<const std::uint8_t*>(values.data()), 24));
  std::vector<float> lo, hi;
  component_bounds(values, 3, lo, hi);
  const int b = add_float_accessor(stored, range, "VEC3", lo, hi);
  EXPECT_EQ(stored.json["accessors"][b], from_values.json["accessors"][a]);
  EXPECT_EQ(*read_accessor_floats(stored, b), values);
}

TEST(Accessor, ComponentBoundsArePerComponentAndEmptyForNoValues) {
  std::vector<float> lo{9}, hi{9};
  component_bounds(std::vector<float>{1, 5, -3, 2, 0, 7}, 2, lo, hi);
  EXPECT_EQ(lo, (std::vector<float>{-3, 2}));
  EXPECT_EQ(hi, (std::vector<float>{1, 7}));
  component_bounds(std::vector<float>{}, 2, lo, hi);
  EXPECT_TRUE(lo.empty());
  EXPECT_TRUE(hi.empty());
}

TEST(Accessor, EncodedUnsignedComponentsDecodeToTheSameValues) {
  const std::vector<std::uint32_t> values = {0, 1, 255, 7};
  for (const int type : {kComponentUnsignedByte, kComponentUnsignedShort, kComponentUnsignedInt}) {
    const Bytes bytes = encode_uint_components(values, type);
    EXPECT_EQ(bytes.size(), values.size() * component_size(type));
    EXPECT_EQ(decode_uint_components(bytes, type), values) << type;
  }
  EXPECT_EQ(encode_uint_components(std::vector<std::uint32_t>{0x0201}, kComponentUnsignedShort), (Bytes{1, 2}))
      << "little-endian";
}

TEST(Accessor, WithComponentTypeNamesEachTypeAndFlagsAnUnknownOne) {
  auto name = [](int ct) {
    return with_component_type(ct, [](auto tag) -> std::string {
      using T = decltype(tag);
      if constexpr (std::is_same_v<T, UnknownComponent>)
        return "unknown";
      else
        return std::string(std::is_floating_point_v<T> ? "f"
                           : std::is_signed_v<T>       ? "i"
                                                       : "u") +
               std::to_string(sizeof(T) * 8);
    });
  };
  EXPECT_EQ(name(kComponentByte), "i8");
  EXPECT_EQ(name(kComponentUnsignedByte), "u8");
  EXPECT_EQ(name(kComponentShort), "i16");
  EXPECT_EQ(name(kComponentUnsignedShort), "u16");
  EXPECT_EQ(name(kComponentUnsignedInt), "u32");
  EXPECT_EQ(name(kComponentFloat), "f32");
  EXPECT_EQ(name(5124), "unknown") << "INT is no glTF component type";
}

TEST(Accessor, NormalizedIntegersStoreTheOneQuantisation) {
  Document doc;
  const std::vector<float> values = {-1.0f, -0.5f, 0.25f, 1.0f};
  const int s = add_normalized_accessor(doc, values, "VEC4", Quantization::kSigned16);
  const int u =
      add_normalized_accessor(doc, std::vector<float>{0.0f, 0.3f, 0.7f, 1.0f}, "VEC4", Quantization::kUnsigned16);
  const std::vector<float> read = *read_accessor_floats(doc, s);
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_EQ(read[i], quantize_value(values[i], Quantization::kSigned16)) << i;
  const std::vector<float> read_u = *read_accessor_floats(doc, u);
  EXPECT_EQ(read_u[1], quantize_value(0.3f, Quantization::kUnsigned16));
  EXPECT_EQ(read_u[3], 1.0f);
  EXPECT_EQ(doc.json["accessors"][s]["componentType"], kComponentShort);
  EXPECT_EQ(doc.json["accessors"][u]["componentType"], kComponentUnsignedShort);
  // Bytes: one per component, an odd count (the next view starts 4-byte aligned all the same).
  const std::vector<float> weights = {0.0f, 1.0f, 0.3f, 0.5f, 1.0f};
  const int b = add_normalized_accessor(doc, weights, "SCALAR", Quantization::kUnsigned8);
  const Json& byte_accessor = doc.json["accessors"][b];
  EXPECT_EQ(byte_accessor["componentType"], kComponentUnsignedByte);
  EXPECT_TRUE(byte_accessor["normalized"].get<bool>());
  EXPECT_EQ(byte_accessor["count"], 5);
  EXPECT_EQ(doc.json["bufferViews"][byte_accessor["bufferView"].get<int>()]["byteLength"], 5);
  EXPECT_EQ(buffer_view_bytes(doc, byte_accessor["bufferView"].get<int>())[2], 77);
  const std::vector<float> read_b = *read_accessor_floats(doc, b);
  for (std::size_t i = 0; i < weights.size(); ++i)
    EXPECT_EQ(read_b[i], quantize_value(weights[i], Quantization::kUnsigned8)) << i;
  const int after = add_normalized_accessor(doc, values, "VEC4", Quantization::kSigned16);
  EXPECT_EQ(doc.json["bufferViews"][doc.json["accessors"][after]["bufferView"].get<int>()]["byteOffset"].get<int>() % 4,
            0);
}

}  // namespace
}  // namespace anim
