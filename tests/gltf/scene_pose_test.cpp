// Tests for libanim/gltf/scene_pose: the scene at an instant, ScenePoser against it bit for bit, and
// the morph weights in effect.
#include "libanim/gltf/scene_pose.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "support/assets.h"
#include "support/gltf_builder.h"
#include "support/tracks.h"

namespace anim {
namespace {

using test::fails_with;

Document weights_doc() {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}},
                  {"nodes", Json::array({Json{{"mesh", 0}, {"weights", {0.25, 0.5}}}, Json{{"mesh", 0}}})},
                  {"meshes", Json::array({Json{{"weights", {1.0, 2.0}}, {"primitives", Json::array()}}})}};
  return doc;
}

TEST(MorphWeightsAt, AnimatedThenNodeThenMeshWeights) {
  const Document doc = weights_doc();
  Pose pose;
  pose.weights.resize(2);
  EXPECT_EQ(*morph_weights_at(doc, pose, 0, 0, 3), (std::vector<float>{0.25f, 0.5f, 0.0f}));
  EXPECT_EQ(*morph_weights_at(doc, pose, 1, 0, 2), (std::vector<float>{1.0f, 2.0f}));
  pose.weights[1] = {7.0f};
  EXPECT_EQ(*morph_weights_at(doc, pose, 1, 0, 2), (std::vector<float>{7.0f, 0.0f})) << "an animated value wins";
}

TEST(MorphWeightsAt, AStoredWeightBeyondFloatIsBadInput) {
  Document doc = weights_doc();
  doc.json["nodes"][0]["weights"][1] = 1e300;
  EXPECT_TRUE(fails_with(morph_weights_at(doc, Pose{}, 0, 0, 2), ErrorCode::kBadInput, "/nodes/0/weights/1",
                         "a morph weight must be a finite number"));
  doc.json["meshes"][0]["weights"][0] = "heavy";
  EXPECT_TRUE(fails_with(morph_weights_at(doc, Pose{}, 1, 0, 2), ErrorCode::kBadInput, "/meshes/0/weights/0",
                         "a morph weight must be a finite number"));
}

TEST(PoseScene, WithoutAClipIsTheRestPose) {
  Document doc;
  doc.json = Json{
      {"asset", {{"version", "2.0"}}},
      {"nodes", Json::array({Json{{"translation", {1, 2, 3}}, {"children", {1}}}, Json{{"translation", {0, 1, 0}}}})}};
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  const ScenePose p = pose_scene(*tree, nullptr, 0.0f);
  ASSERT_EQ(p.world.size(), 2u);
  EXPECT_EQ(p.world[1][3], glm::vec4(1, 3, 3, 1));
  EXPECT_EQ(p.pose.local.size(), 2u);
}

// Equal to the bit (-0 differs from +0, NaN payloads count), or the first difference.
::testing::AssertionResult same_bits(const ScenePose& expected, const ScenePose& actual) {
  if (expected.world.size() != actual.world.size()) return ::testing::AssertionFailure() << "node counts differ";
  for (std::size_t n = 0; n < expected.world.size(); ++n)
    if (std::memcmp(&expected.world[n], &actual.world[n], sizeof(glm::mat4)) != 0)
      return ::testing::AssertionFailure() << "node " << n << " world matrix";
  if (expected.pose.local.size() != actual.pose.local.size() ||
      std::memcmp(expected.pose.local.data(), actual.pose.local.data(),
                  expected.pose.local.size() * sizeof(Transform)) != 0)
    return ::testing::AssertionFailure() << "local transforms";
  if (expected.pose.weights != actual.pose.weights) return ::testing::AssertionFailure() << "weights";
  return ::testing::AssertionSuccess();
}

