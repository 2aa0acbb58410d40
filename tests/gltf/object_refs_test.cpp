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

}  // namespace
}  // namespace anim::test
