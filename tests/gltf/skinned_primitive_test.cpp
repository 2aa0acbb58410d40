// Tests for libanim/gltf/skinned_primitive: reading a skinned or morph-only primitive and a skin,
// and every rejection branch with the message that only it produces.
#include "libanim/gltf/skinned_primitive.h"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/accessor.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::fails_with;

int add_joints(Document& doc, const std::vector<std::uint8_t>& joints) {
  const int view = add_buffer_view(doc, joints);
  doc.json["accessors"].push_back(Json{
      {"bufferView", view}, {"componentType", kComponentUnsignedByte}, {"count", joints.size() / 4}, {"type", "VEC4"}});
  return static_cast<int>(doc.json["accessors"].size() - 1);
}

// Two vertices, one influence set, one morph target, a skin of two joints: the baseline every
// rejection below breaks in one place.
Document skinned_doc() {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}}, {"nodes", Json::array({Json::object(), Json::object()})}};
  const int position = add_float_accessor(doc, std::vector<float>{0, 0, 0, 1, 0, 0}, "VEC3", true);
  const int normal = add_float_accessor(doc, std::vector<float>{0, 1, 0, 0, 1, 0}, "VEC3", false);
  const int weights = add_float_accessor(doc, std::vector<float>{1, 0, 0, 0, 0.5f, 0.5f, 0, 0}, "VEC4", false);
  const int joints = add_joints(doc, {0, 0, 0, 0, 1, 0, 0, 0});
  const int target = add_float_accessor(doc, std::vector<float>{0, 1, 0, 0, 2, 0}, "VEC3", true);
  const int ibm = add_float_accessor(doc, std::vector<float>(32, 1.0f), "MAT4", false);
  doc.json["meshes"] = Json::array({Json{
      {"primitives",
       Json::array({Json{
           {"attributes", {{"POSITION", position}, {"NORMAL", normal}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}},
           {"targets", Json::array({Json{{"POSITION", target}}})}}})}}});
  doc.json["skins"] = Json::array({Json{{"joints", {0, 1}}, {"inverseBindMatrices", ibm}}});
  return doc;
}

Json& primitive(Document& doc) { return doc.json["meshes"][0]["primitives"][0]; }