// A player's and an editor's instants: a 60 Hz run past both ends, every key time, a run backwards,
// random seeks, and non-finite times.
std::vector<float> probe_times(const Clip& clip) {
  std::vector<float> times;
  const float start = clip.start_s(), end = clip.end_s();
  for (float t = start - 0.1f; t <= end + 0.1f; t += 1.0f / 60.0f) times.push_back(t);
  for (const Track& track : clip.tracks) times.insert(times.end(), track.times.begin(), track.times.end());
  for (float t = end; t >= start; t -= 1.0f / 24.0f) times.push_back(t);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> seek(start - 0.2f, end + 0.2f);
  for (int i = 0; i < 50; ++i) times.push_back(seek(rng));
  times.insert(times.end(), {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()});
  return times;
}

void expect_poser_equals_pose_scene(const NodeTree& tree, const Clip& clip, const std::string& what) {
  ScenePoser poser(tree, clip);
  for (const float t : probe_times(clip))
    ASSERT_TRUE(same_bits(pose_scene(tree, &clip, t), poser.at(t))) << what << " at t=" << t;
}

// Nodes numbered children first, a matrix node, an unanimated node between animated ones, an
// unanimated branch, a CUBICSPLINE track, a weights channel and two channels on one path.
TEST(ScenePoser, EqualsPoseSceneBitForBitOnABuiltRig) {
  Document doc;
  const Json matrix = {1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0.5, 0.25, 0, 1};
  doc.json = Json{{"asset", {{"version", "2.0"}}},
                  {"nodes", Json::array({Json{{"translation", {0, 1, 0}}},                  // 0: leaf of 2
                                         Json{{"children", {2, 4}}, {"matrix", matrix}},    // 1: root, never animated
                                         Json{{"children", {0, 3}}, {"scale", {2, 2, 2}}},  // 2: animated
                                         Json{{"translation", {1, 0, 0}}},                  // 3: unanimated child of 2
                                         Json{{"translation", {0, 0, 3}}, {"children", {5}}},  // 4: unanimated branch
                                         Json{{"mesh", 0}}})},                                 // 5: weights only
                  {"meshes", Json::array({Json{{"primitives", Json::array()}}})}};
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  std::mt19937 rng(3);
  Clip clip;
  clip.tracks.push_back(random_track(rng, Interpolation::kLinear, ValueKind::kQuaternion, 12));
  clip.tracks.push_back(random_track(rng, Interpolation::kCubicSpline, ValueKind::kVector, 9));
  clip.tracks.push_back(random_track(rng, Interpolation::kStep, ValueKind::kVector, 7));
  clip.tracks.push_back(make(Interpolation::kLinear, ValueKind::kVector, 2, {0.0f, 1.0f}, {0, 1, 1, 0}));
  clip.tracks.push_back(random_track(rng, Interpolation::kLinear, ValueKind::kQuaternion, 5, 0.5f));
  clip.channels = {{0, 2, TrackPath::kRotation, 0},
                   {1, 0, TrackPath::kTranslation, 1},
                   {2, 2, TrackPath::kScale, 2},
                   {3, 5, TrackPath::kWeights, 3},
                   {4, 2, TrackPath::kRotation, 4}};
  expect_poser_equals_pose_scene(*tree, clip, "built rig");
  ScenePoser poser(*tree, clip);
  EXPECT_EQ(poser.moving(), (std::vector<int>{2, 0, 3})) << "parents first; the branch and the root stay";
}

TEST(ScenePoser, EqualsPoseSceneBitForBitOnSharedAssets) {
  for (const char* path : {"Fox/glTF-Binary/Fox.glb", "CesiumMan/glTF-Binary/CesiumMan.glb",
                           "RecursiveSkeletons/glTF-Binary/RecursiveSkeletons.glb",
                           "InterpolationTest/glTF-Binary/InterpolationTest.glb"}) {
    const Document doc = test::load_asset(test::asset(path));
    auto tree = read_node_tree(doc);
    ASSERT_TRUE(tree) << path;
    for (int a = 0; a < static_cast<int>(doc.json["animations"].size()); ++a) {
      auto clip = read_clip(doc, a);
      ASSERT_TRUE(clip) << path;
      expect_poser_equals_pose_scene(*tree, *clip, std::string(path) + " animation " + std::to_string(a));
    }
  }
}

}  // namespace
}  // namespace anim
