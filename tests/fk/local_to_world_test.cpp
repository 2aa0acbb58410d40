// Unit and fixed-seed property tests for libanim/fk/local_to_world: the one FK pass, in any node order.
#include "libanim/fk/local_to_world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "support/near.h"

namespace anim {
namespace {

constexpr unsigned kSeed = 20261222u;

// A random forest of n nodes with its parents listed in a random order.
std::vector<int> random_forest(std::mt19937& rng, int n) {
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  std::shuffle(label.begin(), label.end(), rng);
  std::vector<int> parents(n, -1);
  for (int i = 1; i < n; ++i) {
    const int p = std::uniform_int_distribution<int>(-1, i - 1)(rng);
    parents[label[i]] = p < 0 ? -1 : label[p];
  }
  return parents;
}

Transform random_transform(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  Transform t;
  t.translation = {g(rng), g(rng), g(rng)};
  t.rotation = glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
  t.scale = {1.0f + 0.2f * g(rng), 1.0f, 0.8f};
  return t;
}

bool same_bits(const glm::mat4& a, const glm::mat4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ParentsFirst, ListsEveryNodeOnceAfterItsParent) {
  std::mt19937 rng(kSeed);
  for (int c = 0; c < 200; ++c) {
    const std::vector<int> parents = random_forest(rng, 1 + c % 40);
    const std::vector<int> order = parents_first(parents);
    ASSERT_EQ(order.size(), parents.size());
    std::vector<int> position(parents.size(), -1);
    for (std::size_t i = 0; i < order.size(); ++i) {
      ASSERT_EQ(position[order[i]], -1) << "node listed twice";
      position[order[i]] = static_cast<int>(i);
    }
    for (std::size_t k = 0; k < parents.size(); ++k) {
      if (parents[k] >= 0) {
        ASSERT_LT(position[parents[k]], position[k]) << "case " << c;
      }
    }
  }
}

TEST(ParentsFirst, SortedParentsKeepTheirOrderAndACycleStaysBounded) {
  EXPECT_EQ(parents_first({-1, 0, 0, 2}), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(parents_first({2, -1, 1}), (std::vector<int>{1, 2, 0}));
  // Refused at load; here it must only end.
  EXPECT_LE(parents_first({1, 0}).size(), 4u);
}

TEST(LocalToWorld, EveryWorldMatrixIsTheProductDownItsChain) {
  std::mt19937 rng(kSeed + 1);
  for (int c = 0; c < 100; ++c) {
    const std::vector<int> parents = random_forest(rng, 2 + c % 30);
    std::vector<Transform> local;
    for (std::size_t k = 0; k < parents.size(); ++k) local.push_back(random_transform(rng));
    std::vector<glm::mat4> world;
    local_to_world(parents, local, world);
    ASSERT_EQ(world.size(), parents.size());
    for (std::size_t k = 0; k < parents.size(); ++k) {
      glm::dmat4 expected = glm::dmat4(to_matrix(local[k]));
      for (int p = parents[k]; p >= 0; p = parents[p]) expected = glm::dmat4(to_matrix(local[p])) * expected;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          ASSERT_NEAR(world[k][i][j], expected[i][j], 1e-4 * (1 + std::fabs(expected[i][j]))) << "case " << c;
    }
  }
}

TEST(LocalToWorld, NodeOrderTransformsAndMatricesGiveTheSameBits) {
  std::mt19937 rng(kSeed + 2);
  for (int c = 0; c < 100; ++c) {
    const int n = 2 + c % 30;
    // The same forest sorted (parents before children) and relabelled in a random order.
    std::vector<int> sorted(n, -1);
    for (int i = 1; i < n; ++i) sorted[i] = std::uniform_int_distribution<int>(-1, i - 1)(rng);
    std::vector<int> label(n);
    std::iota(label.begin(), label.end(), 0);
    std::shuffle(label.begin(), label.end(), rng);
    std::vector<int> shuffled(n);
    std::vector<Transform> local_sorted(n), local_shuffled(n);
    for (int i = 0; i < n; ++i) {
      shuffled[label[i]] = sorted[i] < 0 ? -1 : label[sorted[i]];
      local_sorted[i] = local_shuffled[label[i]] = random_transform(rng);
    }
    std::vector<glm::mat4> a, b, m, local_matrix(n);
    local_to_world(sorted, local_sorted, a);
    local_to_world(shuffled, local_shuffled, b);
    for (int i = 0; i < n; ++i) local_matrix[i] = to_matrix(local_shuffled[i]);
    local_to_world(shuffled, local_matrix, m);
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(same_bits(a[i], b[label[i]])) << "case " << c << " node " << i;
      ASSERT_TRUE(same_bits(m[label[i]], b[label[i]])) << "case " << c << " node " << i;
    }
  }
}

TEST(LocalToWorld, APassOverTheMovingNodesUpdatesOnlyThem) {
  // ScenePoser's use: nodes 1 and 3 (3 under 1) move, node 2 keeps its matrix.
  const std::vector<int> parents{-1, 0, 0, 1};
  std::vector<glm::mat4> local(4, glm::mat4(1.0f));
  for (int k = 0; k < 4; ++k) local[k][3] = glm::vec4(float(k + 1), 0, 0, 1);
  std::vector<glm::mat4> world;
  local_to_world(parents, local, world);
  local[1][3] = glm::vec4(0, 5, 0, 1);
  const glm::mat4 kept = world[2];
  const std::vector<int> moving{1, 3};
  local_to_world(
      parents, moving, [&](std::size_t k) -> const glm::mat4& { return local[k]; }, world);
  EXPECT_EQ(glm::vec3(world[1][3]), glm::vec3(1, 5, 0));
  EXPECT_EQ(glm::vec3(world[3][3]), glm::vec3(5, 5, 0));
  EXPECT_TRUE(same_bits(world[2], kept));
}

TEST(LocalToWorld, ReusedBufferAndEmptyForest) {
  std::vector<glm::mat4> world(3, glm::mat4(2.0f));
  local_to_world({}, std::vector<Transform>{}, world);
  EXPECT_TRUE(world.empty());
}

TEST(LocalToWorld, HandlesChildrenListedBeforeParents) {
  // Node 0 is the child of node 1.
  const std::vector<int> parents{1, -1};
  std::vector<Transform> local(2);
  local[0].translation = glm::vec3(0, 1, 0);
  local[1].translation = glm::vec3(10, 0, 0);
  local[1].rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
  std::vector<glm::mat4> world;
  local_to_world(parents, local, world);
  EXPECT_TRUE(test::vec_near(glm::vec3(world[0][3]), glm::vec3(9, 0, 0), test::kPositionTolerance_m));
  EXPECT_TRUE(test::mat_near(world[1], to_matrix(local[1]), test::kUnitTolerance));
}

TEST(LocalToWorld, StopsOnAParentCycle) {
  // Validation at load refuses cycles; the walk must still end if one slips through. 2 is a root,
  // 0 and 1 are each other's parent.
  const std::vector<int> parents{1, 0, -1};
  std::vector<Transform> local(3);
  local[0].translation = glm::vec3(1, 0, 0);
  local[1].translation = glm::vec3(0, 1, 0);
  local[2].translation = glm::vec3(0, 0, 1);
  std::vector<glm::mat4> world;
  local_to_world(parents, local, world);
  ASSERT_EQ(world.size(), 3u);
  EXPECT_TRUE(test::mat_near(world[2], to_matrix(local[2]), test::kUnitTolerance));
  // Each node of the cycle gets a finite matrix built from the two translations.
  for (int n = 0; n < 2; ++n)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_TRUE(std::isfinite(world[n][c][r]));
}

}  // namespace
}  // namespace anim
