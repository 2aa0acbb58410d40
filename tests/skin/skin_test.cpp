// Skinning kernels on data built in code: LBS against hand-written double-precision formulas, weight
// normalisation, morph targets, DQS against LBS, on a twisted joint and its SIMD blocks against its
// one-by-one loop, threads against one thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/skin/skin.h"
#include "support/near.h"

namespace anim::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::mat4 random_rigid(std::mt19937& rng, float scale = 1.0f) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const glm::quat q = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
  glm::mat4 m = glm::mat4_cast(q);
  m = glm::scale(m, glm::vec3(scale));
  m[3] = glm::vec4(u(rng) * 2, u(rng) * 2, u(rng) * 2, 1.0f);
  return m;
}

struct Mesh {
  std::vector<float> positions, normals, tangents;
  Influences influences;
};

// `vertices` random vertices with `per_vertex` random influences over `joints` joints.
Mesh random_mesh(std::mt19937& rng, std::size_t vertices, int per_vertex, int joints) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> j(0, joints - 1);
  Mesh m;
  m.influences.per_vertex = per_vertex;
  for (std::size_t v = 0; v < vertices; ++v) {
    for (int c = 0; c < 3; ++c) m.positions.push_back(u(rng));
    const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 2));
    m.normals.insert(m.normals.end(), {n.x, n.y, n.z});
    const glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(1, 0, 0)));
    m.tangents.insert(m.tangents.end(), {t.x, t.y, t.z, v % 2 ? 1.0f : -1.0f});
    for (int k = 0; k < per_vertex; ++k) {
      m.influences.joints.push_back(static_cast<std::uint16_t>(j(rng)));
      m.influences.weights.push_back(0.5f * (u(rng) + 1.0f));
    }
  }
  normalise_weights(m.influences, joints);
  return m;
}

struct Out {
  std::vector<float> positions, normals, tangents;
  SkinOutput view() { return {positions, normals, tangents}; }
};

Out run(const Mesh& m, std::span<const glm::mat4> joints, SkinMethod method, bool with_normals = true) {
  Out o;
  o.positions.resize(m.positions.size());
  if (with_normals) {
    o.normals.resize(m.normals.size());
    o.tangents.resize(m.tangents.size());
  }
  const SkinInput in{m.positions, with_normals ? std::span<const float>(m.normals) : std::span<const float>(),
                     with_normals ? std::span<const float>(m.tangents) : std::span<const float>(), &m.influences};
  skin_vertices(in, SkinPalette(joints, method), o.view(), 0, m.positions.size() / 3);
  return o;
}

glm::dvec3 at3(const std::vector<float>& v, std::size_t i) { return {v[i * 3], v[i * 3 + 1], v[i * 3 + 2]}; }

// glTF: p' = sum w_i J_i p; n' = normalise(sum w_i J_i^-T n); t' = normalise(sum w_i J_i t), in doubles.
void expect_linear_blend(const Mesh& m, std::span<const glm::mat4> joints, const Out& o) {
  const int per = m.influences.per_vertex;
  for (std::size_t v = 0; v < m.positions.size() / 3; ++v) {
    glm::dvec3 p(0), n(0), t(0);
    for (int k = 0; k < per; ++k) {
      const double w = m.influences.weights[v * per + k];
      const glm::dmat4 j(joints[m.influences.joints[v * per + k]]);
      p += w * glm::dvec3(j * glm::dvec4(at3(m.positions, v), 1.0));
      n += w * (glm::transpose(glm::inverse(glm::dmat3(j))) * at3(m.normals, v));
      t += w * (glm::dmat3(j) * glm::dvec3(m.tangents[v * 4], m.tangents[v * 4 + 1], m.tangents[v * 4 + 2]));
    }
    n = glm::normalize(n);
    t = glm::normalize(t);
    ASSERT_TRUE(vec_near(glm::vec3(at3(o.positions, v)), glm::vec3(p), 1e-5f)) << "vertex " << v;
    ASSERT_TRUE(vec_near(glm::vec3(at3(o.normals, v)), glm::vec3(n), 1e-5f)) << "normal " << v;
    ASSERT_TRUE(
        vec_near(glm::vec3(o.tangents[v * 4], o.tangents[v * 4 + 1], o.tangents[v * 4 + 2]), glm::vec3(t), 1e-5f))
        << "tangent " << v;
    ASSERT_EQ(o.tangents[v * 4 + 3], m.tangents[v * 4 + 3]) << "tangent w is kept";
  }
}

