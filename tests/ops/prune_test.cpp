// Document-level prune: animation selection and renames, skin removal with the joints' channels,
// removal of what nothing uses with every reference renumbered, and each rejection.
#include <gtest/gtest.h>

#include "libanim/ops/prune.h"
#include "support/gltf_builder.h"

namespace anim::test {
namespace {

// A small skinned rig:
//   scene 0: Body (0, mesh 0, skin 0), Root (1) -> Bone (2), Empty (4: nothing, referenced by nothing)
//   Orphan (3, mesh 1): in no scene. skin 0: joints Root, Bone.
//   mesh 0: POSITION, JOINTS_0, WEIGHTS_0, material 0 (texture 0 -> image 0, sampler 0)
//   mesh 1: POSITION, material 1 (texture 1 -> image 1, sampler 1)
//   animations: Walk (Root, Bone rotation), Run (Bone rotation), Wave (Body translation).
GltfBuilder rig() {
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0, 1, 4}}}});
  b.json["nodes"] =
      Json::array({Json{{"name", "Body"}, {"mesh", 0}, {"skin", 0}}, Json{{"name", "Root"}, {"children", {2}}},
                   Json{{"name", "Bone"}, {"translation", {0, 1, 0}}}, Json{{"name", "Orphan"}, {"mesh", 1}},
                   Json{{"name", "Empty"}, {"extras", {{"keep", "me"}}}}});
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const int p0 = b.add_floats(positions, "VEC3", 3, true);
  const int joints = b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>(12, 0))), 5123, "VEC4", 3);
  const int weights = b.add_floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
  const int p1 = b.add_floats(positions, "VEC3", 3, true);
  b.json["meshes"] = Json::array(
      {Json{{"primitives",
             {{{"attributes", {{"POSITION", p0}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}, {"material", 0}}}}},
       Json{{"primitives", {{{"attributes", {{"POSITION", p1}}}, {"material", 1}}}}}});
  b.json["materials"] = Json::array({Json{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                                     Json{{"name", "Unused"}, {"emissiveTexture", {{"index", 1}}}}});
  b.json["textures"] = Json::array({Json{{"source", 0}, {"sampler", 0}}, Json{{"source", 1}, {"sampler", 1}}});
  b.json["samplers"] = Json::array({Json{{"magFilter", 9729}}, Json{{"magFilter", 9728}}});
  const int image0 = b.add_view({0x89, 'P', 'N', 'G'});
  const int image1 = b.add_view({0x89, 'P', 'N', 'G', 1});
  b.json["images"] = Json::array({Json{{"bufferView", image0}, {"mimeType", "image/png"}},
                                  Json{{"bufferView", image1}, {"mimeType", "image/png"}}});
  std::vector<float> ibm;
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 16; ++k) ibm.push_back(k % 5 == 0 ? 1.0f : 0.0f);
  const int ibm_accessor = b.add_floats(ibm, "MAT4", 16);
  b.json["skins"] = Json::array({Json{{"joints", {1, 2}}, {"inverseBindMatrices", ibm_accessor}}});
  const int times = b.add_floats({0, 1}, "SCALAR", 1, true);
  const int turns = b.add_floats({0, 0, 0, 1, 0, 0.7071068f, 0, 0.7071068f}, "VEC4", 4);
  const int moves = b.add_floats({0, 0, 0, 1, 0, 0}, "VEC3", 3);
  auto channel = [](int sampler, int node, const char* path) {
    return Json{{"sampler", sampler}, {"target", {{"node", node}, {"path", path}}}};
  };
  auto sampler = [](int input, int output) { return Json{{"input", input}, {"output", output}}; };
  b.json["animations"] = Json::array(
      {Json{{"name", "Walk"},
            {"channels", {channel(0, 1, "rotation"), channel(1, 2, "rotation")}},
            {"samplers", {sampler(times, turns), sampler(times, turns)}}},
       Json{{"name", "Run"}, {"channels", {channel(0, 2, "rotation")}}, {"samplers", {sampler(times, turns)}}},
       Json{{"name", "Wave"},
            {"channels", {channel(0, 0, "translation")}},
            {"samplers", {sampler(times, moves)}},
            {"extras", {{"note", "kept"}}}}});
  return b;
}

