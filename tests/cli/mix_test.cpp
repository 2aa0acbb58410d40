// anim-mix on the command line: layers from flags and from --spec, warnings, rejections, validity.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.h"

namespace anim::test {
namespace {

const std::string kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";

TEST(MixCli, BakesLayersIntoANewValidAnimation) {
  TempDir dir;
  const RunResult r = run("anim-mix --layer Walk:cycle --layer Wave:action,start=0.5,fade-in=0.2,fade-out=0.3 "
                          "--duration 3 --name walk_wave " + kWalker + " -o out.glb",
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const RunResult info = run("anim-info out.glb", dir.path());
  const auto summary = nlohmann::json::parse(info.out);
  ASSERT_EQ(summary["animations"].size(), 3u);
  EXPECT_EQ(summary["animations"][2]["name"], "walk_wave");
  EXPECT_NEAR(summary["animations"][2]["duration_s"].get<double>(), 3.0, 1e-6);
  const RunResult valid = run("node " ANIM_SOURCE_DIR "/tests/validator/validate.js out.glb", dir.path());
  EXPECT_EQ(valid.exit_code, 0) << valid.out;
}

TEST(MixCli, SpecFileGivesTheSameResultAsFlags) {
  TempDir dir;
  write_file_text(dir / "spec.json", R"({"name": "m", "duration": 2, "fps": 24, "layers": [
      {"animation": "Walk", "mode": "cycle"}, {"animation": "Wave", "mode": "action", "start": 0.25, "fade_in": 0.2}]})");
  ASSERT_EQ(run("anim-mix --spec spec.json " + kWalker + " -o a.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-mix --name m --duration 2 --fps 24 --layer Walk:cycle --layer Wave:action,start=0.25,fade-in=0.2 " +
                    kWalker + " -o b.glb",
                dir.path())
                .exit_code,
            0);
  EXPECT_EQ(read_file_text(dir / "a.glb"), read_file_text(dir / "b.glb"));
}

TEST(MixCli, WarnsWhenEveryLayerIsSilent) {
  TempDir dir;
  const RunResult r = run("anim-mix --layer Wave:action,start=1 --duration 2 " + kWalker + " -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("anim-mix: warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("zero weight"), std::string::npos) << r.err;
  const RunResult quiet = run("anim-mix -q --layer Wave:action,start=1 --duration 2 " + kWalker + " -o out2.glb", dir.path());
  EXPECT_TRUE(quiet.err.empty());
}

TEST(MixCli, RejectionsGiveOneLineAndNoOutput) {
  TempDir dir;
  write_file_text(dir / "broken.json", "{\"layers\": [");
  write_file_text(dir / "bad-layer.json", R"({"duration": 1, "layers": [{"animation": "Walk", "fade_in": -1}]})");
  struct Case {
    std::string args;
    int code;
    std::string mentions;
  };
  for (const Case& c : std::vector<Case>{{"--layer Run --duration 1", 2, "no animation 'Run'"},
                                         {"--layer Walk,fade-in=-0.5 --duration 1", 2, "fade-in"},
                                         {"--layer Walk,weight=heavy --duration 1", 2, "weight"},
                                         {"--layer Walk", 2, "--duration"},
                                         {"--duration 1", 2, "--layer"},
                                         {"--layer Walk --duration 1 --mode sometimes", 2, "--mode"},
                                         {"--layer Walk,joints=Tail* --duration 1", 2, "Tail*"},
                                         {"--spec missing.json", 3, "missing.json"},
                                         {"--spec broken.json", 2, "invalid JSON"},
                                         {"--spec bad-layer.json", 2, "fade-in"}}) {
    const RunResult r = run("anim-mix " + c.args + " " + kWalker + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.code) << c.args << ": " << r.err;
    EXPECT_EQ(line_count(r.err), 1) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("anim-mix: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
  }
}

}  // namespace
}  // namespace anim::test
