// The CCD solver: FK of the solution reaches random reachable targets, limits and the clamp hold,
// the paper's estimates, and the oldest-first vs tip-first figures reported in docs/kinematics.md.
#include "libanim/ik/ccd.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "libanim/gltf/scene_io.h"
#include "libanim/math/quat.h"
#include "support/assets.h"
#include "support/near.h"

namespace anim {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kDeg = kPi / 180.0f;

glm::quat random_rotation(std::mt19937& rng, float max_angle_rad) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, max_angle_rad);
  glm::vec3 axis(n(rng), n(rng), n(rng));
  if (glm::length(axis) < 1e-6f) axis = {0, 0, 1};
  return glm::angleAxis(u(rng), glm::normalize(axis));
}

// A chain of `bones` joints along +Y with random lengths and a random start bend.
IkChain random_chain(std::mt19937& rng, int bones) {
  std::uniform_real_distribution<float> len(0.5f, 1.5f);
  IkChain c;
  for (int i = 0; i < bones; ++i) {
    Transform t;
    t.translation = i == 0 ? glm::vec3(0) : glm::vec3(0, len(rng), 0);
    t.rotation = random_rotation(rng, 20 * kDeg);
    c.local.push_back(t);
  }
  c.effector = {0, len(rng), 0};
  return c;
}

float chain_length(const IkChain& c) {
  const auto p = joint_positions(c);
  float sum = 0;
  for (std::size_t i = 1; i < p.size(); ++i) sum += glm::length(p[i] - p[i - 1]);
  return sum;
}

// A target the chain can reach: FK of random joint rotations (inside the limits when there are some).
glm::vec3 reachable_target(std::mt19937& rng, const IkChain& c, const std::vector<std::optional<JointLimit>>& limits) {
  IkChain moved = c;
  for (std::size_t j = 0; j < moved.local.size(); ++j) {
    glm::quat r = random_rotation(rng, 70 * kDeg) * moved.local[j].rotation;
    if (!limits.empty() && limits[j]) {
      std::uniform_real_distribution<float> u(0, 1);
      glm::vec3 e;
      for (int a = 0; a < 3; ++a)
        e[a] = limits[j]->min_rad[a] + u(rng) * (limits[j]->max_rad[a] - limits[j]->min_rad[a]);
      r = limits[j]->rest * from_euler_xyz(e);
    }
    moved.local[j].rotation = r;
  }
  return effector_position(moved);
}

IkOptions auto_options(const IkChain& c, const glm::vec3& target, CcdOrder order, IkBudget budget) {
  IkOptions o;
  o.order = order;
  o.budget = budget;
  const auto p = joint_positions(c);
  o.max_iterations = estimate_iterations(p.front(), p.back(), target, o.clamp_rad);
  o.tolerance = 1e-3f * chain_length(c);
  return o;
}

struct Tally {
  int cases = 0, reached = 0;
  long iterations = 0;
  float rate() const { return cases ? static_cast<float>(reached) / cases : 0; }
  float mean_iterations() const { return cases ? static_cast<float>(iterations) / cases : 0; }
};

