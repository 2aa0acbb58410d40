// Tests for libanim/gltf/primitive_write: plain and Draco baked primitives and morph-target deltas.
#include "libanim/gltf/primitive_write.h"

#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/accessor.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::fails_with;

// A triangle with TEXCOORD_0, influences, indices and a morph target, read as a skinned primitive.
struct Triangle {
  Document doc;
  Json original;
  SkinnedPrimitive data;
  VertexAttributes moved;
};

Triangle triangle() {
  Triangle t;
  t.doc.json = Json{{"asset", {{"version", "2.0"}}}};
  const int position = add_float_accessor(t.doc, std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", true);
  const int uv = add_float_accessor(t.doc, std::vector<float>{0, 0, 1, 0, 0, 1}, "VEC2", false);
  const int weights = add_float_accessor(t.doc, std::vector<float>(12, 0.25f), "VEC4", false);
  const std::vector<std::uint8_t> index_bytes = {0, 1, 2, 0};
  const int view = add_buffer_view(t.doc, index_bytes);
  t.doc.json["accessors"].push_back(
      Json{{"bufferView", view}, {"componentType", kComponentUnsignedByte}, {"count", 3}, {"type", "SCALAR"}});
  const int indices = static_cast<int>(t.doc.json["accessors"].size() - 1);
  t.original =
      Json{{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv}, {"WEIGHTS_0", weights}, {"JOINTS_0", weights}}},
           {"indices", indices},
           {"material", 3},
           {"targets", Json::array({Json{{"POSITION", position}}})}};
  t.data.vertex_count = 3;
  t.data.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  t.moved.positions = {0, 0, 1, 1, 0, 1, 0, 1, 1};
  return t;
}

TEST(WritePlainPrimitive, ReplacesTheMovedAttributesAndDropsInfluencesAndTargets) {
  Triangle t = triangle();
  const std::size_t accessors = t.doc.json["accessors"].size();
  const Json prim = write_plain_primitive(t.doc, t.original, t.data, t.moved);
  EXPECT_FALSE(prim["attributes"].contains("JOINTS_0"));
  EXPECT_FALSE(prim["attributes"].contains("WEIGHTS_0"));
  EXPECT_FALSE(prim.contains("targets"));
  EXPECT_EQ(prim["attributes"]["TEXCOORD_0"], t.original["attributes"]["TEXCOORD_0"]);
  EXPECT_EQ(prim["material"], 3);
  EXPECT_EQ(prim["attributes"]["POSITION"], accessors) << "a new accessor";
  EXPECT_EQ(*read_accessor_floats(t.doc, prim["attributes"]["POSITION"].get<int>()), t.moved.positions);
  EXPECT_EQ(t.doc.json["accessors"][accessors]["max"], Json::array({1.0f, 1.0f, 1.0f}));
}

TEST(WritePlainPrimitive, AMorphOnlyPrimitiveKeepsItsOtherAttributes) {
  Triangle t = triangle();
  t.data.skinned = false;
  const Json prim = write_plain_primitive(t.doc, t.original, t.data, t.moved);
  EXPECT_TRUE(prim["attributes"].contains("WEIGHTS_0")) << "not read as influences, so not removed";
}

TEST(WriteMorphTarget, HoldsTheDifferenceOfTwoPoses) {
  Triangle t = triangle();
  VertexAttributes base{{0, 0, 0, 0, 0, 0, 0, 0, 0}, {}, {}};
  const Json target = write_morph_target(t.doc, t.moved, base, 3);
  EXPECT_FALSE(target.contains("NORMAL"));
  EXPECT_EQ(*read_accessor_floats(t.doc, target["POSITION"].get<int>()), t.moved.positions);
}

