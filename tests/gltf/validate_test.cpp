// Tests for the load-time validation (validate_structure.cpp and validate_data.cpp through parse_document): one per
// rejection branch, each checking the code, the JSON pointer and a fragment of the message.
#include "libanim/gltf/validate.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/uri.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::fails_with;
using test::GltfBuilder;
using test::no_files;
using test::text_bytes;
using test::to_bytes;

constexpr int kFloat = 5126;
constexpr int kUByte = 5121;
constexpr int kUShort = 5123;

// A valid document touching every object validation looks at: nodes Root(0) > Arm(1), and Body(2)
// with mesh 0 (POSITION 2, JOINTS_0 3, WEIGHTS_0 4, indices 5, one morph target 6) and skin 0
// (joints 0 and 1, inverse bind matrices 7); animation 0 turns Arm (sampler 0: input 0, output 1) and
// drives Body's morph weight (sampler 1: input 0, output 8).
GltfBuilder full_document() {
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0, 2}}}});
  b.json["nodes"] =
      Json::array({Json{{"name", "Root"}, {"children", {1}}}, Json{{"name", "Arm"}, {"rotation", {0, 0, 0, 1}}},
                   Json{{"name", "Body"}, {"mesh", 0}, {"skin", 0}, {"weights", {0.5}}}});
  b.add_floats({0.0f, 1.0f}, "SCALAR", 1, true);                  // 0
  b.add_floats({0, 0, 0, 1, 0, 0.7071f, 0, 0.7071f}, "VEC4", 4);  // 1
  b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);     // 2
  const std::vector<std::uint8_t> joints{0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0};
  b.add_accessor(b.add_view(joints), kUByte, "VEC4", 3);                // 3
  b.add_floats({1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0}, "VEC4", 4);  // 4
  const std::vector<std::uint16_t> indices{0, 1, 2};
  b.add_accessor(b.add_view(to_bytes(indices)), kUShort, "SCALAR", 3);  // 5
  b.add_floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);                 // 6
  std::vector<float> ibm(32, 0.0f);
  for (int m = 0; m < 2; ++m)
    for (int d = 0; d < 4; ++d) ibm[m * 16 + d * 5] = 1.0f;
  b.add_floats(ibm, "MAT4", 16);            // 7
  b.add_floats({0.0f, 1.0f}, "SCALAR", 1);  // 8
  b.json["meshes"] = Json::array(
      {Json{{"primitives", Json::array({Json{{"attributes", {{"POSITION", 2}, {"JOINTS_0", 3}, {"WEIGHTS_0", 4}}},
                                             {"indices", 5},
                                             {"targets", Json::array({Json{{"POSITION", 6}}})}}})},
            {"weights", {0.0}}}});
  b.json["skins"] = Json::array({Json{{"joints", {0, 1}}, {"inverseBindMatrices", 7}}});
  b.json["animations"] = Json::array(
      {Json{{"name", "Turn"},
            {"channels", Json::array({Json{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}},
                                      Json{{"sampler", 1}, {"target", {{"node", 2}, {"path", "weights"}}}}})},
            {"samplers", Json::array({Json{{"input", 0}, {"output", 1}}, Json{{"input", 0}, {"output", 8}}})}}});
  return b;
}

Json full_json() {
  const GltfBuilder b = full_document();
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

Result<Document> parse_json(const Json& json) { return parse_document(text_bytes(json.dump()), no_files()); }

#define EXPECT_REJECTS(json, code, pointer, fragment) \
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::code, pointer, fragment))

TEST(Validate, AcceptsTheFullDocument) {
  auto doc = parse_json(full_json());
  ASSERT_TRUE(doc) << doc.error().pointer << ": " << doc.error().message;
}

// ---- top level ----

TEST(Validate, RejectsACollectionItemThatIsNotAnObject) {
  Json j = full_json();
  j["nodes"][1] = 7;
  EXPECT_REJECTS(j, kBadInput, "/nodes/1", "must be an object, not a number");
}

TEST(Validate, RejectsANameThatIsNotAString) {
  Json j = full_json();
  j["animations"][0]["name"] = 5;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/name", "'name' must be a string, not a number");
  j = full_json();
  j["meshes"][0]["name"] = Json::array();
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/name", "'name' must be a string");
}

TEST(Validate, RejectsExtensionsThatAreNotAnObject) {
  Json j = full_json();
  j["nodes"][0]["extensions"] = "x";
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/extensions", "'extensions' must be an object");
}

TEST(Validate, RejectsAnExtensionListThatIsNotStrings) {
  Json j = full_json();
  j["extensionsUsed"] = Json::array({1});
  EXPECT_REJECTS(j, kBadInput, "/extensionsUsed/0", "an extension name must be a string");
  j = full_json();
  j["extensionsUsed"] = "KHR_x";
  EXPECT_REJECTS(j, kBadInput, "/extensionsUsed", "must be an array");
}

TEST(Validate, RejectsARequiredExtensionThatIsNotUsed) {
  Json j = full_json();
  j["extensionsRequired"] = Json::array({"KHR_texture_transform"});
  EXPECT_REJECTS(j, kBadInput, "/extensionsRequired/0", "not in extensionsUsed");
}

