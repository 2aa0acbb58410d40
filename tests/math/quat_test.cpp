// Unit and fixed-seed property tests for libanim/math/quat: the one slerp (its nlerp threshold
// included) and the one angle between rotations.
#include "libanim/math/quat.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "support/near.h"

namespace anim {
namespace {

constexpr unsigned kSeed = 20261222u;
constexpr int kCases = 2000;
constexpr float kPi = std::numbers::pi_v<float>;

// Uniformly distributed rotations (Shoemake's subgroup algorithm).
glm::quat random_rotation(std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float u1 = unit(rng), u2 = 2 * kPi * unit(rng), u3 = 2 * kPi * unit(rng);
  const float s1 = std::sqrt(1 - u1), s2 = std::sqrt(u1);
  return glm::normalize(glm::quat(s2 * std::cos(u3), s1 * std::sin(u2), s1 * std::cos(u2), s2 * std::sin(u3)));
}

// A direction (not normalised) with components in [lo, hi).
glm::vec3 random_vec(std::mt19937& rng, float lo, float hi) {
  std::uniform_real_distribution<float> d(lo, hi);
  const float x = d(rng), y = d(rng);
  return {x, y, d(rng)};
}

glm::quat axis_angle(float angle_rad, const glm::vec3& axis) { return glm::angleAxis(angle_rad, glm::normalize(axis)); }

using test::kLooseTolerance;
using test::kUnitTolerance;
using test::quat_equal_up_to_sign;
using test::vec_near;

// Slerp in double by the textbook formula, on the shortest path.
glm::dquat exact_slerp(glm::dquat a, glm::dquat b, double u) {
  double d = glm::dot(a, b);
  if (d < 0) {
    b = -b;
    d = -d;
  }
  const double arc = std::acos(std::min(1.0, d));
  if (arc < 1e-12) return a;
  return glm::normalize(a * (std::sin((1 - u) * arc) / std::sin(arc)) + b * (std::sin(u * arc) / std::sin(arc)));
}

TEST(SlerpShortest, EndpointsAreTheInputs) {
  std::mt19937 rng(kSeed + 8);
  for (int i = 0; i < 500; ++i) {
    const glm::quat a = random_rotation(rng);
    const glm::quat b = random_rotation(rng);
    ASSERT_TRUE(quat_equal_up_to_sign(slerp_shortest(a, b, 0.0f), a, kLooseTolerance)) << "case " << i;
    ASSERT_TRUE(quat_equal_up_to_sign(slerp_shortest(a, b, 1.0f), b, kLooseTolerance)) << "case " << i;
  }
}

TEST(SlerpShortest, HalfwayIsHalfTheAngle) {
  const glm::quat a(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::quat b = axis_angle(kPi / 2.0f, {0.0f, 0.0f, 1.0f});
  EXPECT_TRUE(
      quat_equal_up_to_sign(slerp_shortest(a, b, 0.5f), axis_angle(kPi / 4.0f, {0.0f, 0.0f, 1.0f}), kUnitTolerance));
  EXPECT_TRUE(
      quat_equal_up_to_sign(slerp_shortest(a, b, 0.25f), axis_angle(kPi / 8.0f, {0.0f, 0.0f, 1.0f}), kUnitTolerance));
}

TEST(SlerpShortest, NegatedEndGoesTheShortWay) {
  // -b is the same 90 degree turn as b, but dot(a, -b) < 0; a naive slerp would turn -135 degrees halfway.
  const glm::quat a(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::quat b = -axis_angle(kPi / 2.0f, {0.0f, 0.0f, 1.0f});
  ASSERT_LT(glm::dot(a, b), 0.0f);
  const glm::quat half = slerp_shortest(a, b, 0.5f);
  EXPECT_TRUE(vec_near(half * glm::vec3(1.0f, 0.0f, 0.0f), {std::sqrt(0.5f), std::sqrt(0.5f), 0.0f}, kUnitTolerance));
}

TEST(SlerpShortest, CrossesThe180DegreeSeamTheShortWay) {
  // 170 and -170 degrees about z are 20 degrees apart through 180; the long way passes through 0.
  // (angleAxis(190 degrees) would already be the quaternion on a's side; -170 is the same turn on the other.)
  const glm::quat a = axis_angle(kPi * 170.0f / 180.0f, {0.0f, 0.0f, 1.0f});
  const glm::quat b = axis_angle(-kPi * 170.0f / 180.0f, {0.0f, 0.0f, 1.0f});
  ASSERT_LT(glm::dot(a, b), 0.0f);
  const glm::quat half = slerp_shortest(a, b, 0.5f);
  EXPECT_TRUE(vec_near(half * glm::vec3(1.0f, 0.0f, 0.0f), {-1.0f, 0.0f, 0.0f}, kLooseTolerance));
}

TEST(SlerpShortest, AngleGrowsLinearlyAlongTheShortestArc) {
  std::mt19937 rng(kSeed + 9);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < kCases; ++i) {
    const glm::quat a = random_rotation(rng);
    const glm::quat b = random_rotation(rng);
    const float u = unit(rng);
    // Rotation angle between two unit quaternions, taking q ~ -q: 2 acos |dot|.
    auto angle = [](const glm::quat& p, const glm::quat& q) {
      return 2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(p, q))));
    };
    const glm::quat r = slerp_shortest(a, b, u);
    const float total = angle(a, b);
    ASSERT_LE(total, kPi + 1e-3f);
    // acos loses precision near 0, so compare with a tolerance in radians suited to that.
    ASSERT_NEAR(angle(a, r), u * total, 2e-3f) << "case " << i;
    ASSERT_NEAR(angle(r, b), (1.0f - u) * total, 2e-3f) << "case " << i;
  }
}

