// Unit and fixed-seed property tests for libanim/math/ground: the twist about up, and the ground part of a transform.
#include "libanim/math/ground.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "support/near.h"

namespace anim {
namespace {

using test::kUnitTolerance;
using test::quat_equal_up_to_sign;
using test::vec_near;

constexpr unsigned kSeed = 20261222u;
constexpr int kCases = 1000;
const glm::vec3 kUp{0, 1, 0};

glm::quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  return glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
}

TEST(Ground, TwistOfAPureYawIsItself) {
  const glm::quat yaw = glm::angleAxis(0.7f, kUp);
  EXPECT_TRUE(quat_equal_up_to_sign(twist_about(yaw, kUp), yaw, kUnitTolerance));
  EXPECT_NEAR(twist_angle_rad(twist_about(yaw, kUp), kUp), 0.7, 1e-6);
  EXPECT_NEAR(twist_angle_rad(twist_about(glm::angleAxis(-2.5f, kUp), kUp), kUp), -2.5, 1e-6);
}

TEST(Ground, TwistOfASwingIsTheIdentity) {
  const glm::quat swing = glm::angleAxis(0.9f, glm::vec3(1, 0, 0));
  EXPECT_TRUE(quat_equal_up_to_sign(twist_about(swing, kUp), glm::quat(1, 0, 0, 0), kUnitTolerance));
  // Half a turn about a horizontal axis has no defined twist: the identity, not NaN.
  const glm::quat flip = glm::angleAxis(std::numbers::pi_v<float>, glm::vec3(0, 0, 1));
  EXPECT_TRUE(quat_equal_up_to_sign(twist_about(flip, kUp), glm::quat(1, 0, 0, 0), kUnitTolerance));
}

// Property: q = swing * twist with the swing's axis perpendicular to up, for any rotation and any up.
TEST(Ground, SwingTimesTwistIsTheRotation) {
  std::mt19937 rng(kSeed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (int i = 0; i < kCases; ++i) {
    const glm::quat q = random_rotation(rng);
    const glm::vec3 up = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::quat twist = twist_about(q, up);
    EXPECT_GE(twist.w, 0.0f);
    EXPECT_NEAR(glm::length(twist), 1.0f, kUnitTolerance);
    EXPECT_NEAR(glm::length(glm::cross(glm::vec3(twist.x, twist.y, twist.z), up)), 0.0f, 1e-5f);
    const glm::quat swing = q * glm::inverse(twist);
    EXPECT_NEAR(glm::dot(glm::vec3(swing.x, swing.y, swing.z), up), 0.0f, 1e-5f) << i;
  }
}

TEST(Ground, GroundPartDropsTheUpComponentUnlessAllAxes) {
  Transform t;
  t.translation = {0.5f, 0.98f, 2.0f};
  t.rotation = glm::angleAxis(0.3f, kUp) * glm::angleAxis(0.2f, glm::vec3(1, 0, 0));
  const Transform ground = ground_part(t, kUp, GroundAxes::kGround, GroundYaw::kNo);
  EXPECT_TRUE(vec_near(ground.translation, {0.5f, 0.0f, 2.0f}, 1e-6f));
  EXPECT_TRUE(quat_equal_up_to_sign(ground.rotation, glm::quat(1, 0, 0, 0), kUnitTolerance));
  EXPECT_TRUE(vec_near(ground.scale, glm::vec3(1), 0));
  const Transform all = ground_part(t, kUp, GroundAxes::kAll, GroundYaw::kYes);
  EXPECT_TRUE(vec_near(all.translation, t.translation, 0));
  EXPECT_TRUE(quat_equal_up_to_sign(all.rotation, glm::angleAxis(0.3f, kUp), 1e-5f));
}

// Property: the ground part and the rest compose back to the transform, and with yaw the rest keeps
// no turning about up and no ground travel.
TEST(Ground, GroundPartComposedWithTheRestIsTheTransform) {
  std::mt19937 rng(kSeed + 1);
  std::uniform_real_distribution<float> d(-3.0f, 3.0f);
  for (int i = 0; i < kCases; ++i) {
    Transform t;
    t.translation = {d(rng), d(rng), d(rng)};
    t.rotation = random_rotation(rng);
    const Transform ground = ground_part(t, kUp, GroundAxes::kGround, GroundYaw::kYes);
    const Transform rest = compose(inverse(ground), t);
    const Transform back = compose(ground, rest);
    EXPECT_TRUE(vec_near(back.translation, t.translation, 1e-5f)) << i;
    EXPECT_TRUE(quat_equal_up_to_sign(back.rotation, t.rotation, 1e-5f)) << i;
    EXPECT_NEAR(rest.translation.x, 0.0f, 1e-5f);
    EXPECT_NEAR(rest.translation.z, 0.0f, 1e-5f);
    EXPECT_NEAR(rest.translation.y, t.translation.y, 1e-5f);
    EXPECT_TRUE(quat_equal_up_to_sign(twist_about(rest.rotation, kUp), glm::quat(1, 0, 0, 0), 1e-4f)) << i;
  }
}

}  // namespace
}  // namespace anim