TEST(ReadSkinnedPrimitive, ReadsAttributesInfluencesAndTargets) {
  const Document doc = skinned_doc();
  auto read = read_skinned_primitive(doc, 0, 0, PrimitiveUse::kSkinned);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->vertex_count, 2u);
  EXPECT_EQ(read->positions, (std::vector<float>{0, 0, 0, 1, 0, 0}));
  EXPECT_EQ(read->normals.size(), 6u);
  EXPECT_TRUE(read->tangents.empty());
  EXPECT_EQ(read->per_vertex, 4);
  EXPECT_EQ(read->joints, (std::vector<std::uint32_t>{0, 0, 0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(read->weights, (std::vector<float>{1, 0, 0, 0, 0.5f, 0.5f, 0, 0}));
  ASSERT_EQ(read->target_positions.size(), 1u);
  ASSERT_EQ(read->target_normals.size(), 1u) << "a target without NORMAL reads as zeros when the base has normals";
  EXPECT_EQ(read->target_normals[0], std::vector<float>(6, 0.0f));
  EXPECT_TRUE(read->target_tangents.empty());
  EXPECT_EQ(target_array_count(*read), 2u);
  EXPECT_FALSE(read->draco);
}

TEST(ReadSkinnedPrimitive, AMorphOnlyReadNeedsNoInfluences) {
  Document doc = skinned_doc();
  primitive(doc)["attributes"].erase("JOINTS_0");
  primitive(doc)["attributes"].erase("WEIGHTS_0");
  EXPECT_TRUE(fails_with(read_skinned_primitive(doc, 0, 0, PrimitiveUse::kSkinned), ErrorCode::kBadInput,
                         "/meshes/0/primitives/0/attributes", "needs JOINTS_0 and WEIGHTS_0"));
  auto read = read_skinned_primitive(doc, 0, 0, PrimitiveUse::kMorphOnly);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_FALSE(read->skinned);
  EXPECT_EQ(read->weights, std::vector<float>(8, 0.0f)) << "no influences read: zeros";
}

TEST(ReadSkinnedPrimitive, EightInfluencesInterleaveBothSets) {
  Document doc = skinned_doc();
  primitive(doc)["attributes"]["JOINTS_1"] = add_joints(doc, {1, 1, 1, 1, 0, 0, 0, 0});
  primitive(doc)["attributes"]["WEIGHTS_1"] = add_float_accessor(doc, std::vector<float>(8, 0.0f), "VEC4", false);
  auto read = read_skinned_primitive(doc, 0, 0, PrimitiveUse::kSkinned);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->per_vertex, 8);
  EXPECT_EQ(read->joints, (std::vector<std::uint32_t>{0, 0, 0, 0, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(ReadSkinnedPrimitive, RejectsEachMalformedPrimitiveNamingWhere) {
  const std::string at = "/meshes/0/primitives/0";
  struct Case {
    void (*edit)(Document&);
    ErrorCode code;
    std::string pointer;
    std::string message;
  };
  const Case cases[] = {
      {[](Document& d) { primitive(d).erase("attributes"); }, ErrorCode::kBadInput, at, "missing 'attributes'"},
      {[](Document& d) { primitive(d)["attributes"].erase("POSITION"); }, ErrorCode::kBadInput, at + "/attributes",
       "a skinned primitive needs POSITION"},
      {[](Document& d) { primitive(d)["attributes"]["JOINTS_1"] = 3; }, ErrorCode::kBadInput, at + "/attributes",
       "JOINTS_1 and WEIGHTS_1 must come together"},
      {[](Document& d) {
         primitive(d)["attributes"]["JOINTS_1"] = 3;
         primitive(d)["attributes"]["WEIGHTS_1"] = 2;
         primitive(d)["attributes"]["JOINTS_2"] = 3;
       },
       ErrorCode::kUnsupported, at + "/attributes", "more than 8 influences"},
      {[](Document& d) { primitive(d)["attributes"]["NORMAL"] = 2; }, ErrorCode::kBadInput, at + "/attributes/NORMAL",
       "NORMAL must be a VEC3 accessor, not 'VEC4'"},
      {[](Document& d) { d.json["accessors"][1]["count"] = 1; }, ErrorCode::kBadInput, at + "/attributes/NORMAL",
       "NORMAL holds 1 elements of 3, POSITION 2"},
      {[](Document& d) { primitive(d)["attributes"]["JOINTS_0"] = 99; }, ErrorCode::kBadInput,
       at + "/attributes/JOINTS_0", "JOINTS_0 names accessor 99"},
      {[](Document& d) { d.json["accessors"][3]["count"] = 1; }, ErrorCode::kBadInput, at + "/attributes/JOINTS_0",
       "JOINTS_0 must hold 4 joints per vertex"},
      {[](Document& d) { primitive(d)["targets"] = 1; }, ErrorCode::kBadInput, at + "/targets",
       "'targets' must be an array"},
      {[](Document& d) { primitive(d)["targets"][0] = 1; }, ErrorCode::kBadInput, at + "/targets/0",
       "a morph target must be an object"},
      {[](Document& d) { primitive(d)["targets"][0]["POSITION"] = 2; }, ErrorCode::kBadInput,
       at + "/targets/0/POSITION", "POSITION must be a VEC3 accessor"},
  };
  for (const Case& c : cases) {
    Document doc = skinned_doc();
    c.edit(doc);
    EXPECT_TRUE(fails_with(read_skinned_primitive(doc, 0, 0, PrimitiveUse::kSkinned), c.code, c.pointer, c.message));
  }
}

TEST(ReadSkinnedPrimitive, ADracoPrimitiveWithTargetsIsUnsupported) {
  Document doc = skinned_doc();
  primitive(doc)["extensions"] = Json{{kDracoExtension, {{"bufferView", 0}, {"attributes", Json::object()}}}};
  EXPECT_TRUE(fails_with(read_skinned_primitive(doc, 0, 0, PrimitiveUse::kSkinned), ErrorCode::kUnsupported,
                         "/meshes/0/primitives/0", "Draco-compressed primitives with morph targets"));
}

TEST(ReadSkinBinding, ReadsJointsAndInverseBindMatrices) {
  const Document doc = skinned_doc();
  auto skin = read_skin_binding(doc, 0);
  ASSERT_TRUE(skin) << skin.error().message;
  EXPECT_EQ(skin->joints, (std::vector<int>{0, 1}));
  ASSERT_EQ(skin->inverse_binds.size(), 2u);
  EXPECT_EQ(skin->inverse_binds[1][3][3], 1.0f);
  EXPECT_EQ(skin->inverse_binds[1][0][1], 1.0f) << "read from the accessor, not the identity";
}

TEST(ReadSkinBinding, RejectsEachMalformedSkin) {
  struct Case {
    Json skin;
    std::string pointer;
    std::string message;
  };
  const Case cases[] = {
      {Json{{"joints", Json::array()}}, "/skins/0", "a skin needs a non-empty 'joints' array"},
      {Json{{"joints", {0, 7}}}, "/skins/0/joints/1", "joint is not a node of this file"},
      {Json{{"joints", {0, 1}}, {"inverseBindMatrices", 0}}, "/skins/0/inverseBindMatrices",
       "inverseBindMatrices must be a MAT4 accessor"},
  };
  for (const Case& c : cases) {
    Document doc = skinned_doc();
    doc.json["skins"][0] = c.skin;
    EXPECT_TRUE(fails_with(read_skin_binding(doc, 0), ErrorCode::kBadInput, c.pointer, c.message));
  }
  Document doc = skinned_doc();
  doc.json["skins"][0]["joints"] = {0, 1, 1};
  EXPECT_TRUE(fails_with(read_skin_binding(doc, 0), ErrorCode::kBadInput, "/skins/0/inverseBindMatrices",
                         "fewer inverse bind matrices than joints"));
}

TEST(ReadInfluences, ChecksJointsAgainstTheSkinAndNormalisesWeights) {
  SkinnedPrimitive d;
  d.vertex_count = 2;
  d.joints = {0, 1, 0, 0, 1, 0, 0, 0};
  d.weights = {1, 1, 0, 0, 0, 0, 0, 0};
  auto read = read_influences(d, 2, "/meshes/0/primitives/0", "/skins/0");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->influences.joints, (std::vector<std::uint16_t>{0, 1, 0, 0, 2, 0, 0, 0}))
      << "the zero-sum vertex gets the identity slot of a 2-joint palette";
  EXPECT_FLOAT_EQ(read->influences.weights[0], 0.5f) << "normalised";
  EXPECT_EQ(read->normalisation.zero_sum_vertices, 1u);
  EXPECT_EQ(read->normalisation.first_zero_sum_vertex, 1u);
}

TEST(ReadInfluences, RejectsAJointPastTheSkinNamingTheSetAndTheSkin) {
  SkinnedPrimitive d;
  d.vertex_count = 1;
  d.per_vertex = 8;
  d.joints = {0, 0, 0, 0, 0, 3, 0, 0};
  d.weights = {1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_TRUE(fails_with(read_influences(d, 2, "/meshes/1/primitives/0", "/skins/4 (of /nodes/2)"),
                         ErrorCode::kBadInput, "/meshes/1/primitives/0/attributes/JOINTS_1",
                         "vertex 0 names joint 3 but /skins/4 (of /nodes/2) has 2 joints"));
}

}  // namespace
}  // namespace anim