std::vector<std::string> animation_names(const Document& doc) {
  std::vector<std::string> names;
  for (const Json& a : doc.json.value("animations", Json::array())) names.push_back(a.value("name", ""));
  return names;
}

std::vector<std::string> node_names(const Document& doc) {
  std::vector<std::string> names;
  for (const Json& n : doc.json.value("nodes", Json::array())) names.push_back(n.value("name", ""));
  return names;
}

using Names = std::vector<std::string>;

TEST(Prune, KeepThenDropAnimationsByGlobAndIndex) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions o;
  o.keep_anim = {"W*", "1"};  // Walk and Wave by glob, Run by index
  o.drop_anim = {"Wave"};
  auto report = prune(doc, o);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(animation_names(doc), (Names{"Walk", "Run"}));
  EXPECT_EQ(report->animations, 1u);
  EXPECT_EQ(report->changes, (Names{"removed animation 'Wave'"}));
  // Wave's sampler output (the translations) is used by nothing else: it goes, the rest is renumbered.
  EXPECT_EQ(report->accessors, 1u);
  EXPECT_EQ(doc.json["animations"][1]["samplers"][0]["output"], doc.json["animations"][0]["samplers"][0]["output"]);
  EXPECT_TRUE(doc.json.contains("skins"));  // nothing else changes
  EXPECT_EQ(doc.json["nodes"].size(), 5u);
}

TEST(Prune, AnIndexIsANameFirst) {
  GltfBuilder b = rig();
  b.json["animations"][2]["name"] = "0";
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  PruneOptions o;
  o.drop_anim = {"0"};  // the animation named "0" (index 2), not index 0
  ASSERT_TRUE(prune(doc, o));
  EXPECT_EQ(animation_names(doc), (Names{"Walk", "Run"}));
}

TEST(Prune, PatternsThatMatchNothingAreUsageErrorsAndChangeNothing) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  const Json before = doc.json;
  PruneOptions keep;
  keep.keep_anim = {"Walk", "Jump*"};
  EXPECT_TRUE(
      fails_with(prune(doc, keep), ErrorCode::kUsage, "/animations", "`keep_anim`: no animation matches 'Jump*'"));
  PruneOptions drop;
  drop.drop_anim = {"7"};
  EXPECT_TRUE(fails_with(prune(doc, drop), ErrorCode::kUsage, "/animations", "`drop_anim`: no animation matches '7'"));
  EXPECT_EQ(doc.json, before);
  drop.drop_anim = {"2"};
  EXPECT_TRUE(prune(doc, drop));
}

TEST(Prune, RenameAnimationsByNameOrIndex) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions o;
  o.rename_anim = {{"Walk", "Stroll"}, {"2", "Hello"}};
  auto report = prune(doc, o);
  ASSERT_TRUE(report);
  EXPECT_EQ(animation_names(doc), (Names{"Stroll", "Run", "Hello"}));
  EXPECT_EQ(report->changes, (Names{"renamed animation 'Walk' -> 'Stroll'", "renamed animation 'Wave' -> 'Hello'"}));
  EXPECT_EQ(doc.json["animations"][2]["extras"]["note"], "kept");
}

TEST(Prune, ChangesAreReportedInTheOrderTheyApplyNamingTheInputsAnimations) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions o;
  o.drop_anim = {"Walk"};
  o.rename_anim = {{"Run", "Walk"}};  // Walk's name is free once Walk is removed
  auto report = prune(doc, o);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(animation_names(doc), (Names{"Walk", "Wave"}));
  EXPECT_EQ(doc.json["animations"][0]["channels"].size(), 1u);  // Run's channel, under the new name
  EXPECT_EQ(report->changes, (Names{"removed animation 'Walk'", "renamed animation 'Run' -> 'Walk'"}));
}