TEST(JointMatrices, AreInverseMeshGlobalTimesJointGlobalTimesInverseBind) {
  std::mt19937 rng(1);
  const glm::mat4 mesh = random_rigid(rng, 2.0f);
  const std::vector<glm::mat4> globals{random_rigid(rng), random_rigid(rng)};
  const std::vector<glm::mat4> binds{random_rigid(rng), random_rigid(rng)};
  std::vector<glm::mat4> out(2);
  joint_matrices(glm::inverse(mesh), globals, binds, out);
  for (int j = 0; j < 2; ++j) {
    const glm::dmat4 expected = glm::inverse(glm::dmat4(mesh)) * glm::dmat4(globals[j]) * glm::dmat4(binds[j]);
    EXPECT_TRUE(mat_near(out[j], glm::mat4(expected), 1e-5f));
  }
}

TEST(NormaliseWeights, ScalesToOneAndZeroesNegatives) {
  Influences inf;
  inf.joints = {0, 1, 2, 3, 0, 1, 0, 0};
  inf.weights = {1, 1, 2, 0, 0.5f, -0.5f, 0.5f, 0};
  const WeightNormalisation r = normalise_weights(inf, 4);
  EXPECT_EQ(r.zero_sum_vertices, 0u);
  EXPECT_EQ(r.rescaled_vertices, 1u);  // vertex 1 sums to 1 once its negative weight is zeroed
  EXPECT_FLOAT_EQ(inf.weights[0], 0.25f);
  EXPECT_FLOAT_EQ(inf.weights[2], 0.5f);
  EXPECT_FLOAT_EQ(inf.weights[4], 0.5f);
  EXPECT_FLOAT_EQ(inf.weights[5], 0.0f);
  EXPECT_FLOAT_EQ(inf.weights[6], 0.5f);
}

TEST(NormaliseWeights, ZeroSumVertexKeepsItsUnskinnedPosition) {
  Mesh m;
  m.positions = {1, 2, 3, 4, 5, 6};
  m.normals = {0, 0, 1, 0, 1, 0};
  m.tangents = {1, 0, 0, 1, 1, 0, 0, -1};
  m.influences.joints = {0, 0, 0, 0, 0, 0, 0, 0};
  m.influences.weights = {0, 0, 0, 0, 1, 0, 0, 0};
  const WeightNormalisation r = normalise_weights(m.influences, 1);
  EXPECT_EQ(r.zero_sum_vertices, 1u);
  EXPECT_EQ(r.first_zero_sum_vertex, 0u);
  const std::vector<glm::mat4> joints{glm::translate(glm::mat4(1.0f), glm::vec3(10, 0, 0))};
  for (const SkinMethod method : {SkinMethod::kLinear, SkinMethod::kDualQuaternion}) {
    const Out o = run(m, joints, method);
    EXPECT_TRUE(vec_near(glm::vec3(at3(o.positions, 0)), glm::vec3(1, 2, 3), 1e-6f));
    EXPECT_TRUE(vec_near(glm::vec3(at3(o.positions, 1)), glm::vec3(14, 5, 6), 1e-6f));
  }
}

TEST(MorphTargets, AddWeightedDeltas) {
  std::vector<float> base{1, 1, 1};
  const std::vector<float> a{1, 0, 0}, b{0, 2, 0};
  const std::vector<std::span<const float>> targets{a, b};
  const std::vector<float> w{0.5f, 0.25f};
  apply_morph_targets(base, targets, w);
  EXPECT_FLOAT_EQ(base[0], 1.5f);
  EXPECT_FLOAT_EQ(base[1], 1.5f);
  EXPECT_FLOAT_EQ(base[2], 1.0f);
}

TEST(LinearBlend, MatchesTheGltfFormulaWithFourAndEightInfluences) {
  std::mt19937 rng(7);
  std::vector<glm::mat4> joints;
  for (int j = 0; j < 12; ++j) joints.push_back(random_rigid(rng, 1.5f));
  for (const int per : {4, 8}) {
    const Mesh m = random_mesh(rng, 500, per, 12);
    const Out o = run(m, joints, SkinMethod::kLinear);
    expect_linear_blend(m, joints, o);
  }
}

TEST(LinearBlend, NonUniformScaleUsesInverseTransposeForNormals) {
  std::mt19937 rng(9);
  std::vector<glm::mat4> joints;
  for (int j = 0; j < 4; ++j) joints.push_back(glm::scale(random_rigid(rng), glm::vec3(1.0f, 3.0f, 0.5f + j)));
  const Mesh m = random_mesh(rng, 300, 4, 4);
  const Out o = run(m, joints, SkinMethod::kLinear);
  expect_linear_blend(m, joints, o);
  // The kernel must not use the position matrix for normals here: the two differ.
  const glm::vec3 wrong = glm::normalize(glm::mat3(joints[0]) * glm::vec3(at3(m.normals, 0)));
  const glm::vec3 right =
      glm::normalize(glm::transpose(glm::inverse(glm::mat3(joints[0]))) * glm::vec3(at3(m.normals, 0)));
  EXPECT_GT(glm::length(wrong - right), 1e-3f);
}