TEST(WriteDracoPrimitive, DecodesToTheMovedPositionsAndListsTheExtension) {
  Triangle t = triangle();
  auto prim = write_draco_primitive(t.doc, t.original, t.data, t.moved, DracoEncodeOptions{.position_bits = 0}, "/p");
  ASSERT_TRUE(prim) << prim.error().message;
  EXPECT_TRUE((*prim)["extensions"].contains(kDracoExtension));
  EXPECT_TRUE((*prim)["attributes"].contains("TEXCOORD_0"));
  EXPECT_FALSE((*prim)["attributes"].contains("WEIGHTS_0"));
  EXPECT_FALSE(prim->contains("targets"));
  const Json& position = t.doc.json["accessors"][(*prim)["attributes"]["POSITION"].get<std::size_t>()];
  EXPECT_EQ(position["count"], 3);
  EXPECT_EQ(position["min"], Json::array({0.0f, 0.0f, 1.0f}));
  EXPECT_FALSE(position.contains("bufferView")) << "the data is in the Draco buffer";
}

TEST(WriteDracoPrimitive, RefusesAnIndexPastTheVerticesAndAnAttributeOfAnotherCount) {
  Triangle t = triangle();
  t.doc.buffers[0][t.doc.buffers[0].size() - 2] = 9;  // the third index
  EXPECT_TRUE(fails_with(write_draco_primitive(t.doc, t.original, t.data, t.moved, {}, "/p"), ErrorCode::kBadInput,
                         "/p/indices", "index 9 names no vertex (POSITION has 3)"));
  Triangle u = triangle();
  u.doc.json["accessors"][1]["count"] = 2;
  EXPECT_TRUE(fails_with(write_draco_primitive(u.doc, u.original, u.data, u.moved, {}, "/p"), ErrorCode::kBadInput,
                         "/p/attributes/TEXCOORD_0", "TEXCOORD_0 holds 2 elements, POSITION 3"));
  Triangle v = triangle();
  EXPECT_TRUE(fails_with(write_draco_primitive(v.doc, v.original, v.data, v.moved, {.speed = 11}, "/p"),
                         ErrorCode::kUsage, "/p", "speed is 11"));
}

TEST(WriteStoredMorphTarget, WritesWhatWriteMorphTargetWritesForTheSameValues) {
  const VertexAttributes base{{0, 0, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 1}, {1, 0, 0, 1, 1, 0, 0, -1}};
  const VertexAttributes now{{1, 2, 3, -1, 0, 2}, {0, 1, 0, 0, 0, 1}, {0, 1, 0, 1, 1, 0, 0, 1}};
  Document direct;
  const Json expected = write_morph_target(direct, now, base, 2);
  Document stored;
  const int buffer = add_buffer(stored, 0);
  std::array<StoredAttribute, 3> attributes;
  const std::vector<float>* to[] = {&now.positions, &now.normals, &now.tangents};
  const std::vector<float>* from[] = {&base.positions, &base.normals, &base.tangents};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::vector<float> d = xyz_delta(*to[a], *from[a], a == 2 ? 4 : 3, 2);
    attributes[a].range =
        append_to_buffer(stored, buffer, std::span(reinterpret_cast<const std::uint8_t*>(d.data()), d.size() * 4));
    if (a == 0) component_bounds(d, 3, attributes[a].min, attributes[a].max);
  }
  const Json target = write_stored_morph_target(stored, {&attributes[0], &attributes[1], &attributes[2]});
  EXPECT_EQ(target, expected);
  for (const char* semantic : {"POSITION", "NORMAL", "TANGENT"}) {
    const int i = target[semantic].get<int>();
    EXPECT_EQ(stored.json["accessors"][i], direct.json["accessors"][i]) << semantic;
    EXPECT_EQ(*read_accessor_floats(stored, i), *read_accessor_floats(direct, i)) << semantic;
  }
  EXPECT_EQ(*read_accessor_floats(stored, target["TANGENT"].get<int>()), (std::vector<float>{-1, 1, 0, 0, 0, 0}))
      << "tangent xyz only: the second vertex's w flips, and w is no morphable quantity";
  const Json positions_only = write_stored_morph_target(stored, {&attributes[0], nullptr, nullptr});
  EXPECT_EQ(positions_only.size(), 1u);
}

}  // namespace
}  // namespace anim