// Solves one case and checks the invariants that must hold whether or not the target is reached.
void solve_and_check(IkChain c, const glm::vec3& target, const IkOptions& o, Tally& tally) {
  const IkChain start = c;
  // Every few cases, iteration by iteration: no joint turns more than the clamp in one iteration,
  // measured on the rotations themselves rather than trusting the solver's max_step_rad.
  if (tally.cases % 7 == 0) {
    IkChain stepped = c;
    IkOptions one = o;
    one.max_iterations = 1;
    one.budget = IkBudget::kFixed;
    for (int i = 0; i < 40; ++i) {
      const IkChain before = stepped;
      solve_ccd(stepped, target, one);
      for (std::size_t j = 0; j < c.local.size(); ++j)
        EXPECT_LE(quat_angle_rad(before.local[j].rotation, stepped.local[j].rotation), o.clamp_rad + 1e-4f)
            << "joint " << j;
    }
  }
  const IkResult r = solve_ccd(c, target, o);
  ++tally.cases;
  tally.iterations += r.iterations;
  // FK of the solution, recomputed independently of the solver's own bookkeeping.
  glm::mat4 m = c.base_parent;
  for (const Transform& t : c.local) m = m * to_matrix(t);
  const glm::vec3 reached_at(m * glm::vec4(c.effector, 1.0f));
  EXPECT_NEAR(glm::length(reached_at - target), r.distance, 1e-3f * chain_length(c) + 1e-5f);
  if (glm::length(reached_at - target) <= o.tolerance * 1.01f) ++tally.reached;
  EXPECT_EQ(r.reached, r.distance <= o.tolerance);
  EXPECT_LE(r.max_step_rad, o.clamp_rad + 1e-4f);
  EXPECT_LE(r.iterations, o.budget == IkBudget::kFixed ? o.max_iterations : kIterationCap);
  for (std::size_t j = 0; j < c.local.size(); ++j) {
    EXPECT_NEAR(glm::length(c.local[j].rotation), 1.0f, 1e-4f);
    EXPECT_EQ(c.local[j].translation, start.local[j].translation);
    if (!o.limits.empty() && o.limits[j]) {
      EXPECT_TRUE(within_limit(*o.limits[j], c.local[j].rotation)) << "joint " << j;
    }
  }
}

TEST(Ccd, GeneratedChainsReachNinetyNinePercentOfReachableTargets) {
  for (const IkBudget budget : {IkBudget::kFixed, IkBudget::kExtendWhileNearer})
    for (const CcdOrder order : {CcdOrder::kOldestFirst, CcdOrder::kTipFirst}) {
      std::mt19937 rng(20261212);
      Tally tally;
      for (int bones = 2; bones <= 16; ++bones) {
        for (int k = 0; k < 80; ++k) {
          const IkChain c = random_chain(rng, bones);
          const glm::vec3 target = reachable_target(rng, c, {});
          IkOptions o = auto_options(c, target, order, budget);
          solve_and_check(c, target, o, tally);
        }
      }
      std::printf("generated chains, %s, %s: %d cases, reach rate %.2f%%, mean iterations %.2f\n",
                  order == CcdOrder::kOldestFirst ? "oldest-first" : "tip-first",
                  budget == IkBudget::kFixed ? "paper's estimate" : "estimate extended while nearer", tally.cases,
                  100 * tally.rate(), tally.mean_iterations());
      EXPECT_GE(tally.cases, 1000);
      if (budget == IkBudget::kExtendWhileNearer) {
        EXPECT_GE(tally.rate(), 0.99f);
      }
    }
}

// Random boxes around the rest rotation; the chain starts inside them and the target comes from a pose
// inside them, so every target is reachable within the limits.
TEST(Ccd, LimitsAreNeverLeft) {
  for (const CcdOrder order : {CcdOrder::kOldestFirst, CcdOrder::kTipFirst}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> span(5 * kDeg, 90 * kDeg);
    std::uniform_real_distribution<float> u(0, 1);
    Tally tally;
    for (int bones = 2; bones <= 16; bones += 2) {
      for (int k = 0; k < 40; ++k) {
        IkChain c = random_chain(rng, bones);
        std::vector<std::optional<JointLimit>> limits(c.local.size());
        for (std::size_t j = 0; j < c.local.size(); ++j) {
          if (j % 3 == 2) continue;  // some joints unlimited
          JointLimit l;
          l.rest = c.local[j].rotation;
          for (int a = 0; a < 3; ++a) {
            l.min_rad[a] = -span(rng);
            l.max_rad[a] = span(rng);
          }
          l.min_rad.y = std::max(l.min_rad.y, -80 * kDeg);
          l.max_rad.y = std::min(l.max_rad.y, 80 * kDeg);
          glm::vec3 e;
          for (int a = 0; a < 3; ++a) e[a] = l.min_rad[a] + u(rng) * (l.max_rad[a] - l.min_rad[a]);
          c.local[j].rotation = l.rest * from_euler_xyz(e);
          limits[j] = l;
        }
        const glm::vec3 target = reachable_target(rng, c, limits);
        IkOptions o = auto_options(c, target, order, IkBudget::kExtendWhileNearer);
        o.limits = limits;
        solve_and_check(c, target, o, tally);
      }
    }
    std::printf("limited chains, %s: %d cases, reach rate %.2f%%, mean iterations %.2f\n",
                order == CcdOrder::kOldestFirst ? "oldest-first" : "tip-first", tally.cases, 100 * tally.rate(),
                tally.mean_iterations());
    EXPECT_GT(tally.rate(), 0.5f);
  }
}