TEST(Prune, APlainNameThatMatchesNothingSuggestsTheNearOne) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions keep;
  keep.keep_anim = {"walk"};
  EXPECT_TRUE(fails_with(prune(doc, keep), ErrorCode::kUsage, "/animations",
                         "`keep_anim`: no animation matches 'walk' (did you mean 'Walk'?): the file has 3 animations "
                         "(#0 'Walk', #1 'Run', #2 'Wave')"));
  PruneOptions glob;
  glob.drop_anim = {"wal*"};  // a glob is not guessed at
  auto r = prune(doc, glob);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.find("did you mean"), std::string::npos) << r.error().message;
  PruneOptions rename;
  rename.rename_anim = {{"Wave ", "Hello"}};
  EXPECT_TRUE(fails_with(prune(doc, rename), ErrorCode::kUsage, "/animations",
                         "`rename_anim`: no animation 'Wave ' (did you mean 'Wave'?)"));
}

TEST(Prune, RenameAnimationRejections) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  const Json before = doc.json;
  auto renaming = [](std::vector<NameChange> changes, std::vector<std::string> drop = {}) {
    PruneOptions o;
    o.rename_anim = std::move(changes);
    o.drop_anim = std::move(drop);
    return o;
  };
  EXPECT_TRUE(fails_with(prune(doc, renaming({{"Jump", "Hop"}})), ErrorCode::kUsage, "/animations",
                         "`rename_anim`: no animation 'Jump'"));
  EXPECT_TRUE(fails_with(prune(doc, renaming({{"Walk", "Run"}})), ErrorCode::kUsage, "/animations/1",
                         "cannot rename 'Walk' to 'Run': 'Run' is already named so"));
  EXPECT_TRUE(fails_with(prune(doc, renaming({{"Walk", ""}})), ErrorCode::kUsage, "/animations",
                         "the new name of 'Walk' is empty"));
  EXPECT_TRUE(fails_with(prune(doc, renaming({{"Walk", "A"}, {"0", "B"}})), ErrorCode::kUsage, "/animations",
                         "'Walk' is renamed twice"));
  EXPECT_TRUE(fails_with(prune(doc, renaming({{"Walk", "A"}}, {"Walk"})), ErrorCode::kUsage, "/animations",
                         "'Walk' is removed by `keep_anim` or `drop_anim`"));
  EXPECT_EQ(doc.json, before);
  // The name of an animation that goes is free; two renames may swap names.
  ASSERT_TRUE(prune(doc, renaming({{"Walk", "Run"}, {"Run", "Walk"}})));
  EXPECT_EQ(animation_names(doc), (Names{"Run", "Walk", "Wave"}));
  ASSERT_TRUE(prune(doc, renaming({{"Walk", "Wave"}}, {"Wave"})));
  EXPECT_EQ(animation_names(doc), (Names{"Run", "Wave"}));
}

TEST(Prune, RenameNodesKeepsEveryReference) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions o;
  o.rename_node = {{"Bone", "Shin"}, {"3", "Lost"}};
  auto report = prune(doc, o);
  ASSERT_TRUE(report);
  EXPECT_EQ(node_names(doc), (Names{"Body", "Root", "Shin", "Lost", "Empty"}));
  EXPECT_EQ(doc.json["skins"][0]["joints"], Json({1, 2}));
  EXPECT_EQ(doc.json["animations"][1]["channels"][0]["target"]["node"], 2);
  EXPECT_TRUE(report->warnings.empty());
  PruneOptions same;
  same.rename_node = {{"Shin", "Body"}};
  report = prune(doc, same);
  ASSERT_TRUE(report);
  ASSERT_EQ(report->warnings.size(), 1u);
  EXPECT_NE(report->warnings[0].message.find("renamed to 'Body', which 1 other node(s) also have"), std::string::npos);
  PruneOptions missing;
  missing.rename_node = {{"Tail", "T"}};
  EXPECT_TRUE(fails_with(prune(doc, missing), ErrorCode::kUsage, "/nodes", "`rename_node`: no node named 'Tail'"));
  missing.rename_node = {{"Body", ""}};
  EXPECT_TRUE(fails_with(prune(doc, missing), ErrorCode::kUsage, "/nodes", "the new name of 'Body' is empty"));
}