TEST(Validate, RejectsASceneIndexOutOfRange) {
  Json j = full_json();
  j["scene"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/scene", "'scene' 1 is out of range (1 scenes)");
}

TEST(Validate, RejectsSceneNodesThatAreMissingRepeatedOrNotRoots) {
  Json j = full_json();
  j["scenes"][0]["nodes"] = {0, 9};
  EXPECT_REJECTS(j, kBadInput, "/scenes/0/nodes/1", "node 9 is out of range (3 nodes)");
  j["scenes"][0]["nodes"] = {0, 0};
  EXPECT_REJECTS(j, kBadInput, "/scenes/0/nodes/1", "node 0 is listed twice");
  j["scenes"][0]["nodes"] = {1};
  EXPECT_REJECTS(j, kBadInput, "/scenes/0/nodes/0", "node 1 is a child of node 0, not a root");
  j["scenes"][0]["nodes"] = "all";
  EXPECT_REJECTS(j, kBadInput, "/scenes/0/nodes", "'nodes' must be an array, not a string");
}

// ---- nodes ----

TEST(Validate, RejectsNodeReferencesOutOfRange) {
  for (const char* key : {"mesh", "skin", "camera"}) {
    Json j = full_json();
    j["nodes"][2][key] = 4;
    EXPECT_REJECTS(j, kBadInput, std::string("/nodes/2/") + key, "is out of range");
  }
  Json j = full_json();
  j["nodes"][2]["mesh"] = -1;
  EXPECT_REJECTS(j, kBadInput, "/nodes/2/mesh", "'mesh' must be a non-negative integer");
}

TEST(Validate, RejectsASkinWithoutAMesh) {
  Json j = full_json();
  j["nodes"][0]["skin"] = 0;
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/skin", "a node with a 'skin' needs a 'mesh'");
}

TEST(Validate, RejectsTransformsOfTheWrongShape) {
  Json j = full_json();
  j["nodes"][0]["translation"] = {1, 2};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/translation", "'translation' must hold 3 numbers, not 2");
  j = full_json();
  j["nodes"][0]["rotation"] = {0, 0, "x", 1};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/rotation/2", "must be a number, not a string");
  j = full_json();
  j["nodes"][0]["scale"] = {1, 1e300, 1};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/scale/1", "within float range");
  j = full_json();
  j["nodes"][0]["matrix"] = Json::array();
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/matrix", "'matrix' must hold 16 numbers, not 0");
}

TEST(Validate, RejectsARotationThatIsNotAUnitQuaternion) {
  Json j = full_json();
  j["nodes"][1]["rotation"] = {0, 0, 7, 1};
  EXPECT_REJECTS(j, kBadInput, "/nodes/1/rotation/2", "a rotation component must be in [-1, 1], not 7");
  j["nodes"][1]["rotation"] = {0, 0, 0.5, 0.5};
  EXPECT_REJECTS(j, kBadInput, "/nodes/1/rotation", "rotation must be a unit quaternion (length 0.7071");
}

TEST(Validate, RejectsAMatrixTogetherWithTrs) {
  Json j = full_json();
  j["nodes"][1]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_REJECTS(j, kBadInput, "/nodes/1/matrix", "not both");
}

TEST(Validate, RejectsNodeWeightsThatAreNotNumbersOrDoNotMatchTheTargets) {
  Json j = full_json();
  j["nodes"][2]["weights"] = {"x"};
  EXPECT_REJECTS(j, kBadInput, "/nodes/2/weights/0", "must be a number, not a string");
  j = full_json();
  j["nodes"][2]["weights"] = {0.5, 0.5};
  EXPECT_REJECTS(j, kBadInput, "/nodes/2/weights", "holds 2 values, but the node's mesh has 1 morph targets");
  j = full_json();
  j["nodes"][0]["weights"] = {0.5};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/weights", "mesh has 0 morph targets");
}

TEST(Validate, RejectsChildrenOutOfRangeOrTwice) {
  Json j = full_json();
  j["nodes"][0]["children"] = {1, 5};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/children/1", "node 5 is out of range (3 nodes)");
  j["nodes"][0]["children"] = {1, 1};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/children/1", "node 1 is listed twice");
  j["nodes"][0]["children"] = {0};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/children/0", "a node cannot be its own child");
  j["nodes"][0]["children"] = {"1"};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/children/0", "must be a node index, not a string");
}

TEST(Validate, RejectsANodeWithTwoParents) {
  Json j = full_json();
  j["scenes"][0]["nodes"] = {0};
  j["nodes"][2]["children"] = {1};
  j["nodes"][0]["children"] = {1, 2};
  EXPECT_REJECTS(j, kBadInput, "/nodes/2/children/0", "node 1 has two parents (nodes 0 and 2)");
}

TEST(Validate, RejectsACycle) {
  Json j = full_json();
  j["scenes"][0]["nodes"] = {2};
  j["nodes"][1]["children"] = {0};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0", "the node hierarchy has a cycle through node 0");
}

TEST(Validate, NodeParentsOfALongChainInLinearTime) {
  // 100 000 nodes each the child of the one before: the quadratic walk this replaces took minutes.
  constexpr std::size_t kNodes = 100000;
  Json json = {{"nodes", Json::array()}};
  for (std::size_t i = 0; i < kNodes; ++i)
    json["nodes"].push_back(i + 1 < kNodes ? Json{{"children", {i + 1}}} : Json::object());
  auto parents = node_parents(json);
  ASSERT_TRUE(parents) << parents.error().message;
  EXPECT_EQ((*parents)[0], -1);
  EXPECT_EQ((*parents)[kNodes - 1], static_cast<int>(kNodes - 2));
  json["nodes"][kNodes - 1]["children"] = {0};
  EXPECT_TRUE(fails_with(node_parents(json), ErrorCode::kBadInput, "/nodes/0", "cycle through node 0"));
}

TEST(Validate, InstancingAttributesNameAccessors) {
  Json j = full_json();
  j["nodes"][0]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", 40}}}}}};
  EXPECT_REJECTS(j, kBadInput, "/nodes/0/extensions/EXT_mesh_gpu_instancing/attributes/TRANSLATION",
                 "TRANSLATION names accessor 40, but the file has 9");
}

// ---- meshes ----

TEST(Validate, RejectsAMeshWithoutPrimitives) {
  Json j = full_json();
  j["meshes"][0]["primitives"] = Json::array();
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives", "'primitives' must not be empty");
  j["meshes"][0].erase("primitives");
  EXPECT_REJECTS(j, kBadInput, "/meshes/0", "missing required property 'primitives'");
}

TEST(Validate, RejectsAPrimitiveWithoutAttributesObject) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["attributes"] = Json::array();
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes", "'attributes' must be an object, not an array");
  j["meshes"][0]["primitives"][0] = 3;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0", "a primitive must be an object");
}

