// anim-import from the command line: the sample take in every output format through the Khronos
// validator, the units line, stdin and names, -v, determinism, the rejections (exit code, one error
// line naming file and line, no output), and the imported take in a pipe of the other tools.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "samples/bvh_sample.h"
#include "support/run.h"

namespace anim::test {
namespace {

const char* const kSample = ANIM_SOURCE_DIR "/samples/mocap.bvh";

TEST(AnimImport, TheSampleTakeInEveryFormatPassesTheValidator) {
  TempDir dir;
  fs::copy_file(kSample, dir / "mocap.bvh");
  const RunResult glb = run("anim-import mocap.bvh -o out.glb", dir.path());
  ASSERT_EQ(glb.exit_code, 0) << glb.err;
  // One line says how the units were taken, and how to keep them.
  EXPECT_EQ(glb.err,
            "anim-import: warning: mocap.bvh: the skeleton is 144 units tall: taken as centimetres (--scale 0.01); "
            "give --scale 1 to keep the file's units\n");
  ASSERT_EQ(run("anim-import -q mocap.bvh -o out.gltf", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-import -q --format embedded mocap.bvh -o embedded.gltf", dir.path()).exit_code, 0);
  const RunResult piped = run("anim-import -q mocap.bvh > stdout.glb", dir.path());
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb", "out.gltf", "embedded.gltf", "stdout.glb"}));
  EXPECT_TRUE(fs::exists(dir / "out.bin"));
  const auto json = nlohmann::json::parse(read_file_text(dir / "embedded.gltf"));
  EXPECT_EQ(json["animations"].size(), 1u);
  EXPECT_EQ(json["animations"][0]["name"], "mocap");
  EXPECT_EQ(json["nodes"].size(), 26u);  // 21 joints, 5 End Sites
  EXPECT_EQ(json["nodes"][0]["name"], "Hips");
  EXPECT_EQ(json["nodes"][0]["translation"][1], 1.0);  // 100 cm
  // Same bytes on every run.
  ASSERT_EQ(run("anim-import -q mocap.bvh -o again.glb", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "again.glb"), read_file_text(dir / "out.glb"));
}

TEST(AnimImport, ScaleOneKeepsTheUnitsSilentlyAndStdinTakesName) {
  TempDir dir;
  fs::copy_file(kSample, dir / "mocap.bvh");
  const RunResult kept = run("anim-import --scale 1 --format embedded mocap.bvh -o kept.gltf", dir.path());
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_TRUE(kept.err.empty()) << kept.err;
  EXPECT_EQ(nlohmann::json::parse(read_file_text(dir / "kept.gltf"))["nodes"][0]["translation"][1], 100.0);
  const RunResult stdin_run =
      run("anim-import -q --name Walk --fps 10 --format embedded < mocap.bvh > named.gltf", dir.path());
  ASSERT_EQ(stdin_run.exit_code, 0) << stdin_run.err;
  const auto named = nlohmann::json::parse(read_file_text(dir / "named.gltf"));
  EXPECT_EQ(named["animations"][0]["name"], "Walk");
  EXPECT_EQ(named["accessors"][named["animations"][0]["samplers"][0]["input"].get<int>()]["count"],
            31);  // 0 ... 2.9 s and the end, 2.967 s
  const RunResult unnamed = run("cat mocap.bvh | anim-import -q --format embedded > unnamed.gltf", dir.path());
  ASSERT_EQ(unnamed.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file_text(dir / "unnamed.gltf"))["animations"][0]["name"], "motion");
  EXPECT_TRUE(validates(dir.path(), {"kept.gltf", "named.gltf"}));
  const RunResult verbose = run("anim-import -v --scale 0.01 mocap.bvh -o v.glb", dir.path());
  EXPECT_EQ(verbose.err,
            "anim-import: imported BVH: 26 joints, 90 frames of 0.0333333 s, 90 keys per track; 144 units tall, "
            "scale 0.01\n");
}

TEST(AnimImport, TheImportedTakeRunsThroughTheOtherTools) {
  TempDir dir;
  fs::copy_file(kSample, dir / "mocap.bvh");
  const RunResult r =
      run("anim-import -q mocap.bvh | anim-retime --fps 24 | anim-compress --quantize | anim-root --extract -o out.glb",
          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  const RunResult preview = run("anim-preview --frames 4 out.glb -o out.png", dir.path());
  EXPECT_EQ(preview.exit_code, 0) << preview.err;
}

TEST(AnimImport, ABatchWritesEachTakeAsGlbNamedAfterIt) {
  TempDir dir;
  fs::create_directories(dir / "out");
  fs::copy_file(kSample, dir / "walk.bvh");
  fs::copy_file(kSample, dir / "run.bvh");
  const RunResult r = run("anim-import -q walk.bvh run.bvh -o out/", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "walk.bvh"));
  EXPECT_TRUE(validates(dir.path(), {"out/walk.glb", "out/run.glb"}));
  const RunResult info = run("anim-info --text out/run.glb", dir.path());
  EXPECT_NE(info.out.find("animation run: "), std::string::npos) << info.out;
}

struct Refusal {
  std::string args, file_text;
  int exit_code;
  std::vector<std::string> parts;
};

TEST(AnimImport, RefusalsAreOneLineWithNoOutput) {
  TempDir dir;
  const std::string head = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n}\nMOTION\n";
  const std::vector<Refusal> cases = {
      {"", head + "Frames: 2\nFrame Time: 0.1\n1\n2 3\n", 1, {"in.bvh: line 11: ", "frame 1 has 2 values"}},
      {"", head + "Frames: 1\nFrame Time: 0.1\n1e400\n", 1, {"in.bvh: line 10: ", "found '1e400'"}},
      {"", head + "Frames: 2\nFrame Time: 0.1\n1\n", 1, {"in.bvh: line 11: ", "ends after 1 of Frames: 2"}},
      {"", head + "Frames: 1\nFrame Time: 0.1\n1\n2\n", 1, {"in.bvh: line 11: ", "more frame lines"}},
      {"", "Kaydara FBX Binary  ", 1, {"in.bvh: ", "assimp: "}},
      {"--fps 0", head + "Frames: 1\nFrame Time: 0.1\n1\n", 2, {"--fps must be a positive number"}},
      {"--scale -1", head + "Frames: 1\nFrame Time: 0.1\n1\n", 2, {"--scale must be a positive number"}},
      {"--fps 1e9", head + "Frames: 3\nFrame Time: 0.1\n1\n1\n1\n", 2, {"kMaxKeysPerTrack"}},
  };
  for (const Refusal& c : cases) {
    write_file_text(dir / "in.bvh", c.file_text);
    const RunResult r = run("anim-import " + c.args + " in.bvh -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-import", c.parts)) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << r.err;
  }
  const RunResult missing = run("anim-import nothing.bvh -o out.glb", dir.path());
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_TRUE(is_error_line(missing.err, "anim-import", {"nothing.bvh"}));
  // A file of many frames that ends early is refused from its size, before the frames are read.
  write_file_text(dir / "in.bvh", head + "Frames: 4000000\nFrame Time: 0.01\n1\n");
  const RunResult big = run("anim-import in.bvh -o out.glb", dir.path());
  EXPECT_EQ(big.exit_code, 1);
  EXPECT_TRUE(is_error_line(big.err, "anim-import", {"in.bvh: line 8: ", "need at least 7999999 bytes"})) << big.err;
}

}  // namespace
}  // namespace anim::test
