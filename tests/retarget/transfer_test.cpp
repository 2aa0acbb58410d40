// The world-space transfer: rig frames and their snapping, bone axes that differ, rest alignment.
#include "libanim/retarget/transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/quaternion.hpp>

#include "libanim/fk/local_to_world.h"

namespace anim {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

TEST(RigFrame, GltfFacingIsTheIdentityAndATurnedRigSnaps) {
  const auto frame = rig_frame({0, 1, 0}, {0, 1.6f, 0}, {0.1f, 0.95f, 0}, {-0.1f, 0.95f, 0}, std::nullopt);
  ASSERT_TRUE(frame.has_value());
  EXPECT_TRUE(frame->snapped);
  EXPECT_NEAR(std::fabs(frame->rotation.w), 1.0, 1e-12);
  // Turned 179.4 degrees about up, as real rigs measure: snapped to the half turn, and the 0.6 said.
  const double a = 179.4 * kPi / 180.0;
  const glm::vec3 left(static_cast<float>(0.1 * std::cos(a)), 0.95f, static_cast<float>(-0.1 * std::sin(a)));
  const auto turned = rig_frame({0, 1, 0}, {0, 1.6f, 0}, left, {-left.x, 0.95f, -left.z}, std::nullopt);
  ASSERT_TRUE(turned.has_value());
  EXPECT_TRUE(turned->snapped);
  EXPECT_NEAR(turned->snap_deg, 0.6, 1e-3);
  const glm::dvec3 forward = turned->rotation * glm::dvec3(0, 0, 1);
  EXPECT_NEAR(forward.z, -1.0, 1e-12);
  // 30 degrees off every axis: used as measured.
  const double b = 30.0 * kPi / 180.0;
  const glm::vec3 l30(static_cast<float>(0.1 * std::cos(b)), 0.95f, static_cast<float>(-0.1 * std::sin(b)));
  const auto skew = rig_frame({0, 1, 0}, {0, 1.6f, 0}, l30, {-l30.x, 0.95f, -l30.z}, std::nullopt);
  ASSERT_TRUE(skew.has_value());
  EXPECT_FALSE(skew->snapped);
  EXPECT_NEAR(skew->snap_deg, 30.0, 1e-3);
}

TEST(RigFrame, AGivenForwardWinsAndDegenerateRigsHaveNone) {
  const auto given = rig_frame({0, 1, 0}, {0, 1.6f, 0}, {0, 0.95f, 0}, {0, 0.95f, 0}, glm::vec3(1, 0, 0));
  ASSERT_TRUE(given.has_value());
  EXPECT_NEAR((given->rotation * glm::dvec3(0, 0, 1)).x, 1.0, 1e-12);
  EXPECT_FALSE(rig_frame({0, 1, 0}, {0, 1, 0}, {1, 1, 0}, {-1, 1, 0}, std::nullopt).has_value());       // head at hips
  EXPECT_FALSE(rig_frame({0, 1, 0}, {0, 2, 0}, {0, 0.5f, 0}, {0, 0.9f, 0}, std::nullopt).has_value());  // thighs on up
  EXPECT_FALSE(rig_frame({0, 1, 0}, {0, 2, 0}, {1, 1, 0}, {-1, 1, 0}, glm::vec3(0, 1, 0)).has_value());
}

// A chain of joints 0 (root, the hips) .. n-1 with local transforms; world matrices by FK.
struct Chain {
  std::vector<int> parents;
  std::vector<Transform> local;
  std::vector<glm::mat4> world() const {
    std::vector<glm::mat4> w;
    local_to_world(parents, local, w);
    return w;
  }
};

Chain make_chain(std::mt19937& rng, int n) {
  Chain c;
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int j = 0; j < n; ++j) {
    c.parents.push_back(j - 1);
    Transform t;
    t.translation = j == 0 ? glm::vec3(0, 1, 0) : glm::vec3(u(rng), 0.3f + u(rng), u(rng));
    t.rotation = random_rotation(rng);
    c.local.push_back(t);
  }
  return c;
}

// The same chain, every joint's frame turned by q[j] (children and animation compensated): the same
// world positions, other local rotations.
Chain turn_frames(const Chain& c, const std::vector<glm::quat>& q) {
  Chain out = c;
  for (std::size_t j = 0; j < c.local.size(); ++j) {
    const glm::quat parent = j == 0 ? glm::quat(1, 0, 0, 0) : q[j - 1];
    out.local[j].rotation = glm::inverse(parent) * c.local[j].rotation * q[j];
    out.local[j].translation = glm::inverse(parent) * c.local[j].translation;
  }
  return out;
}

