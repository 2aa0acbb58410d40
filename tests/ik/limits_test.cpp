// Euler-box joint limits: decomposition round trip, containment, projection.
#include "libanim/ik/limits.h"
#include "libanim/math/quat.h"

#include <random>

#include <gtest/gtest.h>

#include "support/near.h"

namespace anim {
namespace {

constexpr float kDeg = 3.14159265358979f / 180.0f;

TEST(Limits, EulerRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> xz(-179 * kDeg, 179 * kDeg), y(-89 * kDeg, 89 * kDeg);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 e(xz(rng), y(rng), xz(rng));
    EXPECT_TRUE(test::vec_near(euler_xyz(from_euler_xyz(e)), e, 1e-3f));
  }
  EXPECT_TRUE(
      test::quat_equal_up_to_sign(from_euler_xyz({0.3f, 0, 0}), glm::angleAxis(0.3f, glm::vec3(1, 0, 0)), 1e-6f));
}

TEST(Limits, ProjectionLandsInsideAndKeepsInsideRotations) {
  JointLimit l;
  l.rest = glm::angleAxis(0.5f, glm::normalize(glm::vec3(1, 2, 3)));
  l.min_rad = {-30 * kDeg, -10 * kDeg, 0};
  l.max_rad = {60 * kDeg, 10 * kDeg, 0};
  const glm::quat inside = l.rest * from_euler_xyz({20 * kDeg, 5 * kDeg, 0});
  EXPECT_TRUE(within_limit(l, inside));
  EXPECT_TRUE(test::quat_equal_up_to_sign(project_to_limit(l, inside), inside, 1e-5f));
  std::mt19937 rng(4);
  std::normal_distribution<float> n(0, 1);
  for (int i = 0; i < 500; ++i) {
    const glm::quat q = glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
    const glm::quat p = project_to_limit(l, q);
    EXPECT_TRUE(within_limit(l, p)) << i;
    EXPECT_NEAR(glm::length(p), 1.0f, 1e-5f);
  }
  // A hinge: only X may turn; a turn about Y is taken out entirely.
  const glm::quat about_y = l.rest * glm::angleAxis(40 * kDeg, glm::vec3(0, 1, 0));
  EXPECT_FALSE(within_limit(l, about_y));
  EXPECT_NEAR(quat_angle_rad(l.rest, project_to_limit(l, about_y)), 10 * kDeg, 1e-4f);
}

TEST(Limits, ProjectionTakesTheNearerBoundOnTheCircle) {
  JointLimit l;
  l.min_rad = {-10 * kDeg, 0, 0};
  l.max_rad = {170 * kDeg, 0, 0};
  const glm::vec3 e = euler_xyz(project_to_limit(l, from_euler_xyz({-170 * kDeg, 0, 0})));
  EXPECT_NEAR(e.x, 170 * kDeg, 1e-4f);
}

TEST(Limits, AngleBetween) {
  const glm::quat a = glm::angleAxis(0.2f, glm::vec3(0, 0, 1));
  EXPECT_NEAR(quat_angle_rad(a, glm::angleAxis(0.7f, glm::vec3(0, 0, 1))), 0.5f, 1e-5f);
  EXPECT_NEAR(quat_angle_rad(a, -a), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace anim
