// Analytic two-bone IK: the end on the target with both lengths kept, the bend in the chain's plane
// (or the given direction for a straight chain), and targets out of reach.
#include "libanim/ik/two_bone.h"

#include <gtest/gtest.h>

#include <random>

namespace anim {
namespace {

struct Chain {
  glm::dvec3 root, joint, end;
};

// The chain after the solution: the end and joint moved as solve_two_bone's comment says.
Chain apply(const Chain& c, const TwoBoneSolution& s) {
  const glm::dvec3 joint = c.root + s.upper * (c.joint - c.root);
  const glm::dvec3 end = joint + s.upper * (s.lower * (c.end - c.joint));
  return {c.root, joint, end};
}

TEST(TwoBoneIk, ReachesEveryTargetInRangeAndKeepsTheLengths) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Chain c{{0, 1, 0}, {u(rng) * 0.1, 0.55, 0.05 + u(rng) * 0.02}, {0, 0.1, u(rng) * 0.05}};
    const double l1 = glm::length(c.joint - c.root), l2 = glm::length(c.end - c.joint);
    glm::dvec3 dir(u(rng), u(rng), u(rng));
    if (glm::length(dir) < 1e-3) continue;
    dir = glm::normalize(dir);
    const double reach = std::fabs(l1 - l2) + (l1 + l2 - std::fabs(l1 - l2)) * (0.05 + 0.9 * (u(rng) + 1) / 2);
    const glm::dvec3 target = c.root + reach * dir;
    const TwoBoneSolution s = solve_two_bone(c.root, c.joint, c.end, target, {0, 0, -1});
    ASSERT_TRUE(s.reached);
    const Chain out = apply(c, s);
    EXPECT_LT(glm::length(out.end - target), 1e-9);
    EXPECT_NEAR(glm::length(out.joint - out.root), l1, 1e-12);
    EXPECT_NEAR(glm::length(out.end - out.joint), l2, 1e-12);
  }
}

TEST(TwoBoneIk, AStraightLegBendsTheGivenWayAndFarTargetsAreSaid) {
  // A straight leg (hip, knee, ankle on one line) asked to shorten: the ankle swings back (-Z), the
  // knee comes forward.
  const Chain leg{{0, 1, 0}, {0, 0.5, 0}, {0, 0, 0}};
  const TwoBoneSolution s = solve_two_bone(leg.root, leg.joint, leg.end, {0, 0.2, 0}, {0, 0, -1});
  ASSERT_TRUE(s.reached);
  const Chain out = apply(leg, s);
  EXPECT_LT(glm::length(out.end - glm::dvec3(0, 0.2, 0)), 1e-9);
  EXPECT_GT(out.joint.z, 0.1);
  // Beyond reach: the chain points at the target, straight, and says it did not reach.
  const TwoBoneSolution far = solve_two_bone(leg.root, leg.joint, leg.end, {0, -2, 0.5}, {0, 0, -1});
  EXPECT_FALSE(far.reached);
  const Chain stretched = apply(leg, far);
  EXPECT_NEAR(glm::length(stretched.end - leg.root), 1.0, 1e-9);
  EXPECT_LT(glm::length(glm::normalize(stretched.end - leg.root) - glm::normalize(glm::dvec3(0, -3, 0.5))), 1e-9);
}

}  // namespace
}  // namespace anim
