// Tests for libanim/skeleton: make_skeleton's ordering and every rejection branch, FK, bone lengths, find.
#include "libanim/skeleton/skeleton.h"

#include <algorithm>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/near.h"

namespace anim {
namespace {

using test::kLooseTolerance;
using test::kPositionTolerance_m;
using test::mat_near;

constexpr float kPi = std::numbers::pi_v<float>;

Transform offset(float x, float y, float z) {
  Transform t;
  t.translation = {x, y, z};
  return t;
}

std::vector<Transform> offsets(std::size_t n) {
  std::vector<Transform> rest;
  for (std::size_t i = 0; i < n; ++i) rest.push_back(offset(static_cast<float>(i), 0.0f, 0.0f));
  return rest;
}

std::vector<std::string> letters(std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back(std::string(1, static_cast<char>('a' + i)));
  return names;
}

void expect_bad_input(const Result<Skeleton>& r, const std::string& message_part) {
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_NE(r.error().message.find(message_part), std::string::npos) << "message: " << r.error().message;
}

TEST(MakeSkeleton, SortedInputIsKeptAsIs) {
  const std::vector<int> parents = {-1, 0, 1, 0, 3};
  auto r = make_skeleton(parents, letters(5), offsets(5), {10, 11, 12, 13, 14});
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->parents, parents);
  EXPECT_EQ(r->names, letters(5));
  EXPECT_EQ(r->nodes, (std::vector<int>{10, 11, 12, 13, 14}));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(r->rest_local[i].translation.x, static_cast<float>(i));
}

TEST(MakeSkeleton, EmptyIsValid) {
  auto r = make_skeleton({}, {}, {});
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->size(), 0u);
}

TEST(MakeSkeleton, MissingNodesBecomeMinusOne) {
  auto r = make_skeleton({-1, 0}, letters(2), offsets(2));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->nodes, (std::vector<int>{-1, -1}));
}

TEST(MakeSkeleton, SortsParentBeforeChildAndRemapsEverything) {
  // a(0) <- c(2) <- b(1); d(3) is a root; e(4) <- d. Given child-first.
  //   index:  0  1  2   3  4
  //   name:   b  c  a   e  d
  //   parent: 1  2  -1  4  -1
  auto r = make_skeleton({1, 2, -1, 4, -1}, {"b", "c", "a", "e", "d"}, offsets(5), {100, 101, 102, 103, 104});
  ASSERT_TRUE(r.has_value()) << r.error().message;
  const Skeleton& s = *r;
  // Lowest ready index first: a(2), then ready {c(1), d(4)} -> c, then {b(0), d(4)} -> b, d, e.
  EXPECT_EQ(s.names, (std::vector<std::string>{"a", "c", "b", "d", "e"}));
  EXPECT_EQ(s.parents, (std::vector<int>{-1, 0, 1, -1, 3}));
  EXPECT_EQ(s.nodes, (std::vector<int>{102, 101, 100, 104, 103}));
  const std::vector<float> original_index = {2, 1, 0, 4, 3};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.rest_local[i].translation.x, original_index[i]) << "bone " << i;
}

TEST(MakeSkeleton, RandomPermutationsOfATreeKeepEveryParentLink) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    std::vector<int> tree_parents(n);  // built sorted, then shuffled
    for (int i = 0; i < n; ++i) tree_parents[i] = (i == 0 || rng() % 5 == 0) ? -1 : static_cast<int>(rng() % i);
    std::vector<int> perm(n);  // perm[tree index] = input index
    for (int i = 0; i < n; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<int> parents(n);
    std::vector<std::string> names(n);
    std::vector<int> nodes(n);
    for (int i = 0; i < n; ++i) {
      parents[perm[i]] = tree_parents[i] < 0 ? -1 : perm[tree_parents[i]];
      names[perm[i]] = "bone" + std::to_string(i);
      nodes[perm[i]] = 1000 + i;
    }
    auto r = make_skeleton(parents, names, offsets(n), nodes);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    ASSERT_EQ(r->size(), static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      ASSERT_LT(r->parents[k], k);
      const int tree_index = std::stoi(r->names[k].substr(4));
      EXPECT_EQ(r->nodes[k], 1000 + tree_index);
      EXPECT_EQ(r->rest_local[k].translation.x, static_cast<float>(perm[tree_index]));
      const int tree_parent = tree_parents[tree_index];
      if (tree_parent < 0) {
        EXPECT_EQ(r->parents[k], -1);
      } else {
        ASSERT_GE(r->parents[k], 0);
        EXPECT_EQ(r->names[r->parents[k]], "bone" + std::to_string(tree_parent));
      }
    }
  }
}

