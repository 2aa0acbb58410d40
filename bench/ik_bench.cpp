// Solves per second of the CCD solver on 4-, 6-, 8- and 16-bone chains, to 1e-3 of the chain's length,
// the iteration count chosen by the paper's estimate (extended while the effector gets nearer).
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "libanim/ik/ccd.h"

namespace {

using namespace anim;

constexpr float kDeg = 3.14159265358979f / 180.0f;

glm::quat random_rotation(std::mt19937& rng, float max_angle_rad) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, max_angle_rad);
  glm::vec3 axis(n(rng), n(rng), n(rng));
  if (glm::length(axis) < 1e-6f) axis = {0, 0, 1};
  return glm::angleAxis(u(rng), glm::normalize(axis));
}

struct Case {
  IkChain chain;
  glm::vec3 target;
  IkOptions options;
};

// The same generator as tests/ik/ccd_test.cpp: random lengths, a random start bend, and a target made
// by FK of random joint rotations (so reachable).
std::vector<Case> make_cases(int bones, CcdOrder order) {
  std::mt19937 rng(1234 + bones);
  std::uniform_real_distribution<float> len(0.5f, 1.5f);
  std::vector<Case> cases;
  for (int k = 0; k < 512; ++k) {
    Case c;
    float length = 0;
    for (int i = 0; i < bones; ++i) {
      Transform t;
      t.translation = i == 0 ? glm::vec3(0) : glm::vec3(0, len(rng), 0);
      length += t.translation.y;
      t.rotation = random_rotation(rng, 20 * kDeg);
      c.chain.local.push_back(t);
    }
    c.chain.effector = {0, len(rng), 0};
    length += c.chain.effector.y;
    IkChain moved = c.chain;
    for (Transform& t : moved.local) t.rotation = random_rotation(rng, 70 * kDeg) * t.rotation;
    c.target = effector_position(moved);
    c.options.order = order;
    c.options.tolerance = 1e-3f * length;
    c.options.budget = IkBudget::kExtendWhileNearer;
    const auto p = joint_positions(c.chain);
    c.options.max_iterations = estimate_iterations(p.front(), p.back(), c.target, c.options.clamp_rad);
    cases.push_back(std::move(c));
  }
  return cases;
}

void solve(benchmark::State& state, CcdOrder order) {
  const std::vector<Case> cases = make_cases(static_cast<int>(state.range(0)), order);
  std::size_t i = 0;
  long reached = 0, solves = 0, iterations = 0;
  IkChain chain;
  for (auto _ : state) {
    const Case& c = cases[i];
    i = (i + 1) % cases.size();
    chain = c.chain;
    const IkResult r = solve_ccd(chain, c.target, c.options);
    benchmark::DoNotOptimize(chain.local.data());
    reached += r.reached;
    iterations += r.iterations;
    ++solves;
  }
  state.counters["solves_per_s"] = benchmark::Counter(static_cast<double>(solves), benchmark::Counter::kIsRate);
  state.counters["reach_rate"] = static_cast<double>(reached) / static_cast<double>(solves);
  state.counters["mean_iter"] = static_cast<double>(iterations) / static_cast<double>(solves);
}

void BM_CcdOldestFirst(benchmark::State& state) { solve(state, CcdOrder::kOldestFirst); }
void BM_CcdTipFirst(benchmark::State& state) { solve(state, CcdOrder::kTipFirst); }

BENCHMARK(BM_CcdOldestFirst)->Arg(4)->Arg(6)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CcdTipFirst)->Arg(4)->Arg(6)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace
