// anim-mix against a reference player: three.js's AnimationMixer (tests/reference/threejs_mix.mjs)
// playing the same layers. Joint world positions must agree within 1e-4 of the model's size wherever
// the two define blending alike; where they differ (overlapping rotations: three.js chains slerps
// in play order, anim-mix takes the normalised weighted sum, which does not depend on layer order)
// the measured difference is bounded and reported.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

struct Comparison {
  double max_difference = 0;  // in the file's units
  double model_size = 0;      // diagonal of the joints' bounding box over the compared times
};

Comparison compare(const std::string& file, const std::string& spec_json) {
  TempDir dir;
  write_file_text(dir / "spec.json", spec_json);
  const RunResult mixed = run("anim-mix --name mixed --spec spec.json " + file + " -o out.glb", dir.path());
  EXPECT_EQ(mixed.exit_code, 0) << mixed.err;
  const RunResult ref =
      run("node " ANIM_SOURCE_DIR "/tests/reference/threejs_mix.mjs " + file + " spec.json", dir.path());
  EXPECT_EQ(ref.exit_code, 0) << ref.err;
  Comparison result;
  if (mixed.exit_code != 0 || ref.exit_code != 0) return result;
  const auto reference = nlohmann::json::parse(ref.out);

  const Document doc = load_asset(dir / "out.glb");
  auto tree = read_node_tree(doc);
  auto index = find_animation(doc, "mixed");
  EXPECT_TRUE(tree && index);
  auto clip = read_clip(doc, *index);
  EXPECT_TRUE(clip.has_value());
  glm::vec3 lo(1e30f), hi(-1e30f);
  const auto& times = reference["times"];
  for (std::size_t k = 0; k < times.size(); ++k) {
    Pose pose = rest_pose(*tree);
    apply_clip(*clip, times[k].get<float>(), pose);
    std::vector<glm::mat4> world;
    local_to_world(tree->parents, pose.local, world);
    for (std::size_t n = 0; n < world.size(); ++n) {
      const std::string name = node_name(doc, static_cast<int>(n));
      if (name.empty() || !reference["nodes"].contains(name)) continue;
      const auto& p = reference["nodes"][name][k];
      const glm::vec3 ours(world[n][3]);
      const glm::vec3 theirs(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
      lo = glm::min(lo, theirs);
      hi = glm::max(hi, theirs);
      result.max_difference = std::max(result.max_difference, static_cast<double>(glm::length(ours - theirs)));
    }
  }
  result.model_size = glm::length(hi - lo);
  return result;
}

const std::string kFox = ANIM_ASSETS_DIR "/Fox/glTF-Binary/Fox.glb";
const std::string kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";

TEST(MixReference, SingleCyclesMatchThreeJs) {
  for (const char* anim : {"Survey", "Walk", "Run"}) {
    const auto c = compare(kFox, std::string(R"({"duration": 4, "fps": 30, "layers": [{"animation": ")") + anim +
                                     R"(", "mode": "cycle"}]})");
    EXPECT_LT(c.max_difference, 1e-4 * c.model_size) << anim << ": " << c.max_difference << " of " << c.model_size;
  }
}

TEST(MixReference, FadedActionsSpeedsAndStartsMatchThreeJs) {
  // One layer at a time on each joint: the rest-pose blend while fading is where the rules meet.
  const auto c = compare(kWalker, R"({"duration": 3, "fps": 30, "layers": [
      {"animation": "Wave", "mode": "action", "weight": 1, "start": 0.4, "fade_in": 0.5, "fade_out": 0.4, "speed": 0.8}]})");
  EXPECT_LT(c.max_difference, 1e-4 * c.model_size) << c.max_difference << " of " << c.model_size;
  const auto fox = compare(kFox, R"({"duration": 3, "fps": 30, "layers": [
      {"animation": "Run", "mode": "cycle", "weight": 0.6, "start": 0.2, "fade_in": 0.7, "speed": 1.3}]})");
  EXPECT_LT(fox.max_difference, 1e-4 * fox.model_size) << fox.max_difference << " of " << fox.model_size;
}

TEST(MixReference, OverlappingLayersDifferOnlyByTheRotationAverage) {
  const auto c = compare(kFox, R"({"duration": 2.5, "fps": 30, "layers": [
      {"animation": "Walk", "mode": "cycle", "weight": 1},
      {"animation": "Run", "mode": "action", "weight": 4, "start": 0.5, "fade_in": 0.25, "fade_out": 0.3}]})");
  // Chained slerp and normalised sum agree to second order in the angle between the layers; on Fox's
  // walk and run that stays within 1% of the model's size (measured: see docs/mixing.md).
  EXPECT_LT(c.max_difference, 1e-2 * c.model_size) << c.max_difference << " of " << c.model_size;
  std::printf("[ measured ] Fox Walk+Run overlap: max joint difference %.3g (model size %.3g, ratio %.2g)\n",
              c.max_difference, c.model_size, c.max_difference / c.model_size);
}

}  // namespace
}  // namespace anim::test