TEST(Validate, RejectsAnAttributeNamingAMissingAccessor) {
  // Today's dangling index would name whatever accessor an edit appends next.
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 99;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/POSITION",
                 "POSITION names accessor 99, but the file has 9");
  j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = "2";
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/POSITION", "must be an accessor index, not a string");
}

TEST(Validate, EscapesAttributeNamesInThePointer) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["attributes"]["_A/B~C"] = 99;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/_A~1B~0C", "names accessor 99");
}

TEST(Validate, RejectsAttributesOfTheWrongFormat) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 4;  // VEC4 FLOAT
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/JOINTS_0", "JOINTS_0 cannot be VEC4 FLOAT");
  j = full_json();
  j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 4;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/POSITION", "POSITION cannot be VEC4 FLOAT");
}

TEST(Validate, AcceptsQuantizedPositionsWithKhrMeshQuantization) {
  Json j = full_json();
  j["accessors"][2]["componentType"] = kUShort;
  j["accessors"][2]["count"] = 1;  // 6 bytes of the 36 are enough for the check that matters here
  j["accessors"][3]["count"] = 1;
  j["accessors"][4]["count"] = 1;
  j["accessors"][6]["count"] = 1;
  j["accessors"][2]["min"] = {0, 0, 0};  // the first 6 bytes (float zeros) read as UNSIGNED_SHORTs
  j["accessors"][2]["max"] = {0, 0, 0};
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/POSITION", "cannot be VEC3 UNSIGNED_SHORT");
  j["extensionsUsed"] = Json::array({"KHR_mesh_quantization"});
  auto doc = parse_json(j);
  EXPECT_TRUE(doc) << doc.error().pointer << ": " << doc.error().message;
}

TEST(Validate, RejectsAttributesOfUnequalCounts) {
  Json j = full_json();
  j["accessors"][4]["count"] = 2;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/attributes/WEIGHTS_0",
                 "WEIGHTS_0 has 2 elements, the other attributes 3");
}

TEST(Validate, RejectsPositionsWithoutBounds) {
  Json j = full_json();
  j["accessors"][2].erase("min");
  EXPECT_REJECTS(j, kBadInput, "/accessors/2", "a POSITION accessor needs 'min' and 'max'");
}

TEST(Validate, RejectsIndicesOfTheWrongFormatOrRange) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["indices"] = 0;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/indices",
                 "indices must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, not SCALAR FLOAT");
  j["meshes"][0]["primitives"][0]["indices"] = 9;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/indices", "'indices' 9 is out of range (9 accessors)");
}

TEST(Validate, RejectsAModeOutsideZeroToSix) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["mode"] = 7;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/mode", "'mode' must be 0 to 6, not 7");
  j["meshes"][0]["primitives"][0]["mode"] = "TRIANGLES";
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/mode", "must be a non-negative integer");
}

TEST(Validate, RejectsAMaterialOutOfRange) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["material"] = 0;
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/material", "'material' 0 is out of range (0 materials)");
}

TEST(Validate, RejectsMorphTargetsThatAreNotObjectsOfAccessors) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["targets"] = Json::array({1});
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/targets/0", "a morph target must be an object");
  j["meshes"][0]["primitives"][0]["targets"] = Json::array({Json{{"POSITION", 12}}});
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/targets/0/POSITION", "POSITION names accessor 12");
  j["meshes"][0]["primitives"][0]["targets"] = Json::array({Json{{"POSITION", 4}}});
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/targets/0/POSITION", "POSITION cannot be VEC4 FLOAT");
}