TEST(Prune, DropSkinsRemovesSkinsAttributesAndTheJointsChannels) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions o;
  o.drop_skins = true;
  auto report = prune(doc, o);
  ASSERT_TRUE(report);
  EXPECT_FALSE(doc.json.contains("skins"));
  EXPECT_FALSE(doc.json["nodes"][0].contains("skin"));
  EXPECT_EQ(doc.json["meshes"][0]["primitives"][0]["attributes"], Json({{"POSITION", 0}}));
  EXPECT_EQ(report->skins, 1u);
  EXPECT_EQ(report->attributes, 2u);
  // Walk and Run moved only Root and Bone, which show nothing: both go, with a warning each; Wave
  // moves Body and stays. Empty (in the scene, holding nothing) has no channel and stays: it is a node.
  EXPECT_EQ(animation_names(doc), (Names{"Wave"}));
  EXPECT_EQ(report->channels, 3u);
  EXPECT_EQ(report->changes, (Names{"removed animation 'Walk'", "removed animation 'Run'"}));
  ASSERT_EQ(report->warnings.size(), 2u);
  EXPECT_NE(report->warnings[0].message.find("animation 'Walk' animated only nodes with nothing visible"),
            std::string::npos);
  EXPECT_EQ(doc.json["nodes"].size(), 5u);
  // JOINTS_0, WEIGHTS_0, the inverse bind matrices and the rotations went; Wave's data was renumbered.
  EXPECT_EQ(report->accessors, 4u);
  const auto& s = doc.json["animations"][0]["samplers"][0];
  EXPECT_EQ(doc.json["accessors"][s["output"].get<std::size_t>()]["type"], "VEC3");
  EXPECT_EQ(doc.json["accessors"][s["input"].get<std::size_t>()]["type"], "SCALAR");
}

TEST(Prune, DropSkinsKeepsChannelsOfJointsAboveSomethingVisible) {
  GltfBuilder b = rig();
  b.json["nodes"][2]["children"] = {3};  // Orphan's mesh now hangs under Bone
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  PruneOptions o;
  o.drop_skins = true;
  auto report = prune(doc, o);
  ASSERT_TRUE(report);
  EXPECT_EQ(animation_names(doc), (Names{"Walk", "Run", "Wave"}));
  EXPECT_EQ(report->channels, 0u);
}

TEST(Prune, DropUnusedRemovesWhatNothingUsesAndRenumbers) {
  GltfBuilder b = rig();
  b.json["nodes"].push_back(Json{{"name", "Pointed"}});  // node 5, animated through KHR_animation_pointer
  b.json["extensionsUsed"] = {"KHR_animation_pointer", "KHR_materials_variants"};
  b.json["extensions"] = {{"KHR_materials_variants", {{"variants", {{{"name", "red"}}}}}}};
  b.json["materials"].push_back(Json{{"name", "Red"}});  // material 2, used by a variant only
  b.json["meshes"][0]["primitives"][0]["extensions"] = {
      {"KHR_materials_variants", {{"mappings", {{{"material", 2}, {"variants", {0}}}}}}}};
  b.json["scenes"][0]["nodes"].push_back(5);
  Json& wave = b.json["animations"][2];
  wave["channels"].push_back(Json{
      {"sampler", 0},
      {"target",
       {{"path", "pointer"}, {"extensions", {{"KHR_animation_pointer", {{"pointer", "/nodes/5/translation"}}}}}}}});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  PruneOptions o;
  o.drop_unused = true;
  auto report = prune(doc, o);
  ASSERT_TRUE(report) << report.error().message;
  // Orphan (no scene) and Empty (holds nothing) go; Root and Bone stay: the skin and channels use them.
  EXPECT_EQ(node_names(doc), (Names{"Body", "Root", "Bone", "Pointed"}));
  EXPECT_EQ(doc.json["scenes"][0]["nodes"], Json({0, 1, 3}));
  EXPECT_EQ(doc.json["animations"][2]["channels"][1]["target"]["extensions"]["KHR_animation_pointer"]["pointer"],
            "/nodes/3/translation");
  EXPECT_EQ(doc.json["skins"][0]["joints"], Json({1, 2}));
  // Orphan's mesh, material 1 with its texture, image and sampler go; the variant's material is renumbered.
  EXPECT_EQ(doc.json["meshes"].size(), 1u);
  EXPECT_EQ(doc.json["materials"].size(), 2u);
  EXPECT_EQ(doc.json["materials"][1]["name"], "Red");
  EXPECT_EQ(doc.json["meshes"][0]["primitives"][0]["extensions"]["KHR_materials_variants"]["mappings"][0]["material"],
            1);
  EXPECT_EQ(doc.json["textures"], Json::array({Json{{"source", 0}, {"sampler", 0}}}));
  EXPECT_EQ(doc.json["images"].size(), 1u);
  EXPECT_EQ(doc.json["samplers"], Json::array({Json{{"magFilter", 9729}}}));
  EXPECT_EQ(report->nodes, 2u);
  EXPECT_EQ(report->meshes, 1u);
  EXPECT_EQ(report->materials, 1u);
  EXPECT_EQ(report->textures, 1u);
  EXPECT_EQ(report->images, 1u);
  EXPECT_EQ(report->samplers, 1u);
  EXPECT_EQ(report->accessors, 1u);                   // mesh 1's POSITION
  EXPECT_EQ(report->buffer_views, 2u);                // its data and image 1's bytes
  EXPECT_EQ(doc.json["images"][0]["bufferView"], 3);  // was 4: mesh 1's view before it went
  EXPECT_EQ(doc.accessor_used_at_load.size(), doc.json["accessors"].size());
  EXPECT_EQ(doc.buffer_view_used_at_load.size(), doc.json["bufferViews"].size());
}