// The shared humanoids: chains of up to 4 joints above every leaf joint of every skin.
TEST(Ccd, HumanoidsReachNinetyNinePercentOfReachableTargets) {
  for (const CcdOrder order : {CcdOrder::kOldestFirst, CcdOrder::kTipFirst}) {
    Tally tally;
    for (const char* file :
         {"RiggedFigure/glTF-Binary/RiggedFigure.glb", "CesiumMan/glTF/CesiumMan.gltf", "Fox/glTF/Fox.gltf"}) {
      const Document doc = test::load_asset(test::asset(file));
      auto tree = read_node_tree(doc);
      ASSERT_TRUE(tree.has_value()) << file;
      const Pose rest = rest_pose(*tree);
      std::vector<int> effectors;
      for (const auto& skin : doc.json["skins"]) {
        std::vector<bool> joint(tree->parents.size(), false), has_child(tree->parents.size(), false);
        for (const auto& j : skin["joints"]) joint[j.get<int>()] = true;
        for (std::size_t i = 0; i < joint.size(); ++i)
          if (joint[i] && tree->parents[i] >= 0 && joint[tree->parents[i]]) has_child[tree->parents[i]] = true;
        for (std::size_t i = 0; i < joint.size(); ++i)
          if (joint[i] && !has_child[i] && ancestor_count(tree->parents, static_cast<int>(i)) >= 2)
            effectors.push_back(static_cast<int>(i));
      }
      ASSERT_FALSE(effectors.empty()) << file;
      std::mt19937 rng(99);
      for (int k = 0; k < 400; ++k) {
        const int effector = effectors[k % effectors.size()];
        const int bones = std::min(4, ancestor_count(tree->parents, effector));
        NodeChain nc = chain_above(tree->parents, rest.local, effector, bones);
        if (chain_length(nc.chain) <= 0) continue;
        const glm::vec3 target = reachable_target(rng, nc.chain, {});
        IkOptions o = auto_options(nc.chain, target, order, IkBudget::kExtendWhileNearer);
        solve_and_check(nc.chain, target, o, tally);
      }
    }
    std::printf("humanoids, %s: %d cases, reach rate %.2f%%, mean iterations %.2f\n",
                order == CcdOrder::kOldestFirst ? "oldest-first" : "tip-first", tally.cases, 100 * tally.rate(),
                tally.mean_iterations());
    EXPECT_GE(tally.cases, 1000);
    EXPECT_GE(tally.rate(), 0.99f);
  }
}

// The paper's reason for the clamp: a straight chain and a target nearer than its length. Without a
// clamp the first oldest-first pass lines the chain up with the target and later passes flip bones by
// nearly 180 degrees; with the default clamp no step exceeds 15 degrees and the target is still reached.
TEST(Ccd, ClampStopsTheFlipsOfAStraightChain) {
  IkChain c;
  for (int i = 0; i < 4; ++i) c.local.push_back(Transform{i == 0 ? glm::vec3(0) : glm::vec3(0, 1, 0)});
  c.effector = {0, 1, 0};
  c.local[1].rotation =
      glm::angleAxis(1 * kDeg, glm::vec3(0, 0, 1));  // not exactly straight: CCD needs a bend to start
  const glm::vec3 target(1.0f, 1.5f, 0.0f);
  IkOptions unclamped;
  unclamped.clamp_rad = kPi;
  unclamped.max_iterations = 200;
  IkChain a = c;
  const IkResult ra = solve_ccd(a, target, unclamped);
  EXPECT_GT(ra.max_step_rad, 90 * kDeg);
  IkOptions clamped = unclamped;
  clamped.clamp_rad = kDefaultClampRad;
  IkChain b = c;
  const IkResult rb = solve_ccd(b, target, clamped);
  EXPECT_TRUE(rb.reached) << rb.distance;
  EXPECT_LE(rb.max_step_rad, kDefaultClampRad + 1e-5f);
}