TEST(Validate, RejectsMeshWeightsThatDoNotMatchTheTargets) {
  Json j = full_json();
  j["meshes"][0]["weights"] = {0.0, 1.0};
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/weights", "'weights' holds 2 values for 1 morph targets");
  j["meshes"][0]["weights"] = {true};
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/weights/0", "must be a number, not a boolean");
}

TEST(Validate, RejectsPrimitivesWithUnequalTargetCounts) {
  Json j = full_json();
  Json second = j["meshes"][0]["primitives"][0];
  second.erase("targets");
  j["meshes"][0]["primitives"].push_back(second);
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/1", "the same number of morph targets (1, here 0)");
}

TEST(Validate, RejectsADracoExtensionWithoutItsParts) {
  Json j = full_json();
  j["meshes"][0]["primitives"][0]["extensions"] = {{"KHR_draco_mesh_compression", {{"bufferView", 0}}}};
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression",
                 "missing required property 'attributes'");
  j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"] = {{"POSITION", "0"}};
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/attributes/POSITION",
                 "a Draco attribute id must be a non-negative integer");
  j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {{"bufferView", 50},
                                                                                 {"attributes", Json::object()}};
  EXPECT_REJECTS(j, kBadInput, "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/bufferView",
                 "'bufferView' 50 is out of range");
}

// ---- skins ----

TEST(Validate, RejectsSkinJointsThatAreEmptyMissingOrRepeated) {
  Json j = full_json();
  j["skins"][0]["joints"] = Json::array();
  EXPECT_REJECTS(j, kBadInput, "/skins/0/joints", "'joints' must not be empty");
  j["skins"][0]["joints"] = {0, 3};
  EXPECT_REJECTS(j, kBadInput, "/skins/0/joints/1", "node 3 is out of range (3 nodes)");
  j["skins"][0]["joints"] = {1, 1};
  EXPECT_REJECTS(j, kBadInput, "/skins/0/joints/1", "node 1 is listed twice");
  j["skins"][0].erase("joints");
  EXPECT_REJECTS(j, kBadInput, "/skins/0", "missing required property 'joints'");
}

TEST(Validate, RejectsASkeletonOutOfRange) {
  Json j = full_json();
  j["skins"][0]["skeleton"] = 3;
  EXPECT_REJECTS(j, kBadInput, "/skins/0/skeleton", "'skeleton' 3 is out of range");
}

TEST(Validate, RejectsInverseBindMatricesMissingWrongOrTooFew) {
  Json j = full_json();
  j["skins"][0]["inverseBindMatrices"] = 9;
  EXPECT_REJECTS(j, kBadInput, "/skins/0/inverseBindMatrices", "'inverseBindMatrices' 9 is out of range (9 accessors)");
  j["skins"][0]["inverseBindMatrices"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/skins/0/inverseBindMatrices",
                 "inverse bind matrices must be MAT4 FLOAT, not VEC4 FLOAT");
  j["skins"][0]["inverseBindMatrices"] = 7;
  j["accessors"][7]["count"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/skins/0/inverseBindMatrices", "holds 1 inverse bind matrices for 2 joints");
}

// ---- animations ----

TEST(Validate, RejectsAnimationsWithoutChannelsOrSamplers) {
  Json j = full_json();
  j["animations"][0]["channels"] = Json::array();
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels", "'channels' must not be empty");
  j = full_json();
  j["animations"][0].erase("samplers");
  EXPECT_REJECTS(j, kBadInput, "/animations/0", "missing required property 'samplers'");
}

TEST(Validate, RejectsAChannelWithABadSamplerOrTarget) {
  Json j = full_json();
  j["animations"][0]["channels"][0]["sampler"] = 2;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/sampler",
                 "'sampler' 2 is out of range (2 samplers in this animation)");
  j = full_json();
  j["animations"][0]["channels"][0]["target"]["node"] = 3;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/target/node", "'node' 3 is out of range (3 nodes)");
  j = full_json();
  j["animations"][0]["channels"][0]["target"]["path"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/target/path", "'path' must be a string, not a number");
  j = full_json();
  j["animations"][0]["channels"][0].erase("target");
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0", "missing required property 'target'");
  j = full_json();
  j["animations"][0]["channels"][0] = "x";
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0", "a channel must be an object");
}

TEST(Validate, RefusesAChannelPathNoOneDefinesAsUnsupported) {
  Json j = full_json();
  j["animations"][0]["channels"][0]["target"]["path"] = "rotatimn";  // found by fuzz-op-copy
  EXPECT_REJECTS(j, kUnsupported, "/animations/0/channels/0/target/path",
                 "channel path 'rotatimn' is not translation, rotation, scale, weights or pointer");
}

TEST(Validate, RejectsTwoChannelsOnOneTarget) {
  Json j = full_json();
  j["animations"][0]["channels"].push_back(j["animations"][0]["channels"][0]);
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/2/target", "a second channel targets node 1 rotation");
}

TEST(Validate, RejectsAPointerTargetWithoutItsPointer) {
  Json j = full_json();
  j["animations"][0]["channels"][0]["target"] = {{"path", "pointer"}};
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/target", "needs the KHR_animation_pointer object");
  j["animations"][0]["channels"][0]["target"]["extensions"] = {{"KHR_animation_pointer", {{"pointer", 3}}}};
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer",
                 "'pointer' must be a string, not a number");
  j["animations"][0]["channels"][0]["target"]["extensions"]["KHR_animation_pointer"]["pointer"] = "nodes/1";
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer",
                 "starting with '/'");
  j["animations"][0]["channels"][0]["target"]["extensions"]["KHR_animation_pointer"]["pointer"] = "/nodes/1/rotation";
  auto doc = parse_json(j);
  EXPECT_TRUE(doc) << doc.error().pointer << ": " << doc.error().message;
  // Checked on any target that carries it, whatever the path.
  j = full_json();
  j["animations"][0]["channels"][0]["target"]["extensions"] = {{"KHR_animation_pointer", {{"pointer", 3}}}};
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer",
                 "'pointer' must be a string");
}

