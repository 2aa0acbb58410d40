// gltf/object_refs: every node, material, texture and image reference visited (extensions and
// KHR_animation_pointer pointers too), removal with renumbering, refusals, and the extension verdicts.
#include <gtest/gtest.h>

#include "libanim/gltf/object_refs.h"
#include "support/gltf_builder.h"

namespace anim::test {
namespace {

std::vector<long long> refs(Json& json, ObjectKind kind) {
  std::vector<long long> seen;
  for_each_object_ref(json, kind, [&](Json& ref) { seen.push_back(ref.get<long long>()); });
  return seen;
}

TEST(ObjectRefs, TextureInfosInMaterialExtensionsAreVisitedAndRenumbered) {
  Json json = {{"materials",
                {{{"normalTexture", {{"index", 2}}},
                  {"extensions", {{"KHR_materials_clearcoat", {{"clearcoatTexture", {{"index", 1}}}}}}}}}},
               {"textures", {{{"source", 0}}, {{"source", 0}}, {{"source", 0}}}}};
  EXPECT_EQ(refs(json, ObjectKind::kTexture), (std::vector<long long>{2, 1}));
  // A removal that would leave a reference dangling is refused and changes nothing.
  const Json before = json;
  EXPECT_TRUE(fails_with(remove_objects(json, ObjectKind::kTexture, {false, true, false}), ErrorCode::kInternal, "",
                         "would leave a reference"));
  EXPECT_TRUE(
      fails_with(remove_objects(json, ObjectKind::kTexture, {true}), ErrorCode::kInternal, "", "1 flags for 3"));
  EXPECT_EQ(json, before);
  auto removed = remove_objects(json, ObjectKind::kTexture, {true, false, false});
  ASSERT_TRUE(removed);
  EXPECT_EQ(*removed, 1u);
  EXPECT_EQ(json["materials"][0]["normalTexture"]["index"], 1);
  EXPECT_EQ(json["materials"][0]["extensions"]["KHR_materials_clearcoat"]["clearcoatTexture"]["index"], 0);
}

TEST(ObjectRefs, NodeReferencesIncludePointersWhichAreRewritten) {
  Json json = {{"scenes", {{{"nodes", {0}}}}},
               {"nodes", {{{"children", {2}}}, Json::object(), Json::object(), Json::object()}},
               {"skins", {{{"joints", {2}}, {"skeleton", 2}}}},
               {"animations",
                {{{"channels",
                   {{{"sampler", 0}, {"target", {{"node", 3}, {"path", "rotation"}}}},
                    {{"sampler", 0},
                     {"target",
                      {{"path", "pointer"},
                       {"extensions", {{"KHR_animation_pointer", {{"pointer", "/nodes/3/translation"}}}}}}}},
                    {{"sampler", 0},
                     {"target",
                      {{"path", "pointer"},
                       {"extensions", {{"KHR_animation_pointer", {{"pointer", "/materials/3/alphaCutoff"}}}}}}}}}}}}}};
  EXPECT_EQ(refs(json, ObjectKind::kNode), (std::vector<long long>{0, 2, 2, 2, 3, 3}));
  auto removed = remove_objects(json, ObjectKind::kNode, {false, true, false, false});
  ASSERT_TRUE(removed);
  EXPECT_EQ(json["nodes"][0]["children"], Json({1}));
  EXPECT_EQ(json["skins"][0]["skeleton"], 1);
  EXPECT_EQ(json["animations"][0]["channels"][0]["target"]["node"], 2);
  const Json& channels = json["animations"][0]["channels"];
  EXPECT_EQ(channels[1]["target"]["extensions"]["KHR_animation_pointer"]["pointer"], "/nodes/2/translation");
  EXPECT_EQ(channels[2]["target"]["extensions"]["KHR_animation_pointer"]["pointer"], "/materials/3/alphaCutoff");
}

TEST(ObjectRefs, ImageSourcesOfTextureExtensionsAndVariantMaterials) {
  Json json = {{"textures", {{{"source", 0}, {"extensions", {{"EXT_texture_webp", {{"source", 2}}}}}}}},
               {"meshes",
                {{{"primitives",
                   {{{"attributes", {{"POSITION", 0}}},
                     {"material", 0},
                     {"extensions", {{"KHR_materials_variants", {{"mappings", {{{"material", 1}}}}}}}}}}}}}}};
  EXPECT_EQ(refs(json, ObjectKind::kImage), (std::vector<long long>{0, 2}));
  EXPECT_EQ(refs(json, ObjectKind::kMaterial), (std::vector<long long>{0, 1}));
  EXPECT_EQ(referenced_objects(json, ObjectKind::kImage), (std::vector<bool>{}));  // no "images" array here
}

TEST(ObjectRefs, ExtensionVerdicts) {
  const auto used = [](std::vector<std::string> names) { return Json{{"extensionsUsed", names}}; };
  EXPECT_EQ(unvisited_reference_extension(used({"KHR_materials_variants", "KHR_texture_transform"}), ObjectKind::kNode),
            "");
  EXPECT_EQ(unvisited_reference_extension(used({"KHR_lights_punctual", "EXT_made_up"}), ObjectKind::kMesh),
            "EXT_made_up");
  EXPECT_EQ(unvisited_reference_extension(used({"MSFT_lod"}), ObjectKind::kMaterial), "MSFT_lod");
  EXPECT_EQ(unvisited_reference_extension(used({"MSFT_lod"}), ObjectKind::kImage), "");
  EXPECT_EQ(unvisited_reference_extension(used({"EXT_lights_image_based"}), ObjectKind::kImage),
            "EXT_lights_image_based");
  EXPECT_EQ(unvisited_reference_extension(used({"KHR_interactivity"}), ObjectKind::kAnimation), "KHR_interactivity");
  EXPECT_EQ(unvisited_reference_extension(Json::object(), ObjectKind::kNode), "");
}

TEST(ObjectRefs, CamerasScenesAccessorsAndBufferViewsAreKindsToo) {
  Json json = {{"scene", 1},
               {"scenes", {Json::object(), Json::object()}},
               {"nodes", {{{"camera", 1}}, {{"camera", 0}}}},
               {"cameras", {Json::object(), Json::object()}},
               {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 2}}}, {"indices", 0}}}}}}},
               {"accessors", {{{"bufferView", 1}}, Json::object(), {{"bufferView", 1}}}},
               {"bufferViews", {Json::object(), Json::object()}}};
  EXPECT_EQ(refs(json, ObjectKind::kCamera), (std::vector<long long>{1, 0}));
  EXPECT_EQ(refs(json, ObjectKind::kScene), (std::vector<long long>{1}));
  EXPECT_EQ(refs(json, ObjectKind::kAccessor), (std::vector<long long>{2, 0}));
  EXPECT_EQ(refs(json, ObjectKind::kBufferView), (std::vector<long long>{1, 1}));
  EXPECT_EQ(referenced_objects(json, ObjectKind::kAccessor), (std::vector<bool>{true, false, true}));
  // One removal for every kind: accessors, then bufferViews, renumbered.
  ASSERT_TRUE(remove_objects(json, ObjectKind::kAccessor, {false, true, false}));
  EXPECT_EQ(json["meshes"][0]["primitives"][0]["attributes"]["POSITION"], 1);
  ASSERT_TRUE(remove_objects(json, ObjectKind::kBufferView, {true, false}));
  EXPECT_EQ(json["accessors"], Json::parse(R"([{"bufferView":0},{"bufferView":0}])"));
  ASSERT_TRUE(remove_objects(json, ObjectKind::kScene, {true, false}));
  EXPECT_EQ(json["scene"], 0);
  EXPECT_TRUE(fails_with(remove_objects(json, ObjectKind::kCamera, {true, false}), ErrorCode::kInternal, "",
                         "removing cameras would leave a reference"));
  EXPECT_TRUE(fails_with(remove_objects(json, ObjectKind::kAccessor, {true, false}), ErrorCode::kInternal, "",
                         "removing accessors would leave a reference"));
}

}  // namespace
}  // namespace anim::test