TEST(Ccd, UnreachableTargetStretchesTheChainAndSaysSo) {
  IkChain c;
  for (int i = 0; i < 3; ++i)
    c.local.push_back(Transform{i == 0 ? glm::vec3(0) : glm::vec3(0, 1, 0), glm::angleAxis(0.3f, glm::vec3(1, 0, 0))});
  c.effector = {0, 1, 0};
  const glm::vec3 target(10, 0, 0);
  IkOptions o;
  o.max_iterations = estimate_iterations(glm::vec3(0), effector_position(c), target, o.clamp_rad);
  o.budget = IkBudget::kExtendWhileNearer;
  const IkResult r = solve_ccd(c, target, o);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.stop, IkStop::kReached);
  EXPECT_NEAR(r.distance, 7.0f, 1e-2f);  // fully stretched: 3 bones of length 1 toward a target 10 away
  EXPECT_LT(r.iterations, kIterationCap);
}

TEST(Ccd, StartingWithinToleranceRunsNoIteration) {
  IkChain c;
  c.local.push_back(Transform{});
  c.effector = {0, 1, 0};
  IkOptions o;
  const IkResult r = solve_ccd(c, glm::vec3(0, 1, 0), o);
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(r.iterations, 0);
}

TEST(Ccd, BaseParentMovesTheWholeChain) {
  IkChain c;
  c.local.push_back(Transform{});
  c.local.push_back(Transform{glm::vec3(0, 1, 0)});
  c.effector = {0, 1, 0};
  c.base_parent = glm::translate(glm::mat4(1.0f), glm::vec3(5, 0, 0)) * glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
  EXPECT_TRUE(test::vec_near(effector_position(c), glm::vec3(5, 4, 0), 1e-6f));
  IkOptions o;
  o.max_iterations = 200;
  o.tolerance = 1e-3f;
  const glm::vec3 target(7, 2, 1);
  const IkResult r = solve_ccd(c, target, o);
  EXPECT_TRUE(r.reached) << r.distance;
  EXPECT_TRUE(test::vec_near(effector_position(c), target, 1e-3f));
}

// Steps are taken in each parent frame; affine maps keep lines, so the alignment holds in world space
// even when the chain hangs under a non-uniform scale.
TEST(Ccd, NonUniformScaleAboveTheChain) {
  std::mt19937 rng(5);
  Tally tally;
  for (int k = 0; k < 50; ++k) {
    IkChain c = random_chain(rng, 3);
    c.base_parent = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 1.0f, 0.5f));
    c.local[1].scale = glm::vec3(1.0f, 1.5f, 0.8f);
    const glm::vec3 target = reachable_target(rng, c, {});
    IkOptions o = auto_options(c, target, CcdOrder::kOldestFirst, IkBudget::kExtendWhileNearer);
    solve_and_check(c, target, o, tally);
  }
  EXPECT_GE(tally.rate(), 0.95f);
}