TEST(Validate, RejectsAnInterpolationThatIsNotOneOfThree) {
  Json j = full_json();
  j["animations"][0]["samplers"][0]["interpolation"] = 7;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/interpolation",
                 "'interpolation' must be a string, not a number");
  j["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH";
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/interpolation", "LINEAR, STEP or CUBICSPLINE, not 'SMOOTH'");
}

TEST(Validate, RejectsSamplerAccessorsMissingOrOutOfRange) {
  Json j = full_json();
  j["animations"][0]["samplers"][0]["input"] = 9;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/input", "'input' 9 is out of range (9 accessors)");
  j = full_json();
  j["animations"][0]["samplers"][0].erase("output");
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0", "missing required property 'output'");
  j = full_json();
  j["animations"][0]["samplers"][0] = 0;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0", "a sampler must be an object");
}

TEST(Validate, RejectsASamplerInputThatIsNotScalarFloatWithBounds) {
  Json j = full_json();
  j["animations"][0]["samplers"][0]["input"] = 2;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/input",
                 "a sampler input must be SCALAR FLOAT, not VEC3 FLOAT");
  j = full_json();
  j["accessors"][0].erase("max");
  EXPECT_REJECTS(j, kBadInput, "/accessors/0", "a sampler input accessor needs 'min' and 'max'");
}

TEST(Validate, RejectsAnOutputWhoseTypeDoesNotFitThePath) {
  Json j = full_json();
  j["animations"][0]["channels"][0]["target"]["path"] = "translation";
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/output",
                 "the output of a translation sampler cannot be VEC4 FLOAT");
  j = full_json();
  j["animations"][0]["samplers"][0]["output"] = 2;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/output", "rotation sampler cannot be VEC3 FLOAT");
}

