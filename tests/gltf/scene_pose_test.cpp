// Tests for libanim/gltf/scene_pose: the scene at an instant and the morph weights in effect.
#include "libanim/gltf/scene_pose.h"

#include <vector>

#include <gtest/gtest.h>

#include "gltf/gltf_builder.h"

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

}  // namespace
}  // namespace anim