TEST(MakeSkeleton, RejectsNamesSizeMismatch) {
  expect_bad_input(make_skeleton({-1, 0}, letters(1), offsets(2)), "names");
}

TEST(MakeSkeleton, RejectsRestLocalSizeMismatch) {
  expect_bad_input(make_skeleton({-1, 0}, letters(2), offsets(3)), "rest_local");
}

TEST(MakeSkeleton, RejectsNodesSizeMismatch) {
  expect_bad_input(make_skeleton({-1, 0}, letters(2), offsets(2), {5}), "nodes");
}

TEST(MakeSkeleton, RejectsParentPastTheEnd) {
  expect_bad_input(make_skeleton({-1, 2}, letters(2), offsets(2)), "bone 1 ('b') has parent 2");
}

TEST(MakeSkeleton, RejectsParentBelowMinusOne) {
  expect_bad_input(make_skeleton({-2, 0}, letters(2), offsets(2)), "bone 0 ('a') has parent -2");
}

TEST(MakeSkeleton, RejectsBoneItsOwnParent) {
  expect_bad_input(make_skeleton({-1, 1}, letters(2), offsets(2)), "bone 1 ('b') is its own parent");
}

TEST(MakeSkeleton, RejectsCycle) {
  // 0 is a real root; 1 -> 3 -> 2 -> 1 hangs off nothing. 4 hangs off the cycle but is not in it.
  auto r = make_skeleton({-1, 3, 1, 2, 2}, letters(5), offsets(5));
  expect_bad_input(r, "cycle");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().message.find("bone 4"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.find("bone 0"), std::string::npos) << r.error().message;
}

TEST(LocalToModel, ChainMultipliesParentFirst) {
  auto r = make_skeleton({-1, 0, 1}, letters(3), std::vector<Transform>(3));
  ASSERT_TRUE(r.has_value());
  std::vector<Transform> local(3);
  local[0].translation = {1.0f, 0.0f, 0.0f};
  local[0].rotation = glm::angleAxis(kPi / 2.0f, glm::vec3(0.0f, 0.0f, 1.0f));
  local[1].translation = {1.0f, 0.0f, 0.0f};
  local[1].scale = {2.0f, 1.0f, 1.0f};  // non-uniform: only a matrix product gets the grandchild right
  local[1].rotation = glm::angleAxis(kPi / 4.0f, glm::vec3(0.0f, 0.0f, 1.0f));
  local[2].translation = {1.0f, 1.0f, 0.0f};
  std::vector<glm::mat4> model;
  local_to_model(*r, local, model);
  ASSERT_EQ(model.size(), 3u);
  const glm::mat4 m0 = to_matrix(local[0]);
  const glm::mat4 m1 = m0 * to_matrix(local[1]);
  const glm::mat4 m2 = m1 * to_matrix(local[2]);
  EXPECT_TRUE(mat_near(model[0], m0, kLooseTolerance));
  EXPECT_TRUE(mat_near(model[1], m1, kLooseTolerance));
  EXPECT_TRUE(mat_near(model[2], m2, kLooseTolerance));
  EXPECT_TRUE(test::vec_near(glm::vec3(model[1][3]), {1.0f, 1.0f, 0.0f}, kPositionTolerance_m));
}