TEST(SlerpShortest, ResultIsUnitLength) {
  std::mt19937 rng(kSeed + 10);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < kCases; ++i) {
    const glm::quat r = slerp_shortest(random_rotation(rng), random_rotation(rng), unit(rng));
    ASSERT_NEAR(glm::length(r), 1.0f, kUnitTolerance) << "case " << i;
  }
}

TEST(SlerpShortest, NearlyEqualQuaternionsGiveNoNaN) {
  std::mt19937 rng(kSeed + 11);
  for (int i = 0; i < 500; ++i) {
    const glm::quat a = random_rotation(rng);
    const float tiny_rad = (i % 2 == 0) ? 1e-7f : 1e-4f;
    const glm::quat near_a = glm::normalize(a * axis_angle(tiny_rad, random_vec(rng, 0.1f, 1.0f)));
    for (const glm::quat& b : {a, -a, near_a, -near_a}) {
      for (float u : {0.0f, 0.3f, 0.5f, 1.0f}) {
        const glm::quat r = slerp_shortest(a, b, u);
        ASSERT_FALSE(std::isnan(r.w) || std::isnan(r.x) || std::isnan(r.y) || std::isnan(r.z)) << "case " << i;
        ASSERT_NEAR(glm::length(r), 1.0f, kUnitTolerance) << "case " << i;
        ASSERT_TRUE(quat_equal_up_to_sign(r, a, 1e-3f)) << "case " << i;
      }
    }
  }
}

TEST(SlerpShortest, StaysWithinFloatNoiseOfExactSlerpOnBothSidesOfTheNlerpThreshold) {
  // Key pairs whose |dot| straddles kNlerpMinDot (arcs from 0.1x to 10x the threshold's) and wide
  // ones: the result is the exact slerp to float noise, so the switch to nlerp cannot be seen.
  std::mt19937 rng(kSeed + 12);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_real_distribution<float> log_scale(-1.0f, 1.0f);
  const float threshold_arc = std::acos(kNlerpMinDot);
  int lerped = 0;
  for (int i = 0; i < kCases; ++i) {
    const glm::quat a = random_rotation(rng);
    const float arc = i % 4 == 0 ? unit(rng) * kPi / 2 : threshold_arc * std::pow(10.0f, log_scale(rng));
    const glm::quat b = glm::normalize(a * axis_angle(2 * arc, random_vec(rng, -1.0f, 1.0f)));
    const float d = std::fabs(glm::dot(a, b));
    if (slerp_is_lerp(d)) ++lerped;
    const float u = unit(rng);
    const glm::quat r = slerp_shortest(a, b, u);
    const glm::dquat e = exact_slerp(glm::dquat(a), glm::dquat(b), u);
    ASSERT_LT(quat_angle_rad(glm::dquat(r), e), 4e-7) << "case " << i << ", |dot| " << d;
  }
  // Both branches ran.
  EXPECT_GT(lerped, kCases / 8);
  EXPECT_LT(lerped, kCases / 2);
}

TEST(SlerpShortest, TheThresholdIsWhereNlerpStaysBelowFloatPrecision) {
  // At the threshold's arc nlerp's largest turn away from slerp (at u ~ 0.21 and 0.79) is under
  // float's half-ulp at 1; at 0.9995 it would not be.
  const auto nlerp_deviation = [](double arc) {
    double worst = 0;
    for (int i = 0; i <= 1000; ++i) {
      const double u = i / 1000.0;
      worst = std::max(worst, std::fabs(std::atan2(u * std::sin(arc), (1 - u) + u * std::cos(arc)) - u * arc));
    }
    return worst;
  };
  const double half_ulp = std::ldexp(1.0, -24);
  EXPECT_LT(nlerp_deviation(std::acos(double(kNlerpMinDot))), half_ulp);
  EXPECT_GT(nlerp_deviation(std::acos(0.9995)), 4 * half_ulp);
}