TEST(Validate, RejectsAnOutputWhoseCountDoesNotFitTheKeys) {
  Json j = full_json();
  j["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/0/output",
                 "has 2 elements, 2 keys of rotation (CUBICSPLINE) need 6");
  j = full_json();
  j["accessors"][8]["count"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/samplers/1/output", "has 1 elements, 2 keys of weights need 2");
}

TEST(Validate, RejectsAWeightsChannelOnANodeWithoutMorphTargets) {
  Json j = full_json();
  j["animations"][0]["channels"][1]["target"]["node"] = 0;
  EXPECT_REJECTS(j, kBadInput, "/animations/0/channels/1/target", "node 0, which has no morph targets");
}

// Key times 0, 1 (accessor 0) written over with `times`; min/max as given.
Json with_times(const std::vector<float>& times, float lo, float hi) {
  GltfBuilder b = full_document();
  std::memcpy(b.bin.data(), times.data(), 8);
  Json j = b.with_buffer(make_data_uri("application/octet-stream", b.bin));
  j["accessors"][0]["min"] = {lo};
  j["accessors"][0]["max"] = {hi};
  return j;
}

TEST(Validate, RejectsKeyTimesThatAreNotIncreasingFiniteAndNonNegative) {
  EXPECT_REJECTS(with_times({1, 1}, 1, 1), kBadInput, "/accessors/0",
                 "animation input key 1: time 1 s is not greater than the previous 1 s");
  EXPECT_REJECTS(with_times({-1, 1}, -1, 1), kBadInput, "/accessors/0", "animation input key 0: time -1 s is negative");
  EXPECT_REJECTS(with_times({0, std::numeric_limits<float>::infinity()}, 0, 1), kBadInput, "/accessors/0",
                 "animation input key 1: time inf s is not finite");
}

TEST(Validate, RejectsBoundsThatDoNotMatchTheData) {
  Json j = full_json();
  j["accessors"][2]["max"] = {1, 1, 1};  // the positions' z is 0 throughout
  EXPECT_REJECTS(j, kBadInput, "/accessors/2/max/2", "declared max 1 is not the data's max 0");
}

// Integer accessors with bounds: packed VEC2 shorts (read in place) and a MAT2 of unsigned bytes,
// whose 2-byte columns are padded to 4 (read by the general reader).
Json with_integer_bounds(const Json& short_max, const Json& mat_max) {
  GltfBuilder b;
  const Bytes shorts = {0x05, 0x00, 0xFE, 0xFF, 0x07, 0x00, 0x03, 0x00};  // (5, -2), (7, 3)
  const int a = b.add_accessor(b.add_view(shorts), kComponentShort, "VEC2", 2);
  b.json["accessors"][a]["min"] = {5, -2};
  b.json["accessors"][a]["max"] = short_max;
  const Bytes mat = {1, 2, 9, 9, 3, 4, 9, 9};  // columns (1, 2) and (3, 4); the 9s are padding
  const int m = b.add_accessor(b.add_view(mat), kComponentUnsignedByte, "MAT2", 1);
  b.json["accessors"][m]["min"] = {1, 2, 3, 4};
  b.json["accessors"][m]["max"] = mat_max;
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

TEST(Validate, ChecksTheBoundsOfIntegerAccessorsPackedOrPadded) {
  auto ok = parse_json(with_integer_bounds({7, 3}, {1, 2, 3, 4}));
  ASSERT_TRUE(ok) << ok.error().pointer << ": " << ok.error().message;
  EXPECT_REJECTS(with_integer_bounds({7, 4}, {1, 2, 3, 4}), kBadInput, "/accessors/0/max/1",
                 "declared max 4 is not the data's max 3.0");
  // The padding bytes (9) are not data: a bound that counts them is refused.
  EXPECT_REJECTS(with_integer_bounds({7, 3}, {1, 9, 3, 4}), kBadInput, "/accessors/1/max/1",
                 "declared max 9 is not the data's max 2.0");
}

TEST(Validate, RejectsKeyTimeBoundsThatDoNotMatchTheKeys) {
  EXPECT_REJECTS(with_times({0, 1}, 0, 2), kBadInput, "/accessors/0/max/0",
                 "declared max 2.0 is not the data's max 1.0");
}

// ---- accessors ----

TEST(Validate, RejectsNormalizedThatIsNotABoolOrOnFloats) {
  Json j = full_json();
  j["accessors"][1]["normalized"] = "yes";
  EXPECT_REJECTS(j, kBadInput, "/accessors/1/normalized", "'normalized' must be true or false, not a string");
  j["accessors"][1]["normalized"] = true;
  EXPECT_REJECTS(j, kBadInput, "/accessors/1/normalized", "not FLOAT");
}

TEST(Validate, RejectsAComponentTypeThatIsNotAnInteger) {
  Json j = full_json();
  j["accessors"][1]["componentType"] = "FLOAT";
  EXPECT_REJECTS(j, kBadInput, "/accessors/1/componentType", "'componentType' must be an integer, not a string");
}

TEST(Validate, RejectsBoundsOfTheWrongLength) {
  Json j = full_json();
  j["accessors"][2]["min"] = {0, 0};
  EXPECT_REJECTS(j, kBadInput, "/accessors/2/min", "'min' must hold 3 numbers, not 2");
  j["accessors"][2]["min"] = {0, 0, "0"};
  EXPECT_REJECTS(j, kBadInput, "/accessors/2/min/2", "must be a number, not a string");
}

TEST(Validate, RejectsAMisalignedByteOffset) {
  GltfBuilder b;
  const int view = b.add_view(Bytes(16, 0));
  b.add_accessor(view, kFloat, "SCALAR", 2, 2);
  EXPECT_REJECTS(b.with_buffer(make_data_uri("application/octet-stream", b.bin)), kBadInput, "/accessors/0/byteOffset",
                 "byteOffset 2 (at 2 in the buffer) is not a multiple of the component size 4");
}

TEST(Validate, RejectsAByteOffsetWithoutABufferView) {
  GltfBuilder b;
  b.add_accessor(-1, kFloat, "SCALAR", 2, 4);
  EXPECT_REJECTS(b.json, kBadInput, "/accessors/0/byteOffset", "'byteOffset' without a 'bufferView'");
}

TEST(Validate, RejectsAStrideShorterThanTheElement) {
  GltfBuilder b;
  const int view = b.add_view(Bytes(64, 0), 4);
  b.add_accessor(view, kFloat, "VEC3", 2);
  EXPECT_REJECTS(b.with_buffer(make_data_uri("application/octet-stream", b.bin)), kBadInput, "/accessors/0",
                 "byteStride 4 is less than the element size 12");
}

TEST(Validate, RejectsABufferViewTargetThatIsNotAnArrayBuffer) {
  Json j = full_json();
  j["bufferViews"][0]["target"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/bufferViews/0/target", "'target' must be 34962 (ARRAY_BUFFER) or 34963");
}

TEST(Validate, RejectsABufferViewPastItsBuffersDeclaredLength) {
  // The buffer holds more bytes than byteLength says: the view must fit the declared length.
  Json j = full_json();
  const std::size_t length = j["buffers"][0]["byteLength"].get<std::size_t>();
  j["buffers"][0]["byteLength"] = length - 4;
  EXPECT_REJECTS(j, kBadInput, "/bufferViews/8", "lies outside its buffer of " + std::to_string(length - 4) + " bytes");
}

// An accessor of 4 floats with a sparse part substituting `indices` (UNSIGNED_BYTE) with 9, 8, ...
Json sparse_json(const std::vector<std::uint8_t>& indices, std::size_t count = 4) {
  GltfBuilder b;
  const int base = b.add_view(to_bytes(std::vector<float>(count, 1.0f)));
  const int iview = b.add_view(Bytes(indices.begin(), indices.end()));
  std::vector<float> values;
  for (std::size_t k = 0; k < indices.size(); ++k) values.push_back(9.0f - static_cast<float>(k));
  const int vview = b.add_view(to_bytes(values));
  b.add_accessor(base, kFloat, "SCALAR", count);
  b.json["accessors"][0]["sparse"] = {{"count", indices.size()},
                                      {"indices", {{"bufferView", iview}, {"componentType", kUByte}}},
                                      {"values", {{"bufferView", vview}}}};
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

TEST(Validate, AppliesIncreasingSparseIndices) {
  auto doc = parse_json(sparse_json({1, 3}));
  ASSERT_TRUE(doc) << doc.error().message;
  auto values = read_accessor_floats(*doc, 0);
  ASSERT_TRUE(values);
  EXPECT_EQ(*values, (std::vector<float>{1, 9, 1, 8}));
}

TEST(Validate, RejectsSparseIndicesThatDoNotIncrease) {
  EXPECT_REJECTS(sparse_json({3, 1}), kBadInput, "/accessors/0/sparse/indices",
                 "sparse indices must be strictly increasing: index 1 is 1 after 3");
  EXPECT_REJECTS(sparse_json({1, 1}), kBadInput, "/accessors/0/sparse/indices", "index 1 is 1 after 1");
}

TEST(Validate, RejectsASparseIndexPastTheCount) {
  EXPECT_REJECTS(sparse_json({1, 4}), kBadInput, "/accessors/0/sparse/indices",
                 "sparse index 1 is 4, past the accessor's count 4");
}

TEST(Validate, ChecksSparseIndicesBeforeAnyBoundIsRead) {
  // With min/max declared, the bounds check reads the accessor, applying the sparse part: an index
  // past the count must be refused before that (it would be written past the array's end).
  Json j = sparse_json({1, 200});
  j["accessors"][0]["min"] = {1};
  j["accessors"][0]["max"] = {9};
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/indices", "sparse index 1 is 200, past the accessor's count 4");
}

TEST(Validate, RejectsFloatDataThatIsNotFinite) {
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity()}) {
    GltfBuilder b;
    const int view = b.add_view(to_bytes(std::vector<float>{0.5f, 1.0f, bad, 2.0f}));
    b.add_accessor(view, kFloat, "VEC2", 2);  // no min/max: only the finiteness check reads it
    EXPECT_REJECTS(b.with_buffer(make_data_uri("application/octet-stream", b.bin)), kBadInput, "/accessors/0",
                   std::string("element 1 component 0 is ") + (std::isnan(bad) ? "NaN" : "infinite") +
                       ": accessor data must be finite");
  }
  // Through a sparse substitution too.
  GltfBuilder b;
  const int base = b.add_view(to_bytes(std::vector<float>(4, 1.0f)));
  const int iview = b.add_view(Bytes{2, 0, 0, 0});
  const int vview = b.add_view(to_bytes(std::vector<float>{std::numeric_limits<float>::quiet_NaN()}));
  b.add_accessor(base, kFloat, "SCALAR", 4);
  b.json["accessors"][0]["sparse"] = {{"count", 1},
                                      {"indices", {{"bufferView", iview}, {"componentType", kUByte}}},
                                      {"values", {{"bufferView", vview}}}};
  EXPECT_REJECTS(b.with_buffer(make_data_uri("application/octet-stream", b.bin)), kBadInput, "/accessors/0",
                 "element 2 component 0 is NaN");
}

TEST(Validate, RejectsASparseCountOutOfRange) {
  Json j = sparse_json({1, 3});
  j["accessors"][0]["sparse"]["count"] = 0;
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/count", "sparse count 0 must be in [1, 4]");
  j["accessors"][0]["sparse"]["count"] = 5;
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/count", "sparse count 5 must be in [1, 4]");
}

TEST(Validate, RejectsSparseIndicesOfASignedOrFloatType) {
  Json j = sparse_json({1, 3});
  j["accessors"][0]["sparse"]["indices"]["componentType"] = 5120;
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/indices/componentType", "5121, 5123 or 5125");
  j["accessors"][0]["sparse"]["indices"].erase("componentType");
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/indices/componentType", "5121, 5123 or 5125");
}

TEST(Validate, RejectsSparseDataOutsideItsBufferView) {
  Json j = sparse_json({1, 3});
  j["accessors"][0]["sparse"]["values"]["byteOffset"] = 4;
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/values",
                 "sparse values need 2 x 4 bytes from byteOffset 4, but bufferView 2 has 8");
  j = sparse_json({1, 3});
  j["accessors"][0]["sparse"]["indices"]["byteOffset"] = 1;
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/indices", "sparse indices need 2 x 1 bytes from byteOffset 1");
}

TEST(Validate, RejectsASparseBufferViewWithAStride) {
  Json j = sparse_json({1, 3});
  j["bufferViews"][2]["byteStride"] = 4;
  EXPECT_REJECTS(j, kBadInput, "/accessors/0/sparse/values/bufferView", "must not have a byteStride");
}

// ---- images, textures, materials ----

TEST(Validate, RejectsImagesWithoutASourceOrWithBoth) {
  Json j = full_json();
  j["images"] = Json::array({Json::object()});
  EXPECT_REJECTS(j, kBadInput, "/images/0", "an image needs a 'uri' or a 'bufferView'");
  j["images"][0] = {{"bufferView", 0}};
  EXPECT_REJECTS(j, kBadInput, "/images/0", "needs a 'mimeType'");
  j["images"][0]["mimeType"] = 5;
  EXPECT_REJECTS(j, kBadInput, "/images/0/mimeType", "'mimeType' must be a string");
  j["images"][0] = {{"bufferView", 0}, {"mimeType", "image/png"}, {"uri", "a.png"}};
  EXPECT_REJECTS(j, kBadInput, "/images/0", "not both");
}

TEST(Validate, RejectsTextureAndMaterialReferencesOutOfRange) {
  Json j = full_json();
  j["textures"] = Json::array({Json{{"source", 0}}});
  EXPECT_REJECTS(j, kBadInput, "/textures/0/source", "'source' 0 is out of range (0 images)");
  j = full_json();
  j["materials"] = Json::array({Json{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 2}}}}}}});
  EXPECT_REJECTS(j, kBadInput, "/materials/0/pbrMetallicRoughness/baseColorTexture/index", "'index' 2 is out of range");
  j["materials"][0] = {{"normalTexture", Json::object()}};
  EXPECT_REJECTS(j, kBadInput, "/materials/0/normalTexture", "missing required property 'index'");
}