TEST(LocalToModel, MatchesRecursiveDefinitionOnRandomTrees) {
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> s(0.5f, 1.5f);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 30);
    std::vector<int> parents(n);
    for (int i = 0; i < n; ++i) parents[i] = (i == 0 || rng() % 6 == 0) ? -1 : static_cast<int>(rng() % i);
    std::vector<Transform> local(n);
    for (Transform& t : local) {
      t.translation = {g(rng), g(rng), g(rng)};
      t.rotation = glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
      t.scale = {s(rng), s(rng), s(rng)};
    }
    auto r = make_skeleton(parents, std::vector<std::string>(n), local);
    ASSERT_TRUE(r.has_value());
    std::vector<glm::mat4> model;
    local_to_model(*r, r->rest_local, model);
    std::function<glm::mat4(int)> world = [&](int i) {
      return parents[i] < 0 ? to_matrix(local[i]) : world(parents[i]) * to_matrix(local[i]);
    };
    for (int i = 0; i < n; ++i) ASSERT_TRUE(mat_near(model[i], world(i), 1e-3f)) << "trial " << trial << " bone " << i;
  }
}

TEST(LocalToModel, DoesNotApplyRootParent) {
  auto r = make_skeleton({-1, 0}, letters(2), {offset(1, 0, 0), offset(0, 1, 0)});
  ASSERT_TRUE(r.has_value());
  r->root_parent[3] = glm::vec4(100.0f, 0.0f, 0.0f, 1.0f);
  std::vector<glm::mat4> model;
  local_to_model(*r, r->rest_local, model);
  EXPECT_TRUE(test::vec_near(glm::vec3(model[0][3]), {1.0f, 0.0f, 0.0f}, kPositionTolerance_m));
  EXPECT_TRUE(test::vec_near(glm::vec3(model[1][3]), {1.0f, 1.0f, 0.0f}, kPositionTolerance_m));
}

TEST(LocalToModel, ReusesARightSizedBuffer) {
  auto r = make_skeleton({-1, 0, 1}, letters(3), offsets(3));
  ASSERT_TRUE(r.has_value());
  std::vector<glm::mat4> model(3);
  const glm::mat4* before = model.data();
  local_to_model(*r, r->rest_local, model);
  EXPECT_EQ(model.data(), before);
  EXPECT_EQ(model.size(), 3u);
}

TEST(LocalToModel, ResizesAWrongSizedBuffer) {
  auto r = make_skeleton({-1, 0, 1}, letters(3), offsets(3));
  ASSERT_TRUE(r.has_value());
  std::vector<glm::mat4> model(7, glm::mat4(0.0f));
  local_to_model(*r, r->rest_local, model);
  ASSERT_EQ(model.size(), 3u);
  EXPECT_TRUE(test::vec_near(glm::vec3(model[2][3]), {3.0f, 0.0f, 0.0f}, kPositionTolerance_m));
}

TEST(BoneLengths, AreModelSpaceDistancesToTheParent) {
  Transform root = offset(5.0f, 5.0f, 5.0f);
  root.scale = glm::vec3(2.0f);  // lengths are in model space, so the root's scale doubles them
  Transform upper = offset(0.0f, 3.0f, 4.0f);
  upper.rotation = glm::angleAxis(kPi / 3.0f, glm::vec3(1.0f, 0.0f, 0.0f));
  const Transform lower = offset(1.0f, 0.0f, 0.0f);
  const Transform other_root = offset(-1.0f, 0.0f, 0.0f);
  auto r = make_skeleton({-1, 0, 1, -1}, letters(4), {root, upper, lower, other_root});
  ASSERT_TRUE(r.has_value());
  const std::vector<float> lengths = bone_lengths(*r);
  ASSERT_EQ(lengths.size(), 4u);
  EXPECT_EQ(lengths[0], 0.0f);
  EXPECT_NEAR(lengths[1], 10.0f, kLooseTolerance);
  EXPECT_NEAR(lengths[2], 2.0f, kLooseTolerance);
  EXPECT_EQ(lengths[3], 0.0f);
}

TEST(SkeletonFind, FindsByNameFirstMatchWins) {
  auto r = make_skeleton({-1, 0, 0, -1}, {"hips", "spine", "", "spine"}, offsets(4));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->find("hips"), 0);
  EXPECT_EQ(r->find("spine"), 1);
  EXPECT_EQ(r->find("head"), -1);
  EXPECT_EQ(r->find(""), -1);
}

}  // namespace
}  // namespace anim