TEST(Prune, DropSkinsAndUnusedLeaveOnlyWhatShows) {
  ANIM_ASSERT_PARSES(doc, rig().glb(), no_files());
  PruneOptions o;
  o.drop_skins = true;
  o.drop_unused = true;
  auto report = prune(doc, o);
  ASSERT_TRUE(report);
  EXPECT_EQ(node_names(doc), (Names{"Body"}));
  EXPECT_EQ(doc.json["scenes"][0]["nodes"], Json::array({0}));
  EXPECT_EQ(doc.json["animations"][0]["channels"][0]["target"]["node"], 0);
  EXPECT_EQ(report->nodes, 4u);
  // The result writes and reads back.
  auto files = write_document(std::move(doc), {});
  ASSERT_TRUE(files);
  ANIM_ASSERT_PARSES(back, (*files)[0].bytes, no_files());
  EXPECT_EQ(animation_names(back), (Names{"Wave"}));
}

TEST(Prune, UnknownExtensionsBlockOnlyTheKindsTheyMayReference) {
  GltfBuilder b = rig();
  b.json["extensionsUsed"] = {"EXT_made_up"};
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const Json before = doc.json;
  PruneOptions drop;
  drop.drop_anim = {"Run"};
  EXPECT_TRUE(fails_with(prune(doc, drop), ErrorCode::kUnsupported, "/extensionsUsed",
                         "`drop_anim` would remove animations, and the file uses EXT_made_up"));
  PruneOptions unused;
  unused.drop_unused = true;
  EXPECT_TRUE(fails_with(prune(doc, unused), ErrorCode::kUnsupported, "/extensionsUsed",
                         "`drop_unused` would remove nodes, and the file uses EXT_made_up"));
  EXPECT_EQ(doc.json, before);
  PruneOptions rename;  // renames remove nothing
  rename.rename_anim = {{"Run", "Sprint"}};
  EXPECT_TRUE(prune(doc, rename));

  // EXT_lights_image_based holds image indices only: nodes and animations may go, images may not.
  GltfBuilder ibl = rig();
  ibl.json["extensionsUsed"] = {"EXT_lights_image_based"};
  ANIM_ASSERT_PARSES(lit, ibl.glb(), no_files());
  EXPECT_TRUE(prune(lit, drop));
  EXPECT_TRUE(fails_with(prune(lit, unused), ErrorCode::kUnsupported, "/extensionsUsed",
                         "`drop_unused` would remove images, and the file uses EXT_lights_image_based"));
}

}  // namespace
}  // namespace anim::test