// ---- limits ----

TEST(Validate, RefusesJsonNestedDeeperThanTheLimit) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_TRUE(fails_with(parse_document(text_bytes(deep), no_files()), ErrorCode::kBadInput, "",
                         "JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects (at byte " +
                             std::to_string(kMaxJsonDepth) + ")"));
  const std::string inside = R"({"asset":{"version":"2.0"},"extras":)" + deep + "}";
  EXPECT_TRUE(fails_with(parse_json_text(text_bytes(inside)), ErrorCode::kBadInput, "", "JSON nests deeper than"));
}

TEST(Validate, CountsOnlyBracketsOutsideStrings) {
  const std::string brackets(1000, '[');
  const std::string text = R"({"asset":{"version":"2.0"},"extras":{"a":")" + brackets + R"(\"]"}})";
  auto json = parse_json_text(text_bytes(text));
  ASSERT_TRUE(json) << json.error().message;
  std::string nested;
  for (std::size_t i = 0; i < kMaxJsonDepth; ++i) nested += '[';
  for (std::size_t i = 0; i < kMaxJsonDepth; ++i) nested += ']';
  EXPECT_TRUE(parse_json_text(text_bytes(nested)));
  EXPECT_FALSE(parse_json_text(text_bytes("[" + nested + "]")));
}

