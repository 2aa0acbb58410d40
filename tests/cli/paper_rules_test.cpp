// The paper's specific IK choices as ik-solve applies them (docs/paper.md): the chain-length
// estimate and the duration from the largest joint turn at 3 rad/s, read back from the output.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "libanim/gltf/animation_io.h"
#include "libanim/ik/limits.h"
#include "libanim/math/quat.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

// Base -> A -> B -> C -> Tip, bones of length 1 straight up +Y from the origin, no animation.
std::string straight_chain() {
  nlohmann::ordered_json j = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", {0}}}}}};
  const char* names[] = {"Base", "A", "B", "C", "Tip"};
  for (int i = 0; i < 5; ++i) {
    nlohmann::ordered_json n = {{"name", names[i]}};
    if (i > 0) n["translation"] = {0, 1, 0};
    if (i < 4) n["children"] = {i + 1};
    j["nodes"].push_back(n);
  }
  return j.dump();
}

struct Solved {
  nlohmann::json report;
  Document doc;
};

Solved solve(const TempDir& dir, const std::string& args) {
  write_file_text(dir / "chain.gltf", straight_chain());
  const RunResult r = run("ik-solve chain.gltf -o out.gltf --effector Tip --report report.json " + args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return {nlohmann::json::parse(read_file_text(dir / "report.json")), load_asset(dir / "out.gltf")};
}

TEST(PaperRules, ChainLengthIsTheFewestBonesLongerThanTheTargetsDistanceFromTheirBase) {
  TempDir dir;
  // Tip at (0,4,0). 1 bone (from C at y=3): 1 < |(1.2,2.5) - (0,3)| = 1.30; 2 bones (from B at y=2):
  // 2 > 1.30. So the estimate is 2, and that chain (B, C) reaches.
  const Solved two = solve(dir, "--target 1.2,2.5,0 --chain auto");
  EXPECT_EQ(two.report["chain_estimate"], 2);
  EXPECT_EQ(two.report["chain"], (nlohmann::json{"B", "C"}));
  EXPECT_TRUE(two.report["reached"].get<bool>());
  // Nearer the tip the estimate is one bone (1 > |(0.6,3.5) - (0,3)| = 0.78), but one bone only
  // reaches points 1 from C: --chain auto then lengthens it (docs/paper.md: where the tools differ).
  const Solved one = solve(dir, "--target 0.6,3.5,0 --chain auto");
  EXPECT_EQ(one.report["chain_estimate"], 1);
  EXPECT_EQ(one.report["chain"], (nlohmann::json{"B", "C"}));
  EXPECT_TRUE(one.report["reached"].get<bool>());
}

TEST(PaperRules, DurationIsTheLargestJointTurnAtThreeRadiansPerSecond) {
  TempDir dir;
  for (const char* args : {"--target 1.2,2.5,0 --chain 2", "--target 1.5,1.5,0.5 --chain 3"}) {
    SCOPED_TRACE(args);
    const Solved s = solve(dir, args);
    ASSERT_TRUE(s.report["reached"].get<bool>());
    const int index = static_cast<int>(s.doc.json["animations"].size()) - 1;
    auto clip = read_clip(s.doc, index);
    ASSERT_TRUE(clip.has_value());
    double largest_rad = 0;
    for (const Channel& c : clip->channels) {
      if (c.path != TrackPath::kRotation) continue;
      const Track& t = clip->tracks[c.track];
      const float* first = t.key_value(0);
      const float* last = t.key_value(t.key_count() - 1);
      const glm::quat q0(first[3], first[0], first[1], first[2]), q1(last[3], last[0], last[1], last[2]);
      largest_rad = std::max(largest_rad, static_cast<double>(quat_angle_rad(q0, q1)));
    }
    ASSERT_GT(largest_rad, 0.1);
    EXPECT_NEAR(clip->end_s(), largest_rad / 3.0, 1e-5);
    EXPECT_NEAR(s.report["duration_s"].get<double>(), largest_rad / 3.0, 1e-5);
  }
}

}  // namespace
}  // namespace anim::test