// The paper's visiting order (section 5.1.4): each iteration starts at the oldest bone. A target
// 10 degrees off the rest pose about the oldest bone is reached by that bone's first step alone;
// classic tip-first CCD bends the younger bones first and needs many iterations.
TEST(CcdPaper, OldestFirstReachesATargetTenDegreesAboutTheBaseInOneIteration) {
  IkChain c;
  for (int i = 0; i < 3; ++i) c.local.push_back(Transform{i == 0 ? glm::vec3(0) : glm::vec3(0, 1, 0)});
  c.effector = {0, 1, 0};
  const glm::vec3 target = glm::angleAxis(10 * kDeg, glm::vec3(0, 0, 1)) * effector_position(c);
  IkOptions o;
  o.max_iterations = 100;
  o.tolerance = 1e-4f;
  IkChain oldest = c;
  const IkResult ro = solve_ccd(oldest, target, o);
  EXPECT_TRUE(ro.reached) << ro.distance;
  EXPECT_EQ(ro.iterations, 1);
  EXPECT_NEAR(quat_angle_rad(oldest.local[0].rotation, c.local[0].rotation), 10 * kDeg, 1e-4f);
  o.order = CcdOrder::kTipFirst;
  IkChain tip = c;
  const IkResult rt = solve_ccd(tip, target, o);
  EXPECT_GE(rt.iterations, 5) << "tip-first bends the youngest bones first";
  o.max_iterations = 1;
  IkChain tip_once = c;
  EXPECT_FALSE(solve_ccd(tip_once, target, o).reached);
}

TEST(CcdEstimates, ChainLengthIsTheFewestBonesLongerThanTheDistanceFromTheirBase) {
  // Effector at y=3, ancestors at y=2, 1, 0 (bones of length 1).
  const std::vector<glm::vec3> path{{0, 3, 0}, {0, 2, 0}, {0, 1, 0}, {0, 0, 0}};
  EXPECT_EQ(estimate_chain_length(path, glm::vec3(0.5f, 2, 0)), 1);  // 1 > |target - (0,2,0)| = 0.5
  EXPECT_EQ(estimate_chain_length(path, glm::vec3(1.5f, 1, 0)), 2);  // 1 < 1.5 from y=2 ... 2 > 1.5 from y=1
  EXPECT_EQ(estimate_chain_length(path, glm::vec3(2.5f, 0, 0)), 3);  // 3 > 2.5
  EXPECT_EQ(estimate_chain_length(path, glm::vec3(9, 0, 0)), 3);     // none: the whole path
}

TEST(CcdEstimates, IterationsAreTheBaseAngleOverTheClampTimesTwo) {
  const float clamp = 15 * kDeg;
  EXPECT_EQ(estimate_iterations(glm::vec3(0), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0), clamp), 12);   // 90/15 * 2
  EXPECT_EQ(estimate_iterations(glm::vec3(0), glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), clamp), 24);  // 180/15 * 2
  EXPECT_EQ(estimate_iterations(glm::vec3(0), glm::vec3(0, 1, 0), glm::vec3(0, 0.5f, 0), clamp),
            2);  // no angle: at least 2
  EXPECT_EQ(estimate_iterations(glm::vec3(0), glm::vec3(0, 1, 0),
                                glm::vec3(std::sin(20 * kDeg), std::cos(20 * kDeg), 0), clamp),
            4);
}

TEST(CcdChains, ChainAboveTakesTheAncestorsOldestFirst) {
  // 0 -> 1 -> 2 -> 3, plus node 4 a child of 0.
  const std::vector<int> parents{-1, 0, 1, 2, 0};
  std::vector<Transform> local(5);
  for (int i = 1; i < 5; ++i) local[i].translation = {0, 1, 0};
  local[0].translation = {3, 0, 0};
  const NodeChain nc = chain_above(parents, local, 3, 2);
  EXPECT_EQ(nc.nodes, (std::vector<int>{1, 2}));
  EXPECT_TRUE(test::mat_near(nc.chain.base_parent, to_matrix(local[0]), 1e-6f));
  EXPECT_TRUE(test::vec_near(effector_position(nc.chain), glm::vec3(3, 3, 0), 1e-6f));
  EXPECT_EQ(ancestor_count(parents, 3), 3);
  EXPECT_EQ(ancestor_count(parents, 0), 0);
}

}  // namespace
}  // namespace anim
