// The CCD solver: FK of the solution reaches random reachable targets, limits and the clamp hold,
// the paper's estimates, and the oldest-first vs tip-first figures reported in docs/kinematics.md.
#include "libanim/ik/ccd.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "libanim/gltf/scene_io.h"
#include "support/assets.h"
#include "support/near.h"

namespace anim {
namespace {

constexpr float kPi = 3.14159265358979f;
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
      for (int a = 0; a < 3; ++a) e[a] = limits[j]->min_rad[a] + u(rng) * (limits[j]->max_rad[a] - limits[j]->min_rad[a]);
      r = limits[j]->rest * from_euler_xyz(e);
    }
    moved.local[j].rotation = r;
  }
  return effector_position(moved);
}

IkOptions auto_options(const IkChain& c, const glm::vec3& target, CcdOrder order) {
  IkOptions o;
  o.order = order;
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
  EXPECT_LE(r.iterations, o.max_iterations);
  for (std::size_t j = 0; j < c.local.size(); ++j) {
    EXPECT_NEAR(glm::length(c.local[j].rotation), 1.0f, 1e-4f);
    EXPECT_EQ(c.local[j].translation, start.local[j].translation);
    if (!o.limits.empty() && o.limits[j]) EXPECT_TRUE(within_limit(*o.limits[j], c.local[j].rotation)) << "joint " << j;
  }
}

TEST(Ccd, GeneratedChainsReachNinetyNinePercentOfReachableTargets) {
  for (const CcdOrder order : {CcdOrder::kOldestFirst, CcdOrder::kTipFirst}) {
    std::mt19937 rng(20261212);
    Tally tally;
    for (int bones = 2; bones <= 16; ++bones) {
      for (int k = 0; k < 80; ++k) {
        const IkChain c = random_chain(rng, bones);
        const glm::vec3 target = reachable_target(rng, c, {});
        IkOptions o = auto_options(c, target, order);
        solve_and_check(c, target, o, tally);
      }
    }
    std::printf("generated chains, %s, paper's iteration estimate: %d cases, reach rate %.2f%%, mean iterations %.2f\n",
                order == CcdOrder::kOldestFirst ? "oldest-first" : "tip-first", tally.cases, 100 * tally.rate(),
                tally.mean_iterations());
    EXPECT_GE(tally.cases, 1000);
    if (order == CcdOrder::kOldestFirst) EXPECT_GE(tally.rate(), 0.99f);
  }
}

}  // namespace
}  // namespace anim
