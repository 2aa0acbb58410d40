// Unit and fixed-seed property tests for libanim/math/transform: compose against glTF's node matrix, inverse.
#include "libanim/math/transform.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "support/near.h"

namespace anim {
namespace {

using test::kLooseTolerance;
using test::kPositionTolerance_m;
using test::kUnitTolerance;
using test::mat_near;
using test::quat_equal_up_to_sign;
using test::vec_near;

constexpr unsigned kSeed = 20240611u;
constexpr int kCases = 2000;
constexpr float kPi = std::numbers::pi_v<float>;

glm::quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  return glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
}

glm::vec3 random_vec(std::mt19937& rng, float lo, float hi) {
  std::uniform_real_distribution<float> d(lo, hi);
  return {d(rng), d(rng), d(rng)};
}

enum class ScaleKind { kUniform, kNonUniform };

Transform random_transform(std::mt19937& rng, ScaleKind kind) {
  Transform t;
  t.translation = random_vec(rng, -5.0f, 5.0f);
  t.rotation = random_rotation(rng);
  if (kind == ScaleKind::kUniform) {
    t.scale = glm::vec3(std::uniform_real_distribution<float>(0.25f, 3.0f)(rng));
  } else {
    t.scale = random_vec(rng, 0.25f, 3.0f);
  }
  return t;
}

glm::quat axis_angle(float angle_rad, const glm::vec3& axis) { return glm::angleAxis(angle_rad, glm::normalize(axis)); }

// Tolerance for values of order `magnitude` after a few float products.
float relative_tolerance(float magnitude) { return kLooseTolerance * std::max(1.0f, magnitude); }

float max_abs(const glm::mat4& m) {
  float r = 0.0f;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r = std::max(r, std::fabs(m[c][k]));
  return r;
}

TEST(ToMatrix, IdentityTransformIsIdentityMatrix) {
  EXPECT_TRUE(mat_near(to_matrix(Transform{}), glm::mat4(1.0f), kUnitTolerance));
}

TEST(ToMatrix, IsTranslateRotateScaleInThatOrder) {
  std::mt19937 rng(kSeed);
  for (int i = 0; i < 200; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kNonUniform);
    const glm::mat4 expected = glm::translate(glm::mat4(1.0f), t.translation) * glm::mat4_cast(t.rotation) *
                               glm::scale(glm::mat4(1.0f), t.scale);
    ASSERT_TRUE(mat_near(to_matrix(t), expected, relative_tolerance(max_abs(expected)))) << "case " << i;
  }
}

TEST(Compose, HandComputedExample) {
  Transform parent;
  parent.translation = {1.0f, 0.0f, 0.0f};
  parent.rotation = axis_angle(kPi / 2.0f, {0.0f, 0.0f, 1.0f});
  parent.scale = glm::vec3(2.0f);
  Transform child;
  child.translation = {1.0f, 0.0f, 0.0f};
  child.rotation = axis_angle(kPi / 2.0f, {0.0f, 0.0f, 1.0f});
  child.scale = {1.0f, 3.0f, 1.0f};

  const Transform c = compose(parent, child);
  // The child's offset (1,0,0) is scaled to 2, turned onto +y, then moved by the parent's (1,0,0).
  EXPECT_TRUE(vec_near(c.translation, {1.0f, 2.0f, 0.0f}, kPositionTolerance_m));
  EXPECT_TRUE(quat_equal_up_to_sign(c.rotation, axis_angle(kPi, {0.0f, 0.0f, 1.0f}), kUnitTolerance));
  EXPECT_TRUE(vec_near(c.scale, {2.0f, 6.0f, 2.0f}, kUnitTolerance));
}

TEST(Compose, RotationOrderIsParentTimesChild) {
  // Non-commuting rotations tell the two orders apart.
  Transform parent;
  parent.rotation = axis_angle(kPi / 2.0f, {0.0f, 0.0f, 1.0f});
  Transform child;
  child.rotation = axis_angle(kPi / 2.0f, {1.0f, 0.0f, 0.0f});
  const Transform c = compose(parent, child);
  EXPECT_TRUE(quat_equal_up_to_sign(c.rotation, parent.rotation * child.rotation, kUnitTolerance));
  EXPECT_FALSE(quat_equal_up_to_sign(c.rotation, child.rotation * parent.rotation, 1e-3f));
}

TEST(Compose, IdentityIsNeutral) {
  std::mt19937 rng(kSeed);
  for (int i = 0; i < 100; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kNonUniform);
    for (const Transform& c : {compose(Transform{}, t), compose(t, Transform{})}) {
      EXPECT_TRUE(vec_near(c.translation, t.translation, kPositionTolerance_m));
      EXPECT_TRUE(quat_equal_up_to_sign(c.rotation, t.rotation, kUnitTolerance));
      EXPECT_TRUE(vec_near(c.scale, t.scale, kUnitTolerance));
    }
  }
}

// The property the header promises: compose is glTF's node matrix product for a uniform parent scale.
TEST(Compose, MatchesGltfMatrixProductForUniformParentScale) {
  std::mt19937 rng(kSeed);
  for (int i = 0; i < kCases; ++i) {
    const Transform parent = random_transform(rng, ScaleKind::kUniform);
    const Transform child = random_transform(rng, ScaleKind::kNonUniform);
    const glm::mat4 expected = to_matrix(parent) * to_matrix(child);
    ASSERT_TRUE(mat_near(to_matrix(compose(parent, child)), expected, relative_tolerance(max_abs(expected))))
        << "case " << i;
  }
}

