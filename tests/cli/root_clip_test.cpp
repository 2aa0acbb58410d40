// anim-root and anim-clip from the command line: help and its example run as written from the repo
// root, every rejection (exit code, one error line, no output), outputs through the Khronos
// validator, -v and --report figures, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.h"

namespace anim::test {
namespace {

const char* const kTake = ANIM_SOURCE_DIR "/samples/walker_take.gltf";

void stage(const TempDir& dir) {
  fs::copy_file(kTake, dir / "take.gltf");
  write_file_text(dir / "clips.csv", "name,from,to,mode\nStart,0,1.2\nWalk,1,2,cycle\nWave,4,5.5,action\n");
  write_file_text(dir / "bad.csv", "name,from,to\nWalk,1,2\nWave,4\n");
}

TEST(RootClip, HelpNamesTheOptionsAndItsExampleRunsFromTheRepoRoot) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> wanted = {
      {"anim-root", {"--extract", "--in-place", "--bake", "--root", "--hips", "--axes", "--yaw", "--report"}},
      {"anim-clip", {"--clip", "--clips", "--keep-take", "--find-loop", "--loop-fps", "--min-loop", "cycle"}}};
  for (const auto& [tool, parts] : wanted) {
    const RunResult r = run(tool + " --help", ANIM_SOURCE_DIR);
    ASSERT_EQ(r.exit_code, 0) << tool;
    for (const std::string& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << tool << ": " << p;
    const std::size_t at = r.out.find("\nExample:\n");
    ASSERT_NE(at, std::string::npos) << tool;
    std::string example = r.out.substr(at + 10);
    example = example.substr(example.find_first_not_of(' '));
    example = example.substr(0, example.find('\n'));
    EXPECT_NE(example.find("samples/walker_take.gltf"), std::string::npos) << example;
    const RunResult ran = run(example, ANIM_SOURCE_DIR);
    EXPECT_EQ(ran.exit_code, 0) << example << "\n" << ran.err;
    EXPECT_NE(ran.out.find("animation "), std::string::npos) << ran.out;
  }
}

TEST(RootClip, RejectionsAreOneErrorLineAndNoOutput) {
  TempDir dir;
  stage(dir);
  const std::vector<Refusal> cases = {
      {"anim-clip take.gltf", 2, {"nothing to cut: give --clip or --find-loop"}},
      {"anim-clip --clip A=4:6 take.gltf",
       2,
       {"/animations/0", "--clip 'A' (4 s to 6 s) is outside the take (0 s to 5.5 s)"}},
      {"anim-clip --clip A=2:2 take.gltf", 2, {"--clip 'A' (2 s to 2 s) is empty"}},
      {"anim-clip --clip A=3:2 take.gltf", 2, {"is empty: FROM must be less than TO"}},
      {"anim-clip --clip A=1:2 --clip A=2:3 take.gltf", 2, {"--clip: the name 'A' is used twice"}},
      {"anim-clip --keep-take --clip Take=1:2 take.gltf", 2, {"the name 'Take' is used twice"}},
      {"anim-clip --clip Walk take.gltf", 2, {"--clip: expected NAME=FROM:TO[,cycle|action], not 'Walk'"}},
      {"anim-clip --clip Walk=1:x take.gltf", 2, {"--clip: TO must be a finite number of seconds, not 'x'"}},
      {"anim-clip --clip Walk=1:2,loop take.gltf", 2, {"--clip: the mode must be cycle or action, not 'loop'"}},
      {"anim-clip --clips bad.csv take.gltf",
       2,
       {"--clips bad.csv: line 3: expected name,from,to[,mode], not 'Wave,4'"}},
      {"anim-clip --clips missing.csv take.gltf", 3, {"missing.csv"}},
      {"anim-clip --find-loop L=1:1.2 take.gltf", 2, {"--find-loop 'L' (1 s to 1.2 s) is too short", "--min-loop"}},
      {"anim-clip --find-loop L=1:4 --loop-fps 0 take.gltf", 2, {"--loop-fps must be a positive finite number"}},
      {"anim-clip --find-loop L=1:4 --min-loop -1 take.gltf", 2, {"--min-loop must be a positive finite number"}},
      {"anim-clip --anim Run --clip A=1:2 take.gltf", 2, {"Run"}},
      {"anim-root take.gltf", 2, {"give exactly one of --extract, --in-place and --bake"}},
      {"anim-root --extract --bake take.gltf", 2, {"give exactly one of"}},
      {"anim-root --bake take.gltf", 2, {"no animation translates a child of 'Hips': name the hips with --hips"}},
      {"anim-root --extract --root Chest --hips Hips take.gltf",
       2,
       {"--root 'Chest' is not the parent of the hips, 'Hips'"}},
      {"anim-root --extract --hips Tail take.gltf", 2, {"--hips: no node named 'Tail'"}},
      {"anim-root --extract --hips Spine take.gltf", 2, {"the root, 'Hips', has children besides the hips"}},
      {"anim-root --extract --axes xy take.gltf", 2, {"--axes must be xz or xyz, not 'xy'"}},
      {"anim-root --extract --anim Run take.gltf", 2, {"Run"}},
  };
  for (const std::string tool : {"anim-clip", "anim-root"}) {
    std::vector<Refusal> mine;
    for (const Refusal& c : cases)
      if (c.command.rfind(tool + " ", 0) == 0) mine.push_back(c);
    expect_refusals(mine, tool, dir.path());
  }
}

TEST(RootClip, OutputsAreValidAndDeterministic) {
  TempDir dir;
  stage(dir);
  const std::vector<std::string> commands = {
      "anim-clip --clips clips.csv take.gltf -o clips.glb",
      "anim-clip --find-loop Walk=1:4 --clip Wave=4:5.5 --keep-take take.gltf -o loop.gltf",
      "anim-clip --find-loop Walk=1.05:3.9 --loop-fps 25 take.gltf -o loop25.glb",
      "anim-root --extract take.gltf -o extract.glb",
      "anim-root --extract --yaw --axes xyz --root Root take.gltf -o extract-yaw.glb",
      "anim-root --bake extract.glb -o bake.glb",
      "anim-root --in-place --yaw take.gltf -o in-place.glb",
      "anim-clip --clip Walk=1:3,cycle take.gltf | anim-root --extract -o walk-root.glb",
  };
  expect_valid_and_deterministic(commands, dir.path());
}

TEST(RootClip, VerboseAndReportGiveTheFigures) {
  TempDir dir;
  stage(dir);
  const RunResult clip = run("anim-clip -v --find-loop Walk=1:4 --clip Wave=4:5.5 take.gltf -o clips.glb", dir.path());
  ASSERT_EQ(clip.exit_code, 0) << clip.err;
  EXPECT_NE(clip.err.find("anim-clip: cut 'Wave' (action, #0): 4 s to 5.5 s"), std::string::npos) << clip.err;
  EXPECT_NE(clip.err.find("anim-clip: loop: period 1 s, pose distance at the seam"), std::string::npos) << clip.err;
  const RunResult root = run("anim-root --extract -v --report root.json clips.glb -o root.glb", dir.path());
  ASSERT_EQ(root.exit_code, 0) << root.err;
  EXPECT_NE(root.err.find("anim-root: created node 'root' (#20) above 'Hips'"), std::string::npos) << root.err;
  EXPECT_NE(root.err.find("anim-root: 'Walk': travels 1.5 over 1 s (1.5/s"), std::string::npos) << root.err;
  const auto report = nlohmann::json::parse(read_file_text(dir / "root.json"));
  EXPECT_EQ(report["root"], "root");
  EXPECT_EQ(report["created"], true);
  ASSERT_EQ(report["animations"].size(), 2u);
  EXPECT_EQ(report["animations"][1]["name"], "Walk");
  EXPECT_NEAR(report["animations"][1]["speed_per_s"].get<double>(), 1.5, 1e-5);
  EXPECT_NEAR(report["animations"][1]["speed_per_s"].get<double>(),
              report["animations"][1]["distance"].get<double>() / report["animations"][1]["duration_s"].get<double>(),
              1e-12);
}

}  // namespace
}  // namespace anim::test
