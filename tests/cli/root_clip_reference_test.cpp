// anim-root and anim-clip against a reference player: three.js's AnimationMixer
// (tests/reference/threejs_mix.mjs) plays each output as it plays the original over the same instants.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "support/run.h"

namespace anim::test {
namespace {

const char* const kTake = ANIM_SOURCE_DIR "/samples/walker_take.gltf";

// three.js's world positions of every node of `file` playing one layer (animation, mode, start).
nlohmann::json played(const TempDir& dir, const std::string& file, const std::string& animation, const char* mode,
                      double start) {
  write_file_text(dir / "spec.json", R"({"duration": 5.5, "fps": 24, "layers": [{"animation": ")" + animation +
                                         R"(", "mode": ")" + mode + R"(", "weight": 1, "start": )" +
                                         std::to_string(start) + "}]}");
  const RunResult r =
      run("node " ANIM_SOURCE_DIR "/tests/reference/threejs_mix.mjs " + file + " spec.json", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

struct Difference {
  double max = 0;   // largest distance between a node's positions in the two
  double size = 0;  // diagonal of the box around the original's positions
  int samples = 0;
};

// Over the instants in [from, to): every node of `a` also in `b`, by name.
Difference compare(const nlohmann::json& a, const nlohmann::json& b, double from, double to) {
  Difference d;
  if (!a.contains("times") || !b.contains("times")) return d;
  glm::dvec3 lo(1e30), hi(-1e30);
  for (std::size_t k = 0; k < a["times"].size(); ++k) {
    const double t = a["times"][k].get<double>();
    if (t < from - 1e-9 || t >= to - 1e-9) continue;
    ++d.samples;
    for (const auto& [name, positions] : a["nodes"].items()) {
      if (!b["nodes"].contains(name)) continue;
      const auto& p = positions[k];
      const auto& q = b["nodes"][name][k];
      const glm::dvec3 pa(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      const glm::dvec3 pb(q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
      lo = glm::min(lo, pa);
      hi = glm::max(hi, pa);
      d.max = std::max(d.max, glm::length(pa - pb));
    }
  }
  d.size = glm::length(hi - lo);
  return d;
}

constexpr double kThreeJsTolerance = 1e-5;  // of the model's size: three.js plays in float32

TEST(RootClipReference, ThreeJsPlaysRootMotionAsTheOriginal) {
  TempDir dir;
  fs::copy_file(kTake, dir / "take.gltf");
  ASSERT_EQ(run("anim-root --extract take.gltf -o extract.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-root --extract --yaw --axes xyz take.gltf -o yaw.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-root --bake yaw.glb -o bake.glb", dir.path()).exit_code, 0);
  const auto original = played(dir, "take.gltf", "Take", "action", 0);
  for (const char* file : {"extract.glb", "yaw.glb", "bake.glb"}) {
    const Difference d = compare(original, played(dir, file, "Take", "action", 0), 0, 5.5);
    EXPECT_GT(d.samples, 100) << file;
    EXPECT_LE(d.max, kThreeJsTolerance * d.size) << file << ": " << d.max << " of " << d.size;
  }
}

TEST(RootClipReference, ThreeJsPlaysEachClipAsTheTakeOverItsRange) {
  TempDir dir;
  fs::copy_file(kTake, dir / "take.gltf");
  const RunResult cut =
      run("anim-clip -v --find-loop Walk=1:4 --clip Wave=4:5.5 --clip Odd=0.5:2.25,cycle take.gltf "
          "-o clips.glb",
          dir.path());
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  // The loop's range, from -v: "cut 'Walk' (cycle, #2): FROM s to TO s".
  const std::size_t at = cut.err.find("cut 'Walk' (cycle, #2): ");
  ASSERT_NE(at, std::string::npos) << cut.err;
  const double loop_from = std::stod(cut.err.substr(at + 24));
  const auto original = played(dir, "take.gltf", "Take", "action", 0);
  struct Case {
    const char* name;
    const char* mode;
    double from, to;
  };
  // The loop is compared up to its closing step (1/30 s before its end), where it blends back.
  for (const Case& c : {Case{"Wave", "action", 4.0, 5.5}, Case{"Odd", "cycle", 0.5, 2.25},
                        Case{"Walk", "cycle", loop_from, loop_from + 1.0 - 1.0 / 30.0}}) {
    const Difference d = compare(original, played(dir, "clips.glb", c.name, c.mode, c.from), c.from, c.to);
    EXPECT_GT(d.samples, 10) << c.name;
    EXPECT_LE(d.max, kThreeJsTolerance * d.size) << c.name << ": " << d.max << " of " << d.size;
  }
}

}  // namespace
}  // namespace anim::test