TransferSetup setup_for(const Chain& target, const std::vector<glm::mat4>& target_rest,
                        const std::vector<glm::mat4>& source_rest, bool align) {
  TransferSetup s;
  s.target_parents = target.parents;
  s.target_local = target.local;
  s.target_rest_world = target_rest;
  s.source_rest_world = source_rest;
  const int n = static_cast<int>(target.parents.size());
  for (int j = 0; j < n; ++j) s.bones.push_back({j, j, j + 1 < n ? j + 1 : -1, j + 1 < n ? j + 1 : -1});
  s.target_hips = 0;
  s.source_hips = 0;
  s.align_rest = align;
  s.all_translations = true;
  return s;
}

TEST(Transfer, OtherBoneAxesGiveTheSameWorldPoseAndALocalCopyDoesNot) {
  std::mt19937 rng(7);
  const Chain source = make_chain(rng, 6);
  std::vector<glm::quat> q;
  for (int j = 0; j < 6; ++j) q.push_back(random_rotation(rng));
  const Chain target = turn_frames(source, q);
  Transfer transfer(setup_for(target, target.world(), source.world(), true));
  double worst = 0, local_copy_worst = 0;
  for (int frame = 0; frame < 20; ++frame) {
    Chain moved = source;
    for (Transform& t : moved.local) t.rotation = glm::normalize(random_rotation(rng) * 0.3f + t.rotation);
    moved.local[0].translation += glm::vec3(0.01f * frame, 0, 0);
    const std::vector<glm::mat4> sw = moved.world();
    std::vector<Transform> local;
    transfer.pose(sw, local);
    Chain copy = target;
    for (std::size_t j = 0; j < local.size(); ++j) copy.local[j].rotation = moved.local[j].rotation;
    const std::vector<glm::mat4> cw = copy.world();
    for (std::size_t j = 0; j < 6; ++j) {
      worst = std::max(
          worst, static_cast<double>(glm::length(glm::vec3(transfer.target_world()[j][3]) - glm::vec3(sw[j][3]))));
      local_copy_worst =
          std::max(local_copy_worst, static_cast<double>(glm::length(glm::vec3(cw[j][3]) - glm::vec3(sw[j][3]))));
    }
    for (std::size_t b = 0; b + 1 < 6; ++b) EXPECT_LT(transfer.direction_difference_deg(b, sw), 1e-3);
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(local_copy_worst, 0.1);  // the test can fail: copying local rotations puts joints elsewhere
}

TEST(Transfer, SwingAlignsRestDirectionsAndNoneDoesNot) {
  // Source: an arm hanging down from a shoulder; target: the same arm held out along +X.
  Chain source{{-1, 0, 1}, {Transform{{0, 1.4f, 0}}, Transform{{0.2f, 0, 0}}, Transform{{0, -0.3f, 0}}}};
  Chain target = source;
  target.local[1].rotation = glm::angleAxis(static_cast<float>(kPi / 2), glm::vec3(0, 0, 1));
  for (const bool align : {true, false}) {
    TransferSetup s = setup_for(target, target.world(), source.world(), align);
    s.all_translations = false;
    Transfer transfer(s);
    EXPECT_NEAR(transfer.swing_deg(1), align ? 90.0 : 0.0, 1e-4);
    std::mt19937 rng(3);
    for (int frame = 0; frame < 10; ++frame) {
      Chain moved = source;
      moved.local[1].rotation = glm::normalize(random_rotation(rng) * 0.5f + glm::quat(1, 0, 0, 0));
      const std::vector<glm::mat4> sw = moved.world();
      std::vector<Transform> local;
      transfer.pose(sw, local);
      if (align) {
        EXPECT_LT(transfer.direction_difference_deg(1, sw), 1e-3);
      } else {
        EXPECT_GT(transfer.direction_difference_deg(1, sw), 45.0);
      }
    }
  }
}

TEST(Transfer, TheHipsTravelIsTurnedIntoTheTargetFrameAndScaled) {
  Chain source{{-1}, {Transform{{0, 1, 0}}}};
  Chain target{{-1}, {Transform{{0, 2, 0}}}};
  TransferSetup s = setup_for(target, target.world(), source.world(), true);
  s.frame = glm::angleAxis(kPi, glm::dvec3(0, 1, 0));  // the target faces -Z
  s.hips_scale = 2.0;
  Transfer transfer(s);
  Chain moved = source;
  moved.local[0].translation = {0.1f, 1.05f, 0.5f};
  std::vector<Transform> local;
  transfer.pose(moved.world(), local);
  EXPECT_NEAR(local[0].translation.x, -0.2f, 1e-6);
  EXPECT_NEAR(local[0].translation.y, 2.1f, 1e-6);
  EXPECT_NEAR(local[0].translation.z, -1.0f, 1e-6);
}

}  // namespace
}  // namespace anim
