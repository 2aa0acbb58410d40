// anim-import against a reference reader: three.js's own BVHLoader (tests/reference/threejs_bvh.mjs)
// reads each generated file, and three.js's AnimationMixer (tests/reference/threejs_mix.mjs) plays
// what anim-import made of it; every joint's world position at every frame agrees within 1e-5 of the
// skeleton's size.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "samples/bvh_sample.h"
#include "support/run.h"

namespace anim::test {
namespace {

constexpr double kThreeJsTolerance = 1e-5;  // of the skeleton's size: three.js plays in float32

nlohmann::json node_script(const TempDir& dir, const std::string& args) {
  const RunResult r = run("node " ANIM_SOURCE_DIR "/tests/reference/" + args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

struct Difference {
  double max = 0, size = 0;
  std::size_t samples = 0, nodes = 0;
};

// Joint by joint (every joint of `reference` must be in `other`), frame by frame.
Difference compare(const nlohmann::json& reference, const nlohmann::json& other) {
  Difference d;
  if (!reference.contains("nodes") || !other.contains("nodes")) return d;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& [name, positions] : reference["nodes"].items()) {
    EXPECT_TRUE(other["nodes"].contains(name)) << name;
    if (!other["nodes"].contains(name)) continue;
    ++d.nodes;
    const auto& mine = other["nodes"][name];
    EXPECT_EQ(mine.size(), positions.size()) << name;
    for (std::size_t k = 0; k < positions.size() && k < mine.size(); ++k) {
      const glm::dvec3 a(positions[k][0].get<double>(), positions[k][1].get<double>(), positions[k][2].get<double>());
      const glm::dvec3 b(mine[k][0].get<double>(), mine[k][1].get<double>(), mine[k][2].get<double>());
      lo = glm::min(lo, a);
      hi = glm::max(hi, a);
      d.max = std::max(d.max, glm::length(a - b));
      ++d.samples;
    }
  }
  d.size = glm::length(hi - lo);
  return d;
}

// The file as three.js's BVHLoader reads it, and anim-import's output as three.js plays it at the
// same frames.
Difference against_three(const TempDir& dir, const std::string& bvh, std::size_t frames, double frame_time_s) {
  const RunResult import = run("anim-import --scale 1 " + bvh + " -o imported.glb", dir.path());
  EXPECT_EQ(import.exit_code, 0) << import.err;
  EXPECT_TRUE(validates(dir.path(), {"imported.glb"}));
  const nlohmann::json reference = node_script(dir, "threejs_bvh.mjs " + bvh);
  // Sampled 2e-7 of the time early: three.js switches a LoopOnce action off at its exact
  // end, and the float32 last key (the clip's end) can round below the double (frames - 1) * T.
  char spec[256];
  std::snprintf(spec, sizeof spec,
                R"({"duration": %.17g, "fps": %.17g, "layers": [{"animation": 0, "mode": "action"}]})",
                static_cast<double>(frames - 1) * frame_time_s, (1.0 + 2e-7) / frame_time_s);
  write_file_text(dir / "spec.json", spec);
  const nlohmann::json played = node_script(dir, "threejs_mix.mjs imported.glb spec.json");
  EXPECT_EQ(played.value("times", nlohmann::json::array()).size(), frames);
  return compare(reference, played);
}

// Every channel order (one per joint in turn), position channels on inner joints (alone, among the
// rotations, partial), with CRLF and tabs in one of the files.
samples::BvhSpec orders_spec(std::size_t joints, std::size_t frames, double fps, bool crlf_tabs) {
  samples::BvhSpec spec = samples::chain_take(joints, frames, fps, 1);
  const char* orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  for (std::size_t j = 0; j < spec.joints.size(); ++j) {
    auto& channels = spec.joints[j].channels;
    const bool root = j == 0;
    channels.clear();
    if (root) channels = {"Xposition", "Yposition", "Zposition"};
    for (int i = 0; i < 3; ++i) channels.push_back(std::string(1, orders[j % 6][i]) + "rotation");
    if (!root && j % 3 == 0) channels.insert(channels.begin() + 1, "Yposition");
    if (!root && j % 4 == 1) channels.insert(channels.begin(), {"Zposition", "Xposition"});
    spec.joints[j].sway = glm::dvec3(0.05, 0.04, 0.03);
    spec.joints[j].swing_deg = glm::dvec3(70, 110, 50) * (0.5 + 0.1 * static_cast<double>(j % 5));
  }
  spec.crlf = spec.tabs = crlf_tabs;
  return spec;
}

TEST(ImportReference, ThreeJsBvhLoaderGivesTheSameWorldPositionsOnGeneratedFiles) {
  struct Case {
    const char* name;
    samples::BvhSpec spec;
  };
  const std::vector<Case> cases = {{"orders.bvh", orders_spec(25, 120, 30, false)},
                                   {"orders-crlf-tabs.bvh", orders_spec(13, 97, 120, true)},
                                   {"chain-cm.bvh", samples::chain_take(30, 60, 60, 100)}};
  for (const Case& c : cases) {
    TempDir dir;
    write_file_text(dir / c.name, samples::write_bvh(c.spec));
    const Difference d = against_three(dir, c.name, c.spec.frames, c.spec.frame_time_s);
    EXPECT_GE(d.nodes, c.spec.joints.size()) << c.name;
    EXPECT_EQ(d.samples, d.nodes * c.spec.frames) << c.name;
    EXPECT_GT(d.size, 0.5) << c.name;
    EXPECT_LE(d.max, kThreeJsTolerance * d.size) << c.name << ": " << d.max << " of " << d.size;
    std::printf("%s: %zu joints x %zu frames, largest difference %.3g of size %.3g (%.2g)\n", c.name, d.nodes,
                c.spec.frames, d.max, d.size, d.max / d.size);
  }
}

// A real take: CMU's 131_01 (tests/reference/cmu/README.md), 120 frames at 120 fps, two channel
// orders in one file (ZYX on the legs and spine, ZXY on the arms), zero-length joints, End Sites.
TEST(ImportReference, ThreeJsBvhLoaderGivesTheSameWorldPositionsOnARealCmuTake) {
  TempDir dir;
  fs::copy_file(ANIM_SOURCE_DIR "/tests/reference/cmu/131_01-walk.bvh", dir / "walk.bvh");
  const Difference d = against_three(dir, "walk.bvh", 120, 0.0083333);
  EXPECT_EQ(d.nodes, 38u);  // 31 joints and 7 End Sites
  EXPECT_EQ(d.samples, 38u * 120);
  EXPECT_LE(d.max, kThreeJsTolerance * d.size) << d.max << " of " << d.size;
  std::printf("131_01-walk.bvh: largest difference %.3g of size %.3g (%.2g)\n", d.max, d.size, d.max / d.size);
  // Without --scale: CMU's units, said on stderr.
  const RunResult r = run("anim-import walk.bvh -o metres.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("taken as the CMU database's units (--scale 0.0564444)"), std::string::npos) << r.err;
}

TEST(ImportReference, ThreeJsBvhLoaderGivesTheSameWorldPositionsOnTheSampleTake) {
  TempDir dir;
  fs::copy_file(ANIM_SOURCE_DIR "/samples/mocap.bvh", dir / "mocap.bvh");
  const Difference d = against_three(dir, "mocap.bvh", 90, 1.0 / 30.0);
  EXPECT_EQ(d.nodes, 26u);
  EXPECT_LE(d.max, kThreeJsTolerance * d.size) << d.max << " of " << d.size;
  std::printf("mocap.bvh: largest difference %.3g of size %.3g (%.2g)\n", d.max, d.size, d.max / d.size);
}

}  // namespace
}  // namespace anim::test