TEST(Compose, TranslationMatchesMatrixProductEvenForNonUniformParentScale) {
  // Only the linear part of a TRS product is inexact under non-uniform scale; the origin is not.
  std::mt19937 rng(kSeed + 1);
  for (int i = 0; i < kCases; ++i) {
    const Transform parent = random_transform(rng, ScaleKind::kNonUniform);
    const Transform child = random_transform(rng, ScaleKind::kNonUniform);
    const glm::vec3 expected(to_matrix(parent) * to_matrix(child)[3]);
    ASSERT_TRUE(vec_near(compose(parent, child).translation, expected, relative_tolerance(glm::length(expected))))
        << "case " << i;
  }
}

TEST(Compose, IsAssociativeForUniformScale) {
  std::mt19937 rng(kSeed + 2);
  for (int i = 0; i < kCases; ++i) {
    const Transform a = random_transform(rng, ScaleKind::kUniform);
    const Transform b = random_transform(rng, ScaleKind::kUniform);
    const Transform c = random_transform(rng, ScaleKind::kNonUniform);
    const glm::mat4 left = to_matrix(compose(compose(a, b), c));
    const glm::mat4 right = to_matrix(compose(a, compose(b, c)));
    ASSERT_TRUE(mat_near(left, right, relative_tolerance(max_abs(left)))) << "case " << i;
  }
}

TEST(Inverse, ComposesToIdentityOnBothSides) {
  std::mt19937 rng(kSeed + 3);
  for (int i = 0; i < kCases; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kUniform);
    for (const Transform& id : {compose(inverse(t), t), compose(t, inverse(t))}) {
      ASSERT_TRUE(vec_near(id.translation, glm::vec3(0.0f), kLooseTolerance)) << "case " << i;
      ASSERT_TRUE(quat_equal_up_to_sign(id.rotation, glm::quat(1.0f, 0.0f, 0.0f, 0.0f), kLooseTolerance))
          << "case " << i;
      ASSERT_TRUE(vec_near(id.scale, glm::vec3(1.0f), kLooseTolerance)) << "case " << i;
    }
  }
}

TEST(Inverse, MatrixIsInverseMatrixForUniformScale) {
  std::mt19937 rng(kSeed + 4);
  for (int i = 0; i < kCases; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kUniform);
    const glm::mat4 expected = glm::inverse(to_matrix(t));
    ASSERT_TRUE(mat_near(to_matrix(inverse(t)), expected, relative_tolerance(max_abs(expected)))) << "case " << i;
  }
}

TEST(Inverse, UndoesTransformPoint) {
  std::mt19937 rng(kSeed + 5);
  for (int i = 0; i < kCases; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kUniform);
    const glm::vec3 p = random_vec(rng, -10.0f, 10.0f);
    ASSERT_TRUE(vec_near(transform_point(inverse(t), transform_point(t, p)), p, relative_tolerance(10.0f)))
        << "case " << i;
  }
}

TEST(FromMatrix, RoundTripsPositiveNonUniformScale) {
  std::mt19937 rng(kSeed + 6);
  for (int i = 0; i < kCases; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kNonUniform);
    const Transform back = from_matrix(to_matrix(t));
    ASSERT_TRUE(vec_near(back.translation, t.translation, kPositionTolerance_m)) << "case " << i;
    ASSERT_TRUE(vec_near(back.scale, t.scale, kLooseTolerance)) << "case " << i;
    ASSERT_TRUE(quat_equal_up_to_sign(back.rotation, t.rotation, kLooseTolerance)) << "case " << i;
    ASSERT_NEAR(glm::length(back.rotation), 1.0f, kUnitTolerance) << "case " << i;
  }
}

TEST(FromMatrix, MirrorKeepsTheMatrix) {
  Transform t;
  t.translation = {1.0f, 2.0f, 3.0f};
  t.rotation = axis_angle(0.7f, {1.0f, 2.0f, 3.0f});
  t.scale = {-2.0f, 1.0f, 0.5f};
  const glm::mat4 m = to_matrix(t);
  const Transform back = from_matrix(m);
  EXPECT_LT(back.scale.x, 0.0f);
  EXPECT_TRUE(mat_near(to_matrix(back), m, kLooseTolerance));
}

TEST(TransformPoint, MatchesMatrix) {
  std::mt19937 rng(kSeed + 7);
  for (int i = 0; i < kCases; ++i) {
    const Transform t = random_transform(rng, ScaleKind::kNonUniform);
    const glm::vec3 p = random_vec(rng, -10.0f, 10.0f);
    const glm::vec3 expected(to_matrix(t) * glm::vec4(p, 1.0f));
    ASSERT_TRUE(vec_near(transform_point(t, p), expected, relative_tolerance(glm::length(expected)))) << "case " << i;
  }
}

TEST(TransformPoint, ScalesThenRotatesThenTranslates) {
  Transform t;
  t.translation = {0.0f, 0.0f, 5.0f};
  t.rotation = axis_angle(kPi / 2.0f, {0.0f, 0.0f, 1.0f});
  t.scale = {2.0f, 1.0f, 1.0f};
  EXPECT_TRUE(vec_near(transform_point(t, {1.0f, 0.0f, 0.0f}), {0.0f, 2.0f, 5.0f}, kPositionTolerance_m));
}

}  // namespace
}  // namespace anim
