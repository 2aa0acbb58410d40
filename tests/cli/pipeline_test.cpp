// The pipelines in pipelines/ run on the project's sample and give valid glTF with the expected timing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.h"

namespace anim::test {
namespace {

TEST(Pipeline, SlowWalkOnTheSampleRig) {
  TempDir dir;
  const RunResult r =
      run("sh " ANIM_SOURCE_DIR "/pipelines/slow-walk.sh " ANIM_SOURCE_DIR "/samples/walker.gltf out.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const RunResult info = run("anim-info out.glb", dir.path());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto summary = nlohmann::json::parse(info.out);
  EXPECT_NEAR(summary["animations"][0]["duration_s"].get<double>(), 1.25, 1e-6);  // Walk, scaled
  EXPECT_NEAR(summary["animations"][1]["duration_s"].get<double>(), 1.7, 1e-6);   // Wave, hand shifted
  for (const auto& track : summary["animations"][1]["tracks"]) {
    EXPECT_NE(track["interpolation"], "CUBICSPLINE") << "resampled at 30 fps";
    if (track["interpolation"] == "LINEAR" && track["node_name"] != "Hand_R") {
      EXPECT_EQ(track["keys"], 52);
    }
  }
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
}

TEST(Pipeline, ReachWhileWalkingMixesAnIkActionOverTheCycleAndBakesAFrame) {
  TempDir dir;
  const RunResult r = run("sh " ANIM_SOURCE_DIR "/pipelines/reach-while-walking.sh " ANIM_SOURCE_DIR
                          "/samples/walker.gltf mixed.glb posed.glb",
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RunResult info = run("anim-info mixed.glb", dir.path());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto mixed = nlohmann::json::parse(info.out);
  ASSERT_EQ(mixed["animations"].size(), 4u);  // Walk, Wave, Reach, walk_reach
  EXPECT_EQ(mixed["animations"][2]["name"], "Reach");
  EXPECT_EQ(mixed["animations"][3]["name"], "walk_reach");
  EXPECT_NEAR(mixed["animations"][3]["duration_s"].get<double>(), 2.0, 1e-6);
  const RunResult posed = run("anim-info posed.glb", dir.path());
  ASSERT_EQ(posed.exit_code, 0) << posed.err;
  EXPECT_TRUE(nlohmann::json::parse(posed.out)["skins"].empty()) << "the baked mesh has no skin left";
  EXPECT_TRUE(validates(dir.path(), {"mixed.glb", "posed.glb"}));
}

TEST(Pipeline, DemoPrintsWhereTheOutputWent) {
  TempDir dir;
  const RunResult r = run("sh " ANIM_SOURCE_DIR "/pipelines/demo.sh " ANIM_BIN_DIR " demo-out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("output: demo-out/walker-slow.glb"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "demo-out/walker-slow.glb"));
  EXPECT_NE(r.out.find("preview: demo-out/walker-reach.png"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "demo-out/walker-reach.png"));
}

}  // namespace
}  // namespace anim::test