TEST(LinearBlend, PositionsOnlyWhenTheMeshHasNoNormals) {
  std::mt19937 rng(3);
  const std::vector<glm::mat4> joints{random_rigid(rng), random_rigid(rng)};
  const Mesh m = random_mesh(rng, 50, 4, 2);
  const Out full = run(m, joints, SkinMethod::kLinear);
  const Out bare = run(m, joints, SkinMethod::kLinear, false);
  EXPECT_EQ(full.positions, bare.positions);
}

TEST(DualQuaternion, EqualsLinearBlendWhereEveryVertexHasOneInfluence) {
  std::mt19937 rng(11);
  std::vector<glm::mat4> joints;
  for (int j = 0; j < 6; ++j)
    joints.push_back(j % 2 ? random_rigid(rng) : glm::scale(random_rigid(rng), glm::vec3(0.5f, 2.0f, 1.5f)));
  Mesh m = random_mesh(rng, 400, 4, 6);
  for (std::size_t v = 0; v < 400; ++v) {
    m.influences.weights[v * 4] = 1.0f;
    for (int k = 1; k < 4; ++k) m.influences.weights[v * 4 + k] = 0.0f;
  }
  const Out lbs = run(m, joints, SkinMethod::kLinear);
  const Out dqs = run(m, joints, SkinMethod::kDualQuaternion);
  for (std::size_t v = 0; v < 400; ++v) {
    ASSERT_TRUE(vec_near(glm::vec3(at3(dqs.positions, v)), glm::vec3(at3(lbs.positions, v)), 1e-5f)) << v;
    ASSERT_TRUE(vec_near(glm::vec3(at3(dqs.normals, v)), glm::vec3(at3(lbs.normals, v)), 1e-5f)) << v;
    ASSERT_EQ(dqs.tangents[v * 4 + 3], m.tangents[v * 4 + 3]);
  }
}

// The kernel skins whole blocks of eight vertices in SIMD lanes and the rest one by one; a range of
// one vertex takes the one-by-one loop, so skinning vertex by vertex must give the very same bits.
TEST(DualQuaternion, EightVertexBlocksEqualTheOneByOneLoopBitForBit) {
  std::mt19937 rng(11);
  for (const float scale : {1.0f, 1.5f}) {
    std::vector<glm::mat4> joints;
    for (int j = 0; j < 12; ++j) joints.push_back(random_rigid(rng, scale));
    if (scale != 1.0f) joints[3] = glm::scale(joints[3], glm::vec3(1.0f, 0.5f, 2.0f));
    for (const int per : {4, 8}) {
      Mesh m = random_mesh(rng, 203, per, 12);
      // Equal weights (the first heaviest picks the hemisphere) and a vertex without influence.
      for (int k = 0; k < per; ++k) m.influences.weights[5 * per + k] = 1.0f / static_cast<float>(per);
      for (int k = 0; k < per; ++k) m.influences.weights[9 * per + k] = 0.0f;
      normalise_weights(m.influences, joints.size());
      for (const bool with_normals : {true, false}) {
        const SkinPalette palette(joints, SkinMethod::kDualQuaternion);
        ASSERT_EQ(palette.has_scale(), scale != 1.0f);
        const Out blocks = run(m, joints, SkinMethod::kDualQuaternion, with_normals);
        Out single = blocks;
        std::fill(single.positions.begin(), single.positions.end(), 0.0f);
        std::fill(single.normals.begin(), single.normals.end(), 0.0f);
        std::fill(single.tangents.begin(), single.tangents.end(), 0.0f);
        const SkinInput in{m.positions, with_normals ? std::span<const float>(m.normals) : std::span<const float>(),
                           with_normals ? std::span<const float>(m.tangents) : std::span<const float>(), &m.influences};
        for (std::size_t v = 0; v < m.positions.size() / 3; ++v) skin_vertices(in, palette, single.view(), v, v + 1);
        const auto same = [](const std::vector<float>& a, const std::vector<float>& b) {
          return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
        };
        EXPECT_TRUE(same(blocks.positions, single.positions)) << "scale " << scale << ", " << per << " influences";
        EXPECT_TRUE(same(blocks.normals, single.normals)) << "scale " << scale << ", " << per << " influences";
        EXPECT_TRUE(same(blocks.tangents, single.tangents)) << "scale " << scale << ", " << per << " influences";
      }
    }
  }
}

