// anim-prune as a user runs it: a baked Fox cleaned of its skin and joints, animation selection and
// renames on Fox's three animations, a renamed joint keeping the skin valid, every rejection, -v.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/assets.h"
#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kFox = asset("Fox/glTF/Fox.gltf").string();

std::vector<std::string> animation_names(const Document& doc) {
  std::vector<std::string> names;
  for (const Json& a : doc.json.value("animations", Json::array())) names.push_back(a.value("name", ""));
  return names;
}

using Names = std::vector<std::string>;

TEST(PruneCli, HelpListsEveryOption) {
  TempDir dir;
  const RunResult r = run("anim-prune --help", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--keep-anim", "--drop-anim", "--rename-anim", "--rename-node", "--drop-skins", "--drop-unused",
                        "Exit codes", "Example:"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(PruneCli, BakedFoxLosesItsSkinJointsAndTheirChannelsAndKeepsTheMorphAnimation) {
  TempDir dir;
  const RunResult baked = run("bake-skin -q --frames --anim Walk \"" + kFox + "\" -o baked.glb", dir.path());
  ASSERT_EQ(baked.exit_code, 0) << baked.err;
  const RunResult r = run("anim-prune -v --drop-skins --drop-unused baked.glb -o pruned.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Document before = load_asset(dir / "baked.glb");
  const Document after = load_asset(dir / "pruned.glb");
  // Before: 26 nodes (the mesh, its root and 24 former joints), 3 animations on the joints.
  ASSERT_EQ(before.json["nodes"].size(), 26u);
  ASSERT_EQ(animation_names(before), (Names{"Survey", "Walk", "Run"}));
  EXPECT_FALSE(after.json.contains("skins"));
  ASSERT_EQ(after.json["nodes"].size(), 1u);
  EXPECT_EQ(after.json["nodes"][0]["name"], "fox");
  EXPECT_EQ(after.json["scenes"][0]["nodes"], Json::array({0}));
  // Only Walk's morph-weights channel is left, with the same keys as before.
  ASSERT_EQ(animation_names(after), (Names{"Walk"}));
  const Json& walk = after.json["animations"][0];
  ASSERT_EQ(walk["channels"].size(), 1u);
  EXPECT_EQ(walk["channels"][0]["target"], Json({{"node", 0}, {"path", "weights"}}));
  std::size_t frames_before = 0;
  for (const Json& c : before.json["animations"][1]["channels"])
    if (c["target"]["path"] == "weights") {
      const Json& s = before.json["animations"][1]["samplers"][c["sampler"].get<std::size_t>()];
      frames_before = before.json["accessors"][s["input"].get<std::size_t>()]["count"].get<std::size_t>();
    }
  const Json& sampler = walk["samplers"][0];
  EXPECT_EQ(after.json["accessors"][sampler["input"].get<std::size_t>()]["count"].get<std::size_t>(), frames_before);
  EXPECT_GT(frames_before, 10u);
  EXPECT_EQ(after.json["meshes"][0]["primitives"][0]["targets"].size(),
            before.json["meshes"][0]["primitives"][0]["targets"].size());
  EXPECT_EQ(after.json["images"].size(), 1u);  // the texture stays
  // -v names what went; the removed animations are named, with a warning each.
  for (const char* s : {"anim-prune: removed animation 'Survey'", "anim-prune: removed animation 'Run'",
                        "anim-prune: removed 63 channels", "anim-prune: removed 25 nodes",
                        "warning: baked.glb: /animations/0: animation 'Survey' animated only nodes"})
    EXPECT_NE(r.err.find(s), std::string::npos) << s << " in:\n" << r.err;
  EXPECT_TRUE(validates(dir.path(), {(dir / "pruned.glb").string()}));
  // Deterministic, and idempotent: a second prune removes nothing.
  const RunResult again = run("anim-prune -v --drop-skins --drop-unused pruned.glb -o again.glb", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err, "");
  EXPECT_EQ(read_file_text(dir / "again.glb"), read_file_text(dir / "pruned.glb"));
}

TEST(PruneCli, KeepDropAndRenameFoxAnimations) {
  TempDir dir;
  const std::vector<std::pair<std::string, Names>> cases = {
      {"--keep-anim Walk", {"Walk"}},
      {"--keep-anim \"S*\" --keep-anim Run", {"Survey", "Run"}},
      {"--drop-anim 1", {"Survey", "Run"}},
      {"--keep-anim \"*\" --drop-anim \"Ru?\" --drop-anim Survey", {"Walk"}},
      {"--rename-anim Walk=Stroll --rename-anim 2=Sprint", {"Survey", "Stroll", "Sprint"}},
      {"--drop-anim Walk --rename-anim Run=Walk", {"Survey", "Walk"}}};
  std::vector<std::string> outputs;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string out = (dir / ("out" + std::to_string(i) + ".glb")).string();
    const RunResult r = run("anim-prune " + cases[i].first + " \"" + kFox + "\" -o \"" + out + "\"", dir.path());
    ASSERT_EQ(r.exit_code, 0) << cases[i].first << ": " << r.err;
    const Document doc = load_asset(out);
    EXPECT_EQ(animation_names(doc), cases[i].second) << cases[i].first;
    EXPECT_TRUE(doc.json.contains("skins")) << cases[i].first;
    outputs.push_back(out);
  }
  EXPECT_TRUE(validates(dir.path(), outputs));
  const RunResult v =
      run("anim-prune -v --drop-anim Survey --rename-anim Walk=Stroll \"" + kFox + "\" -o v.glb", dir.path());
  EXPECT_EQ(v.err,
            "anim-prune: removed animation 'Survey'\nanim-prune: renamed animation 'Walk' -> 'Stroll'\n"
            "anim-prune: removed 1 animations\nanim-prune: removed 22 accessors\n")
      << v.err;
  // The order in which the changes apply: Walk goes, then Run takes its name.
  const RunResult taken =
      run("anim-prune -v --drop-anim Walk --rename-anim Run=Walk \"" + kFox + "\" -o taken.glb", dir.path());
  ASSERT_EQ(taken.exit_code, 0) << taken.err;
  EXPECT_EQ(taken.err.substr(0, taken.err.find("anim-prune: removed 1")),
            "anim-prune: removed animation 'Walk'\nanim-prune: renamed animation 'Run' -> 'Walk'\n")
      << taken.err;
}

TEST(PruneCli, RenamedJointKeepsTheSkinWorking) {
  TempDir dir;
  const RunResult r =
      run("anim-prune --rename-node b_Hip_01=hip --rename-node 0=Top \"" + kFox + "\" -o renamed.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Document before = load_asset(kFox);
  const Document after = load_asset(dir / "renamed.glb");
  EXPECT_EQ(after.json["nodes"][4]["name"], "hip");
  EXPECT_EQ(after.json["nodes"][0]["name"], "Top");
  EXPECT_EQ(after.json["skins"], before.json["skins"]);
  EXPECT_EQ(after.json["animations"][1]["channels"], before.json["animations"][1]["channels"]);
  EXPECT_TRUE(validates(dir.path(), {(dir / "renamed.glb").string()}));
  // The renamed joint is found by its new name downstream.
  const RunResult offset = run("anim-offset --anim Walk --offset hip=0.1 renamed.glb -o shifted.glb", dir.path());
  EXPECT_EQ(offset.exit_code, 0) << offset.err;
}

TEST(PruneCli, DracoSkinnedMeshDropsItsSkinAndValidates) {
  TempDir dir;
  const std::string cesium = asset("CesiumMan/glTF-Draco/CesiumMan.gltf").string();
  const RunResult r = run("anim-prune --drop-skins --drop-unused \"" + cesium + "\" -o out.gltf", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Document doc = load_asset(dir / "out.gltf");
  const Json& primitive = doc.json["meshes"][0]["primitives"][0];
  EXPECT_FALSE(primitive["attributes"].contains("JOINTS_0"));
  EXPECT_FALSE(primitive["extensions"]["KHR_draco_mesh_compression"]["attributes"].contains("WEIGHTS_0"));
  EXPECT_TRUE(primitive["extensions"]["KHR_draco_mesh_compression"]["attributes"].contains("POSITION"));
  EXPECT_TRUE(validates(dir.path(), {(dir / "out.gltf").string()}));
}

TEST(PruneCli, RejectionsAreOneErrorLineAndNoOutput) {
  TempDir dir;
  write_file_text(dir / "fox.gltf", read_file_text(kFox));
  write_file_text(dir / "Fox.bin", read_file_text(asset("Fox/glTF/Fox.bin")));
  write_file_text(dir / "Texture.png", read_file_text(asset("Fox/glTF/Texture.png")));
  Json unknown = fixture_json();
  unknown["extensionsUsed"] = {"EXT_made_up"};
  unknown["nodes"].push_back(Json{{"name", "Loose"}});  // in no scene, used by nothing
  write_file_text(dir / "unknown.gltf", unknown.dump());
  struct Case {
    std::string args;
    int code;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"--keep-anim Jump fox.gltf", 2, {"--keep-anim: no animation matches 'Jump'", "/animations"}},
      {"--drop-anim 9 fox.gltf", 2, {"--drop-anim: no animation matches '9'"}},
      {"--keep-anim walk fox.gltf",
       2,
       {"--keep-anim: no animation matches 'walk' (did you mean 'Walk'?): the file has 3 animations (#0 'Survey', "
        "#1 'Walk', #2 'Run')"}},
      {"--rename-anim Jump=Hop fox.gltf", 2, {"--rename-anim: no animation 'Jump'"}},
      {"--rename-anim Walk=Run fox.gltf", 2, {"cannot rename 'Walk' to 'Run': 'Run' is already named so"}},
      {"--rename-anim Walk fox.gltf", 2, {"--rename-anim takes OLD=NEW, not 'Walk'"}},
      {"--rename-anim Walk= fox.gltf", 2, {"--rename-anim takes OLD=NEW, not 'Walk='"}},
      {"--rename-anim Walk=A --drop-anim Walk fox.gltf", 2, {"'Walk' is removed by --keep-anim or --drop-anim"}},
      {"--rename-anim Walk=A --rename-anim 1=B fox.gltf", 2, {"'Walk' is renamed twice"}},
      {"--rename-node b_Tail=T fox.gltf", 2, {"--rename-node: no node named 'b_Tail'"}},
      {"--rename-node =T fox.gltf", 2, {"--rename-node takes OLD=NEW"}},
      {"--drop-anim Turn unknown.gltf", 4, {"--drop-anim would remove animations, and the file uses EXT_made_up"}},
      {"--drop-unused unknown.gltf", 4, {"/extensionsUsed", "--drop-unused would remove nodes", "EXT_made_up"}},
  };
  for (const Case& c : cases) {
    const RunResult r = run("anim-prune " + c.args + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.code) << c.args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-prune", c.parts)) << c.args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
  }
  // The baselines succeed: the same files with options that match.
  for (const char* ok : {"--keep-anim Walk --rename-anim Walk=Run --rename-node b_Tail01_012=T fox.gltf",
                         "--rename-anim Turn=Spin --keep-anim Turn unknown.gltf"}) {
    const RunResult r = run(std::string("anim-prune ") + ok + " -o ok.glb", dir.path());
    EXPECT_EQ(r.exit_code, 0) << ok << ": " << r.err;
  }
}

}  // namespace
}  // namespace anim::test
