// anim-retarget from the command line: help and its example, every rejection (exit code, one error
// line, no output), outputs through the Khronos validator, -v and --report, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.h"

namespace anim::test {
namespace {

void stage(const TempDir& dir) {
  fs::copy_file(ANIM_SOURCE_DIR "/samples/walker.gltf", dir / "walker.gltf");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/mannequin.gltf", dir / "mannequin.gltf");
  write_file_text(dir / "map.json", R"({"mixamorig:Hips": "Hips", "mixamorig:Spine": "Tail"})");
  write_file_text(dir / "list.json", R"(["Hips"])");
  write_file_text(dir / "broken.json", R"({"a": )");
}

TEST(RetargetCli, HelpNamesTheOptionsAndItsExampleRunsFromTheRepoRoot) {
  const RunResult r = run("anim-retarget --help", ANIM_SOURCE_DIR);
  ASSERT_EQ(r.exit_code, 0);
  for (const std::string part :
       {"--from", "--map", "--source-rest", "--target-rest", "--source-forward", "--target-forward", "--align-rest",
        "--hips-scale", "--fps", "--report", "--replace", "mixamorig:", "ANIM@SECONDS"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part;
  const std::size_t at = r.out.find("\nExample:\n");
  ASSERT_NE(at, std::string::npos);
  std::string example = r.out.substr(at + 10);
  example = example.substr(example.find_first_not_of(' '));
  example = example.substr(0, example.find('\n'));
  TempDir dir;
  const std::string command = example.substr(0, example.find(" -o ")) + " -o \"" + (dir / "out.glb").string() + "\"";
  const RunResult ran = run(command, ANIM_SOURCE_DIR);
  EXPECT_EQ(ran.exit_code, 0) << command << "\n" << ran.err;
  EXPECT_NE(ran.err.find("mixamorig:LeftArm <- UpperArm_L (leftUpperArm)"), std::string::npos) << ran.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
}

TEST(RetargetCli, RejectionsAreOneErrorLineAndNoOutput) {
  TempDir dir;
  stage(dir);
  const std::vector<Refusal> cases = {
      {"anim-retarget mannequin.gltf", 2, {"give the motion with --from FILE[:ANIM]"}},
      {"anim-retarget --from missing.glb mannequin.gltf", 3, {"missing.glb"}},
      {"anim-retarget --from walker.gltf:Run mannequin.gltf", 2, {"'walker.gltf'", "no animation 'Run'"}},
      {"anim-retarget --from walker.gltf --name W mannequin.gltf",
       2,
       {"--name names one clip, and the sources give 2"}},
      {"anim-retarget --from walker.gltf:Walk walker.gltf",
       2,
       {"the character has an animation named 'Walk' already", "give --replace"}},
      {"anim-retarget --from walker.gltf:Walk --map map.json mannequin.gltf",
       2,
       {"--map names Tail, which is no node of 'walker.gltf'"}},
      {"anim-retarget --from walker.gltf:Walk --map list.json mannequin.gltf",
       2,
       {"the file must hold one JSON object"}},
      {"anim-retarget --from walker.gltf:Walk --map broken.json mannequin.gltf", 2, {"broken.json"}},
      {"anim-retarget --from walker.gltf:Walk --source-rest pose mannequin.gltf",
       2,
       {"--source-rest pose: give bind, nodes or ANIM@SECONDS"}},
      {"anim-retarget --from walker.gltf:Walk --target-rest Walk@x mannequin.gltf", 2, {"--target-rest"}},
      {"anim-retarget --from walker.gltf:Walk --target-rest Run@0 mannequin.gltf", 2, {"no animation 'Run'"}},
      {"anim-retarget --from walker.gltf:Walk --target-forward +w mannequin.gltf",
       2,
       {"--target-forward +w: give an axis"}},
      {"anim-retarget --from walker.gltf:Walk --target-forward +y mannequin.gltf",
       2,
       {"the rigs have no common frame: give --target-forward"}},
      {"anim-retarget --from walker.gltf:Walk --hips-scale 0 mannequin.gltf",
       2,
       {"--hips-scale 0: give auto or a number above 0"}},
      {"anim-retarget --from walker.gltf:Walk --align-rest twist mannequin.gltf", 2, {"--align-rest"}},
      {"anim-retarget --from walker.gltf:Walk --fps 0 mannequin.gltf", 2, {"--fps must be a positive number"}},
      {"anim-retarget --from \"" + (fs::path(ANIM_ASSETS_DIR) / "BoxAnimated/glTF-Binary/BoxAnimated.glb").string() +
           "\" mannequin.gltf",
       2,
       {"has no skin, so no bind pose: give --source-rest"}},
      {"anim-retarget --from \"" + (fs::path(ANIM_ASSETS_DIR) / "BoxAnimated/glTF-Binary/BoxAnimated.glb").string() +
           "\" --source-rest nodes mannequin.gltf",
       2,
       {"core bones cannot be mapped", "name them with --map"}},
  };
  expect_refusals(cases, "anim-retarget", dir.path());
}

TEST(RetargetCli, OutputsAreValidDeterministicAndPassEverythingThrough) {
  TempDir dir;
  stage(dir);
  const std::vector<std::string> commands = {
      "anim-retarget --from walker.gltf mannequin.gltf -o both.glb",
      "anim-retarget --from walker.gltf:Wave --align-rest none --fps 24 mannequin.gltf -o wave.gltf",
      "anim-retarget --from walker.gltf:0 --from walker.gltf:Wave --target-rest nodes --source-rest nodes "
      "--hips-scale 1 mannequin.gltf -o nodes.glb",
      "anim-retarget --from walker.gltf:Walk --name Walk --replace walker.gltf -o self.glb",
      "anim-retarget --from walker.gltf:Wave --fix-feet --hips-scale 1 mannequin.gltf -o planted.glb",
      "anim-retarget --from walker.gltf:Wave --source-rest Walk@0.5 --name WaveOnWalkRest mannequin.gltf -o "
      "clip-rest.glb",
      "anim-retarget --from both.glb:Walk --name Back walker.gltf -o back.glb",
  };
  expect_valid_and_deterministic(commands, dir.path(), false);
  // The character passes through: its nodes, meshes, materials and skin are as they were.
  const auto in = nlohmann::json::parse(read_file_text(dir / "mannequin.gltf"));
  const RunResult info = run("anim-info both.glb", dir.path());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto summary = nlohmann::json::parse(info.out);
  EXPECT_EQ(summary["animations"].size(), 2u);
  const RunResult gltf =
      run("anim-retarget --from walker.gltf:Walk mannequin.gltf --format embedded -o e.gltf", dir.path());
  ASSERT_EQ(gltf.exit_code, 0) << gltf.err;
  const auto out = nlohmann::json::parse(read_file_text(dir / "e.gltf"));
  EXPECT_EQ(out["nodes"].size(), in["nodes"].size());
  for (std::size_t n = 0; n < in["nodes"].size(); ++n) EXPECT_EQ(out["nodes"][n], in["nodes"][n]) << n;
  EXPECT_EQ(out["skins"], in["skins"]);
  EXPECT_EQ(out["materials"], in["materials"]);
  EXPECT_EQ(out["asset"], in["asset"]);
}

TEST(RetargetCli, VerboseAndReportGiveTheMapAndTheFigures) {
  TempDir dir;
  stage(dir);
  const RunResult r = run("anim-retarget -v --from walker.gltf --report r.json mannequin.gltf -o out.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("anim-retarget: warning: mannequin.gltf: 6 joints of the character have no bone"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("hips scale 1.2 (hip heights 0.9062 -> 1.087), translations: hips only"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("mixamorig:Spine1 <- Chest (chest) by structure"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'Wave' (#1) from 'Wave' of 'walker.gltf': 49 keys over 1.5 s"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(read_file_text(dir / "r.json"));
  ASSERT_EQ(report["sources"].size(), 1u);
  EXPECT_EQ(report["sources"][0]["map"].size(), 19u);
  EXPECT_EQ(report["sources"][0]["unmapped"].size(), 6u);
  EXPECT_EQ(report["sources"][0]["source_rest"], "bind");
  ASSERT_EQ(report["animations"].size(), 2u);
  for (const auto& a : report["animations"]) {
    EXPECT_LE(a["max_direction_difference_deg"].get<double>(), 1.0) << a["name"];
    EXPECT_EQ(a["feet"].size(), 2u);
  }
}

}  // namespace
}  // namespace anim::test
