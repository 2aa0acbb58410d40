// gltf/references: every accessor and bufferView reference is visited exactly once (so counting and
// renumbering cannot miss one), values that are not integers are not, and the extension verdicts.
#include "libanim/gltf/references.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace anim {
namespace {

// One of every place that names an accessor (values 0..9) or a bufferView (values 20..26).
Json every_reference() {
  return Json::parse(R"({
    "meshes": [{"primitives": [{
      "attributes": {"POSITION": 0, "NORMAL": 1},
      "indices": 2,
      "targets": [{"POSITION": 3}, {"NORMAL": 4}],
      "extensions": {"KHR_draco_mesh_compression": {"bufferView": 25, "attributes": {"POSITION": 0}}}
    }]}],
    "skins": [{"joints": [0], "inverseBindMatrices": 5}],
    "animations": [{"samplers": [{"input": 6, "output": 7}, {"input": 6, "output": 8}], "channels": []}],
    "nodes": [{"extensions": {"EXT_mesh_gpu_instancing": {"attributes": {"TRANSLATION": 9}}}}, {"mesh": 0}],
    "accessors": [
      {"bufferView": 20, "count": 1, "componentType": 5126, "type": "SCALAR"},
      {"count": 1, "componentType": 5126, "type": "SCALAR",
       "sparse": {"count": 1, "indices": {"bufferView": 21, "componentType": 5125}, "values": {"bufferView": 22}}}
    ],
    "images": [{"bufferView": 23, "mimeType": "image/png"}, {"uri": "a.png"}]
  })");
}

std::vector<int> accessor_refs(Json& json) {
  std::vector<int> refs;
  for_each_accessor_ref(json, [&](Json& ref) { refs.push_back(ref.get<int>()); });
  std::sort(refs.begin(), refs.end());
  return refs;
}

std::vector<int> buffer_view_refs(Json& json) {
  std::vector<int> refs;
  for_each_buffer_view_ref(json, [&](Json& ref) { refs.push_back(ref.get<int>()); });
  std::sort(refs.begin(), refs.end());
  return refs;
}

TEST(References, EveryAccessorReferenceIsVisitedOnce) {
  Json json = every_reference();
  // The sampler input 6 is named twice, so it is visited twice; the Draco extension's attribute ids
  // are Draco's own, not accessors, and the skin's joints are nodes.
  EXPECT_EQ(accessor_refs(json), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 6, 7, 8, 9}));
}

TEST(References, EveryBufferViewReferenceIsVisitedOnce) {
  Json json = every_reference();
  EXPECT_EQ(buffer_view_refs(json), (std::vector<int>{20, 21, 22, 23, 25}));
}

TEST(References, RenumberingThroughTheVisitorChangesTheDocument) {
  Json json = every_reference();
  for_each_accessor_ref(json, [](Json& ref) { ref = ref.get<int>() + 100; });
  for_each_buffer_view_ref(json, [](Json& ref) { ref = ref.get<int>() + 100; });
  EXPECT_EQ(json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"], 101);
  EXPECT_EQ(json["animations"][0]["samplers"][1]["output"], 108);
  EXPECT_EQ(json["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"], 109);
  EXPECT_EQ(json["accessors"][1]["sparse"]["values"]["bufferView"], 122);
  EXPECT_EQ(json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"], 125);
  // Not references: node and joint indices stay.
  EXPECT_EQ(json["skins"][0]["joints"][0], 0);
  EXPECT_EQ(json["nodes"][1]["mesh"], 0);
}

TEST(References, ValuesThatAreNotIntegersAndMissingCollectionsAreSkipped) {
  Json json = Json::parse(R"({
    "meshes": [{"primitives": [{"attributes": {"POSITION": "0", "NORMAL": 1.5}, "indices": null}]}, 7],
    "skins": "none",
    "accessors": [{"bufferView": -0.5}]
  })");
  EXPECT_TRUE(accessor_refs(json).empty());
  EXPECT_TRUE(buffer_view_refs(json).empty());
  Json empty = Json::object();
  EXPECT_TRUE(accessor_refs(empty).empty());
  EXPECT_TRUE(buffer_view_refs(empty).empty());
}

TEST(References, OnlyExtensionsWhoseReferencesAreKnownAllowRenumbering) {
  EXPECT_TRUE(references_fully_known(Json::object()));
  EXPECT_TRUE(references_fully_known(Json::parse(R"({"extensionsUsed": ["KHR_draco_mesh_compression",
                                                                         "KHR_texture_transform"]})")));
  EXPECT_FALSE(references_fully_known(Json::parse(R"({"extensionsUsed": ["VENDOR_private_buffers"]})")));
  EXPECT_FALSE(references_fully_known(Json::parse(R"({"extensionsUsed": [7]})")));
}

TEST(References, MeshoptCompressionIsTheUnsupportedExtension) {
  EXPECT_EQ(unsupported_extension(Json::object()), "");
  EXPECT_EQ(unsupported_extension(Json::parse(R"({"extensionsUsed": ["KHR_lights_punctual"]})")), "");
  EXPECT_EQ(
      unsupported_extension(Json::parse(R"({"extensionsUsed": ["KHR_lights_punctual", "EXT_meshopt_compression"]})")),
      "EXT_meshopt_compression");
  EXPECT_EQ(unsupported_extension(Json::parse(R"({"extensionsUsed": ["KHR_meshopt_compression"]})")),
            "KHR_meshopt_compression");
}

}  // namespace
}  // namespace anim
