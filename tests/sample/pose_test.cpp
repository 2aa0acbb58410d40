// Whole-document poses: apply_clip over a rest pose, and world matrices in any node order.
#include <cmath>

#include <gtest/gtest.h>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/sample/pose.h"
#include "support/assets.h"
#include "support/near.h"

namespace anim::test {
namespace {

Track linear_vec3(std::vector<float> times, std::vector<float> values) {
  Track t;
  t.width = 3;
  t.times = std::move(times);
  t.values = std::move(values);
  return t;
}

TEST(Pose, ApplyClipOverwritesOnlyAnimatedPaths) {
  Pose pose;
  pose.local.resize(2);
  pose.local[0].scale = glm::vec3(2.0f);
  pose.local[1].translation = glm::vec3(5, 5, 5);
  Clip clip;
  clip.tracks.push_back(linear_vec3({0, 1}, {0, 0, 0, 1, 2, 3}));
  clip.channels.push_back({0, 0, TrackPath::kTranslation, -1});
  apply_clip(clip, 0.5f, pose);
  EXPECT_TRUE(vec_near(pose.local[0].translation, glm::vec3(0.5f, 1.0f, 1.5f), kPositionTolerance_m));
  EXPECT_TRUE(vec_near(pose.local[0].scale, glm::vec3(2.0f), kPositionTolerance_m)) << "scale not animated";
  EXPECT_TRUE(vec_near(pose.local[1].translation, glm::vec3(5, 5, 5), kPositionTolerance_m)) << "node 1 not animated";
}

TEST(Pose, RotationIsReadInGltfOrder) {
  Pose pose;
  pose.local.resize(1);
  Track r;
  r.width = 4;
  r.kind = ValueKind::kQuaternion;
  r.times = {0};
  r.values = {0, 0.70710678f, 0, 0.70710678f};  // x, y, z, w: 90 degrees about Y
  Clip clip;
  clip.tracks.push_back(r);
  clip.channels.push_back({0, 0, TrackPath::kRotation, -1});
  apply_clip(clip, 0.0f, pose);
  EXPECT_TRUE(quat_equal_up_to_sign(pose.local[0].rotation, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0)),
                                    kUnitTolerance));
}

TEST(Pose, WeightsChannelSetsMorphWeights) {
  Pose pose;
  pose.local.resize(1);
  Track w;
  w.width = 2;
  w.times = {0, 1};
  w.values = {0, 1, 1, 0};
  Clip clip;
  clip.tracks.push_back(w);
  clip.channels.push_back({0, 0, TrackPath::kWeights, -1});
  apply_clip(clip, 0.25f, pose);
  ASSERT_EQ(pose.weights.size(), 1u);
  ASSERT_EQ(pose.weights[0].size(), 2u);
  EXPECT_NEAR(pose.weights[0][0], 0.25f, 1e-6);
  EXPECT_NEAR(pose.weights[0][1], 0.75f, 1e-6);
}

TEST(Pose, RestPosePlusClipMatchesTheAssetsKeys) {
  const Document doc = load_asset(asset("RiggedSimple/glTF-Binary/RiggedSimple.glb"));
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree.has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  Pose pose = rest_pose(*tree);
  const Track& rotation = clip->tracks[clip->channels[1].track];
  apply_clip(*clip, rotation.times[10], pose);
  const float* key = rotation.key_value(10);
  EXPECT_TRUE(quat_equal_up_to_sign(pose.local[4].rotation, glm::quat(key[3], key[0], key[1], key[2]), kUnitTolerance));
  // Unanimated nodes keep their rest transform.
  EXPECT_TRUE(mat_near(to_matrix(pose.local[3]), tree->local_matrix[3], kLooseTolerance));
  std::vector<glm::mat4> world;
  local_to_world(tree->parents, rest_pose(*tree).local, world);
  const auto expected = world_matrices(*tree);
  for (std::size_t i = 0; i < world.size(); ++i) EXPECT_TRUE(mat_near(world[i], expected[i], kLooseTolerance)) << i;
}

}  // namespace
}  // namespace anim::test
