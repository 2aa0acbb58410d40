// Skinning throughput: vertices per second (4 influences, positions and normals) for LBS and DQS on one
// core, and a BrainStem-sized vertex-animation bake (34k vertices x 120 frames) on 1..N threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/skin/skin.h"

namespace {

using namespace anim;

constexpr std::size_t kBrainStemVertices = 34000;
constexpr int kJoints = 64;
constexpr std::size_t kFrames = 120;

struct Mesh {
  std::vector<float> positions, normals;
  Influences influences;
};

// Neighbouring vertices share joints, as in a real rig (so the palette stays in cache like it would).
Mesh make_mesh(std::size_t vertices) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Mesh m;
  m.influences.per_vertex = 4;
  for (std::size_t v = 0; v < vertices; ++v) {
    m.positions.insert(m.positions.end(), {u(rng), u(rng), u(rng)});
    const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng) + 2.0f));
    m.normals.insert(m.normals.end(), {n.x, n.y, n.z});
    const int base = static_cast<int>(v * kJoints / vertices);
    for (int k = 0; k < 4; ++k) {
      m.influences.joints.push_back(static_cast<std::uint16_t>((base + k) % kJoints));
      m.influences.weights.push_back(0.1f + 0.5f * (u(rng) + 1.0f));
    }
  }
  normalise_weights(m.influences, kJoints);
  return m;
}

std::vector<glm::mat4> pose(float t) {
  std::vector<glm::mat4> joints(kJoints);
  for (int j = 0; j < kJoints; ++j)
    joints[j] = glm::translate(glm::mat4(1.0f), glm::vec3(0.01f * j, 0, 0)) *
                glm::mat4_cast(glm::angleAxis(0.3f * std::sin(t + 0.1f * j), glm::normalize(glm::vec3(1, j % 3, 1))));
  return joints;
}

void skin_once(benchmark::State& state, SkinMethod method) {
  const Mesh m = make_mesh(kBrainStemVertices);
  const std::vector<glm::mat4> joints = pose(0.5f);
  std::vector<float> p(m.positions.size()), n(m.normals.size());
  const SkinInput in{m.positions, m.normals, {}, &m.influences};
  for (auto _ : state) {
    const SkinPalette palette(joints, method);
    skin_vertices(in, palette, SkinOutput{p, n, {}}, 0, kBrainStemVertices);
    benchmark::DoNotOptimize(p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kBrainStemVertices));
}

void BM_SkinLinearOneCore(benchmark::State& state) { skin_once(state, SkinMethod::kLinear); }
void BM_SkinDualQuaternionOneCore(benchmark::State& state) { skin_once(state, SkinMethod::kDualQuaternion); }
BENCHMARK(BM_SkinLinearOneCore)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SkinDualQuaternionOneCore)->Unit(benchmark::kMicrosecond);

// 120 frames of a 34k-vertex mesh, as bake-skin --frames runs them: one palette and one output
// buffer per frame, frames spread over threads. Items are vertex-frames.
void BM_BakeBrainStemSizedFrames(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Mesh m = make_mesh(kBrainStemVertices);
  std::vector<std::vector<glm::mat4>> poses;
  for (std::size_t f = 0; f < kFrames; ++f) poses.push_back(pose(0.033f * f));
  std::vector<std::vector<float>> p(kFrames, std::vector<float>(m.positions.size())),
      n(kFrames, std::vector<float>(m.normals.size()));
  const SkinInput in{m.positions, m.normals, {}, &m.influences};
  for (auto _ : state) {
    parallel_for(kFrames, threads, [&](std::size_t f) {
      const SkinPalette palette(poses[f], SkinMethod::kLinear);
      skin_vertices(in, palette, SkinOutput{p[f], n[f], {}}, 0, kBrainStemVertices);
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kFrames * kBrainStemVertices));
}
void thread_counts(benchmark::internal::Benchmark* b) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int t = 1; t < cores; t *= 2) b->Arg(t);
  b->Arg(cores);
}
BENCHMARK(BM_BakeBrainStemSizedFrames)->Apply(thread_counts)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