TEST(SlerpShortest, GlmAndGltfOrderGiveTheSameBits) {
  std::mt19937 rng(kSeed + 13);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    const glm::quat a = random_rotation(rng), b = random_rotation(rng);
    const float u = unit(rng);
    const float xa[4] = {a.x, a.y, a.z, a.w}, xb[4] = {b.x, b.y, b.z, b.w};
    float out[4];
    slerp_shortest_xyzw(xa, xb, u, out);
    const glm::quat r = slerp_shortest(a, b, u);
    ASSERT_EQ(std::bit_cast<std::uint32_t>(r.x), std::bit_cast<std::uint32_t>(out[0])) << "case " << i;
    ASSERT_EQ(std::bit_cast<std::uint32_t>(r.y), std::bit_cast<std::uint32_t>(out[1])) << "case " << i;
    ASSERT_EQ(std::bit_cast<std::uint32_t>(r.z), std::bit_cast<std::uint32_t>(out[2])) << "case " << i;
    ASSERT_EQ(std::bit_cast<std::uint32_t>(r.w), std::bit_cast<std::uint32_t>(out[3])) << "case " << i;
  }
}

TEST(SlerpShortest, ZeroQuaternionGivesTheIdentity) {
  const float zero[4] = {0, 0, 0, 0};
  float out[4];
  slerp_shortest_xyzw(zero, zero, 0.5f, out);
  EXPECT_EQ(out[0], 0.0f);
  EXPECT_EQ(out[3], 1.0f);
}

TEST(QuatAngle, KnownAnglesFromTinyToHalfATurn) {
  for (const double angle : {1e-7, 1e-5, 0.01, 0.5, 1.0, 2.0, 3.0, 3.14159}) {
    const glm::dquat a = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)));
    const glm::dquat b = a * glm::angleAxis(angle, glm::normalize(glm::dvec3(-2, 1, 0.5)));
    EXPECT_NEAR(quat_angle_rad(a, b), angle, 1e-12 + 1e-9 * angle) << angle;
    EXPECT_NEAR(quat_angle_rad(b, a), angle, 1e-12 + 1e-9 * angle) << angle;
    // q and -q are one rotation; scale does not matter.
    EXPECT_NEAR(quat_angle_rad(a, -b), angle, 1e-12 + 1e-9 * angle) << angle;
    EXPECT_NEAR(quat_angle_rad(a * 3.0, b * 0.25), angle, 1e-12 + 1e-9 * angle) << angle;
  }
}

TEST(QuatAngle, KeepsTheDigitsThatAcosLosesNearZero) {
  // A float rotation of 1e-4 rad: 2 acos |dot| in float sees dot == 1 and answers 0.
  const glm::quat a = axis_angle(0.7f, {0, 1, 0});
  const glm::quat b = a * axis_angle(1e-4f, {1, 0, 0});
  ASSERT_EQ(2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(a, b)))), 0.0f);
  EXPECT_NEAR(quat_angle_rad(a, b), 1e-4, 1e-6);
}

TEST(QuatAngle, AgreesWithTwoAcosDotWhereThatIsAccurate) {
  std::mt19937 rng(kSeed + 14);
  for (int i = 0; i < kCases; ++i) {
    const glm::quat a = random_rotation(rng), b = random_rotation(rng);
    const glm::dquat da(a), db(b);
    const double d = std::fabs(glm::dot(glm::normalize(da), glm::normalize(db)));
    if (d > 0.99) continue;  // acos's slope grows without bound near 1
    const double expected = 2 * std::acos(d);
    ASSERT_NEAR(quat_angle_rad(a, b), expected, 1e-9) << "case " << i;
    const float xa[4] = {a.x, a.y, a.z, a.w}, xb[4] = {b.x, b.y, b.z, b.w};
    ASSERT_EQ(quat_angle_rad(xa, xb), quat_angle_rad(a, b)) << "case " << i;
  }
}

TEST(QuatAngle, ZeroQuaternionGivesZero) {
  EXPECT_EQ(quat_angle_rad(glm::dquat(0, 0, 0, 0), glm::dquat(1, 0, 0, 0)), 0.0);
  EXPECT_EQ(quat_angle_rad(glm::dquat(1, 0, 0, 0), glm::dquat(0, 0, 0, 0)), 0.0);
}

}  // namespace
}  // namespace anim