TEST(Validate, RefusesImplicitAccessorsOverTheDecodedBudgetInTotal) {
  // Each accessor alone is under the budget; together they are not (the 1.5 kB file that allocated 2.6 GB).
  GltfBuilder b;
  const std::size_t each = kMaxDecodedBytes / 16 / 3;  // VEC4 floats: 16 bytes an element, a third of the budget
  for (int i = 0; i < 4; ++i) b.add_accessor(-1, kFloat, "VEC4", each);
  EXPECT_REJECTS(b.json, kUnsupported, "/accessors/3/count", "accessors without a bufferView would decode to");
  b.json["accessors"].erase(3);
  auto doc = parse_json(b.json);
  EXPECT_TRUE(doc) << doc.error().message;
}

TEST(Validate, ImplicitAccessorBytesCountsFloatsOfEveryComponent) {
  GltfBuilder b;
  b.add_accessor(-1, kUByte, "VEC4", 10);
  b.add_accessor(-1, kFloat, "MAT4", 2);
  auto bytes = implicit_accessor_bytes(b.json, kMaxDecodedBytes);
  ASSERT_TRUE(bytes);
  EXPECT_EQ(*bytes, 10u * 4 * 4 + 2u * 16 * 4);
  EXPECT_TRUE(fails_with(implicit_accessor_bytes(b.json, 200), ErrorCode::kUnsupported, "/accessors/1/count",
                         "more than the limit of 200"));
}

TEST(Validate, ExternalFilesCountAgainstTheDecodedBudget) {
  // Implicit accessors take all but 16 bytes of the budget; the external .bin (48 bytes) then passes it.
  GltfBuilder b = test::animated_node();
  b.add_accessor(-1, kFloat, "VEC4", kMaxDecodedBytes / 16 - 1);
  const Json json = b.with_buffer(std::string("anim.bin"));
  EXPECT_TRUE(fails_with(parse_document(text_bytes(json.dump()), test::memory_files({{"anim.bin", b.bin}})),
                         ErrorCode::kUnsupported, "/buffers/0/uri", "(kMaxDecodedBytes): 48 more here, 16 left"));
  b.json["accessors"][2]["count"] = kMaxDecodedBytes / 16 - 4;
  const Json fits = b.with_buffer(std::string("anim.bin"));
  EXPECT_TRUE(parse_document(text_bytes(fits.dump()), test::memory_files({{"anim.bin", b.bin}})));
}

TEST(Validate, ReadNodeTreeUsesTheSameHierarchyChecks) {
  auto doc = parse_json(full_json());
  ASSERT_TRUE(doc);
  doc->json["nodes"][1]["children"] = {0};
  EXPECT_TRUE(fails_with(read_node_tree(*doc), ErrorCode::kBadInput, "/nodes/0", "cycle"));
}

}  // namespace
}  // namespace anim
