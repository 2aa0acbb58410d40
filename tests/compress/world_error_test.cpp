// Tests for the world-space error of transforms and the hierarchy figures of the error budget.
#include "libanim/compress/world_error.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace anim {
namespace {

TEST(SpectralNorm, IsTheLargestStretch) {
  EXPECT_NEAR(spectral_norm(glm::dmat3(glm::dvec3(3, 0, 0), glm::dvec3(0, -5, 0), glm::dvec3(0, 0, 1))), 5.0, 1e-12);
  const glm::dmat3 r(glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(1, 2, 3)));
  EXPECT_NEAR(spectral_norm(2.0 * r), 2.0, 1e-9);
  EXPECT_NEAR(spectral_norm(glm::dmat3(0.0)), 0.0, 1e-12);
  // A shear: the norm exceeds every column's length.
  const glm::dmat3 shear(glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 0), glm::dvec3(0, 0, 1));
  EXPECT_NEAR(spectral_norm(shear), (1 + std::sqrt(5.0)) / 2, 1e-9);
}

TEST(TransformError, OriginPlusTheFarPointsChord) {
  const glm::mat4 a(1.0f);
  const glm::mat4 moved = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0.3f, 0.4f));
  EXPECT_NEAR(transform_error(a, moved, 10.0), 0.5, 1e-6);
  const double theta = 0.01;
  const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), static_cast<float>(theta), glm::vec3(0, 1, 0));
  EXPECT_NEAR(transform_error(a, turned, 2.0), 2.0 * 2 * std::sin(theta / 2), 1e-6);
  // In world units whatever the node's scale: both scaled by 100, the same far-point chord.
  const glm::mat4 big = glm::scale(glm::mat4(1.0f), glm::vec3(100.0f));
  EXPECT_NEAR(transform_error(big, big * turned, 2.0), 2.0 * 2 * std::sin(theta / 2), 1e-5);
  EXPECT_EQ(transform_error(turned, turned, 5.0), 0.0);
}

TEST(ChainCounts, AnimatedNodesOnTheLongestPathThroughEachNode) {
  // Node 0 (animated) has children 1 (animated) and 2; 3 (animated) is 1's child, 5 is 3's child;
  // 4 (animated) is 2's child.
  const std::vector<int> parents{-1, 0, 0, 1, 2, 3};
  const std::vector<bool> animated{true, true, false, true, true, false};
  EXPECT_EQ(chain_counts(parents, animated), (std::vector<int>{3, 3, 2, 3, 2, 3}));
  // Parents after children in the numbering work the same.
  EXPECT_EQ(chain_counts({1, -1}, {true, true}), (std::vector<int>{2, 2}));
  EXPECT_EQ(chain_counts({-1, 0}, {false, false}), (std::vector<int>{0, 0}));
}

TEST(MeasureExtent, ReachCoversEveryDescendantAtEveryInstantPlusTheDistance) {
  const std::vector<int> parents{-1, 0, 1};
  std::vector<std::vector<glm::mat4>> worlds;
  for (const float x : {1.0f, 3.0f}) {
    worlds.push_back({glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(x, 0, 0)),
                      glm::translate(glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)), glm::vec3(x, 1, 0))});
  }
  const HierarchyExtent e = measure_extent(parents, worlds, 0.5);
  EXPECT_NEAR(e.reach[0], std::hypot(6.0, 2.0) + 0.5, 1e-5);
  EXPECT_NEAR(e.reach[1], std::hypot(3.0, 2.0) + 0.5, 1e-5);
  EXPECT_NEAR(e.reach[2], 0.5, 1e-9);
  EXPECT_NEAR(e.parent_scale[2], 1.0, 1e-9);
  EXPECT_NEAR(e.parent_scale[0], 1.0, 1e-9);
  EXPECT_NEAR(e.own_scale[2], 2.0, 1e-6);
}

}  // namespace
}  // namespace anim