TEST(DualQuaternion, HandlesQuaternionsOnOppositeHemispheres) {
  // Two joints with the same rotation stored as q and -q must blend to that rotation.
  const glm::quat q = glm::angleAxis(0.3f, glm::vec3(0, 1, 0));
  const std::vector<glm::mat4> joints{glm::mat4_cast(q), glm::mat4_cast(-q)};
  Mesh m;
  m.positions = {1, 0, 0};
  m.influences.joints = {0, 1, 0, 0};
  m.influences.weights = {0.5f, 0.5f, 0, 0};
  const Out o = run(m, joints, SkinMethod::kDualQuaternion, false);
  EXPECT_TRUE(vec_near(glm::vec3(at3(o.positions, 0)), q * glm::vec3(1, 0, 0), 1e-6f));
}

// A cylinder along x, bone 0 fixed, bone 1 (from x = 1) twisted about x; weights blend over [0.5, 1.5].
// Returns the area of the ring at x = 1 (weights 0.5/0.5) over its rest area.
double twisted_ring_area_ratio(SkinMethod method, double twist_rad) {
  constexpr int kRing = 32;
  Mesh m;
  m.influences.per_vertex = 4;
  for (int r = 0; r <= 8; ++r) {
    const float x = r * 0.25f;
    const float w1 = std::clamp(x - 0.5f, 0.0f, 1.0f);
    for (int k = 0; k < kRing; ++k) {
      const double a = 2 * kPi * k / kRing;
      m.positions.insert(m.positions.end(),
                         {x, 0.5f * static_cast<float>(std::cos(a)), 0.5f * static_cast<float>(std::sin(a))});
      m.influences.joints.insert(m.influences.joints.end(), {0, 1, 0, 0});
      m.influences.weights.insert(m.influences.weights.end(), {1 - w1, w1, 0, 0});
    }
  }
  const glm::mat4 twist = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0)) *
                          glm::mat4_cast(glm::angleAxis(static_cast<float>(twist_rad), glm::vec3(1, 0, 0))) *
                          glm::translate(glm::mat4(1.0f), glm::vec3(-1, 0, 0));
  const std::vector<glm::mat4> joints{glm::mat4(1.0f), twist};
  const Out o = run(m, joints, method, false);
  auto ring_area = [&](const std::vector<float>& p) {
    double area = 0;
    const std::size_t first = 4 * kRing;  // ring at x = 1
    for (int k = 0; k < kRing; ++k) {
      const std::size_t a = (first + k) * 3, b = (first + (k + 1) % kRing) * 3;
      area += 0.5 * (static_cast<double>(p[a + 1]) * p[b + 2] - static_cast<double>(p[b + 1]) * p[a + 2]);
    }
    return std::fabs(area);
  };
  return ring_area(o.positions) / ring_area(m.positions);
}

TEST(DualQuaternion, KeepsTheCrossSectionOfATwistedJointWhereLinearBlendCollapsesIt) {
  const double twist_rad = 150.0 * kPi / 180.0;
  const double lbs = twisted_ring_area_ratio(SkinMethod::kLinear, twist_rad);
  const double dqs = twisted_ring_area_ratio(SkinMethod::kDualQuaternion, twist_rad);
  // LBS averages p and R p: the ring shrinks by cos(twist / 2), its area by the square.
  EXPECT_NEAR(lbs, std::pow(std::cos(twist_rad / 2), 2), 1e-4);
  EXPECT_LT(lbs, 0.1);
  EXPECT_NEAR(dqs, 1.0, 1e-4);
  std::printf("twisted ring area / rest area at %.0f deg: LBS %.4f, DQS %.4f\n", twist_rad * 180 / kPi, lbs, dqs);
}

TEST(Parallel, ThreadsGiveTheSameBytesAsOneThread) {
  std::mt19937 rng(5);
  std::vector<glm::mat4> joints;
  for (int j = 0; j < 20; ++j) joints.push_back(random_rigid(rng));
  const Mesh m = random_mesh(rng, 70000, 4, 20);
  for (const SkinMethod method : {SkinMethod::kLinear, SkinMethod::kDualQuaternion}) {
    const Out one = run(m, joints, method);
    Out many;
    many.positions.resize(m.positions.size());
    many.normals.resize(m.normals.size());
    many.tangents.resize(m.tangents.size());
    skin_vertices_parallel({m.positions, m.normals, m.tangents, &m.influences}, SkinPalette(joints, method),
                           many.view(), 4);
    EXPECT_EQ(one.positions, many.positions);
    EXPECT_EQ(one.normals, many.normals);
    EXPECT_EQ(one.tangents, many.tangents);
  }
}

TEST(Parallel, ForRunsEveryIndexOnce) {
  for (const int threads : {0, 1, 3, 64}) {
    std::vector<std::atomic<int>> hits(101);
    parallel_for(hits.size(), threads, [&](std::size_t i) { ++hits[i]; });
    for (std::size_t i = 0; i < hits.size(); ++i)
      ASSERT_EQ(hits[i].load(), 1) << i << " with " << threads << " threads";
  }
}

}  // namespace
}  // namespace anim::test
