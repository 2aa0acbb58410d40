// Tests for rotation key spacing: the closed-form nlerp bound against a numerical search, added keys
// as exact slerp samples, short turns untouched, seams-only spacing, and nlerp within the stated angle.
#include "libanim/track/rotation_spacing.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <gtest/gtest.h>

#include "libanim/core/limits.h"
#include "libanim/math/quat.h"
#include "libanim/track/validate.h"
#include "support/tracks.h"

namespace anim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<float> quat_values(std::initializer_list<glm::quat> qs) {
  std::vector<float> v;
  for (const glm::quat& q : qs) v.insert(v.end(), {q.x, q.y, q.z, q.w});
  return v;
}

glm::quat turn_deg(double deg, glm::vec3 axis = {0, 0, 1}) {
  return glm::angleAxis(static_cast<float>(deg * kDeg), glm::normalize(axis));
}

// What a player that lerps components and normalises (Blender's importer) shows at t.
std::vector<float> nlerp_at(const Track& t, float time) {
  std::size_t k = 0;
  while (k + 2 < t.key_count() && t.times[k + 1] <= time) ++k;
  const double u = std::clamp((static_cast<double>(time) - t.times[k]) / (t.times[k + 1] - t.times[k]), 0.0, 1.0);
  std::vector<float> q(4);
  double len = 0;
  double v[4];
  for (int i = 0; i < 4; ++i) {
    v[i] = (1 - u) * t.key_value(k)[i] + u * t.key_value(k + 1)[i];
    len += v[i] * v[i];
  }
  for (int i = 0; i < 4; ++i) q[i] = static_cast<float>(v[i] / std::sqrt(len));
  return q;
}

// Largest angle between the slerp of `reference` and the nlerp of `played` at n instants.
double worst_nlerp_angle_rad(const Track& reference, const Track& played, int n) {
  double worst = 0;
  for (int i = 0; i <= n; ++i) {
    const float time = reference.start_s() + (reference.end_s() - reference.start_s()) * static_cast<float>(i) / n;
    worst = std::max(worst, quat_angle_rad(at(reference, time).data(), nlerp_at(played, time).data()));
  }
  return worst;
}

TEST(NlerpBound, ClosedFormMatchesANumericalSearchOfTheWorstInstant) {
  for (const double deg : {1.0, 4.0, 10.0, 34.0, 60.0, 90.0, 150.0, 179.0}) {
    const double theta = deg * kDeg;
    const double half = theta / 2;  // the quaternions' arc
    double worst = 0;
    for (int i = 1; i < 200000; ++i) {
      const double t = i / 200000.0;
      const double lerp_arc = std::atan2(t * std::sin(half), 1 - t + t * std::cos(half));
      worst = std::max(worst, 2 * std::fabs(lerp_arc - t * half));
    }
    EXPECT_NEAR(nlerp_max_deviation_rad(theta), worst, 1e-9 + 1e-6 * worst) << deg << " deg";
    // The small-angle form theta^3 / (144 sqrt 3) is a lower bound, tight for small turns.
    EXPECT_GE(nlerp_max_deviation_rad(theta), std::pow(theta, 3) / (144 * std::sqrt(3.0)) * (1 - 1e-9));
  }
  EXPECT_EQ(nlerp_max_deviation_rad(0.0), 0.0);
}

TEST(NlerpBound, TheKeyAngleConstantKeepsTheStatedAgreement) {
  EXPECT_LE(nlerp_max_deviation_rad(kMaxKeyAngle_rad), kPlayerAgreement_deg * kDeg);
  // And it is not far from the widest angle that does (34.41 deg): no needless keys.
  EXPECT_GT(nlerp_max_deviation_rad(kMaxKeyAngle_rad), 0.9 * kPlayerAgreement_deg * kDeg);
  EXPECT_GT(nlerp_max_deviation_rad(35 * kDeg), kPlayerAgreement_deg * kDeg);
}

TEST(RotationSpacing, ShortTurnsKeepTheirTwoKeys) {
  Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f},
                 quat_values({turn_deg(0), turn_deg(kMaxKeyAngle_deg - 0.5)}));
  const Track before = t;
  ASSERT_TRUE(space_rotation_keys(t, "test"));
  EXPECT_EQ(t.times, before.times);
  EXPECT_EQ(t.values, before.values);
  EXPECT_EQ(spaced_key_count(t), 2u);
}

TEST(RotationSpacing, AWideTurnGetsSlerpSamplesAtEqualSteps) {
  Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 0.9f},
                 quat_values({turn_deg(0), turn_deg(100, {1, 2, 0.5})}));
  const Track before = t;
  EXPECT_EQ(spaced_key_count(t), 4u);  // 100 / 34 -> 3 parts
  auto added = space_rotation_keys(t, "test");
  ASSERT_TRUE(added);
  EXPECT_EQ(*added, 2u);
  ASSERT_TRUE(validate_track(t));
  const double end = 0.9f;  // the key time as stored; added times are its thirds, rounded once
  EXPECT_EQ(t.times, (std::vector<float>{0.0f, static_cast<float>(end / 3), static_cast<float>(end * 2 / 3), 0.9f}));
  for (std::size_t k = 0; k < t.key_count(); ++k) {
    const std::vector<float> expected = at(before, t.times[k]);
    for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(t.key_value(k)[i], expected[static_cast<std::size_t>(i)]);
  }
  for (std::size_t k = 0; k + 1 < t.key_count(); ++k)
    EXPECT_LE(quat_angle_rad(t.key_value(k), t.key_value(k + 1)), kMaxKeyAngle_rad);
}

TEST(RotationSpacing, KeysAcrossHemispheresAreAlignedSoNlerpTakesTheShortWay) {
  const glm::quat b = -turn_deg(20);
  Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f}, quat_values({turn_deg(0), b}));
  ASSERT_TRUE(space_rotation_keys(t, "test"));
  EXPECT_EQ(t.key_count(), 2u);
  EXPECT_FLOAT_EQ(t.key_value(1)[3], -b.w);  // the same rotation, on the first key's side
  EXPECT_LT(worst_nlerp_angle_rad(t, t, 400), kPlayerAgreement_deg * kDeg);
}

TEST(RotationSpacing, OnlyLinearRotationTracksChange) {
  Track step =
      make(Interpolation::kStep, ValueKind::kQuaternion, 4, {0.0f, 1.0f}, quat_values({turn_deg(0), turn_deg(170)}));
  Track vec = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {0, 0, 0, 5, 5, 5});
  const Track step_before = step, vec_before = vec;
  ASSERT_TRUE(space_rotation_keys(step, "test"));
  ASSERT_TRUE(space_rotation_keys(vec, "test"));
  EXPECT_EQ(step.values, step_before.values);
  EXPECT_EQ(vec.values, vec_before.values);
}

TEST(RotationSpacing, WithinSpansOnlyTheSeamsAreSpaced) {
  Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f, 2.0f},
                 quat_values({turn_deg(0), turn_deg(90), turn_deg(180)}));
  const std::vector<TimeSpan> seams{{1.0, 2.0}};
  ASSERT_TRUE(space_rotation_keys(t, seams, "test"));
  EXPECT_EQ(t.times.size(), 5u);  // the first 90 degrees untouched, the seam in 3 parts
  EXPECT_EQ(t.times[1], 1.0f);
  EXPECT_FLOAT_EQ(t.times[2], 4.0f / 3.0f);
}

TEST(RotationSpacing, AnIntervalOfOneFloatStepKeepsItsTwoKeys) {
  const float t1 = std::nextafter(1.0f, 2.0f);
  Track t =
      make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {1.0f, t1}, quat_values({turn_deg(0), turn_deg(150)}));
  ASSERT_TRUE(space_rotation_keys(t, "test"));
  EXPECT_EQ(t.times, (std::vector<float>{1.0f, t1}));
}

TEST(RotationSpacing, RefusesPastTheKeyBudget) {
  Track t;
  t.interpolation = Interpolation::kLinear;
  t.kind = ValueKind::kQuaternion;
  t.width = 4;
  const std::size_t keys = kMaxKeysPerTrack / 2;
  for (std::size_t k = 0; k < keys; ++k) {
    t.times.push_back(static_cast<float>(k));
    const glm::quat q = turn_deg(k % 2 ? 90 : 0);
    t.values.insert(t.values.end(), {q.x, q.y, q.z, q.w});
  }
  auto spaced = space_rotation_keys(t, "the test's track");
  ASSERT_FALSE(spaced);
  EXPECT_NE(spaced.error().message.find("the test's track, spaced at most 34 degrees apart"), std::string::npos)
      << spaced.error().message;
  EXPECT_EQ(t.key_count(), keys);  // nothing changed
}

// Seeded property: random wide turns, spaced, play the same under slerp and, within the stated
// angle, under nlerp; unspaced they would not.
TEST(RotationSpacing, NlerpStaysWithinTheStatedAngleOfTheOriginalSlerp) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> angle(0.0f, 179.0f), axis(-1.0f, 1.0f), gap(0.1f, 2.0f);
  double worst_unspaced = 0;
  for (int run = 0; run < 50; ++run) {
    Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {}, {});
    glm::quat q(1, 0, 0, 0);
    float time = 0;
    for (int k = 0; k < 6; ++k) {
      t.times.push_back(time);
      time += gap(rng);
      t.values.insert(t.values.end(), {q.x, q.y, q.z, q.w});
      q = glm::normalize(turn_deg(angle(rng), {axis(rng), axis(rng), axis(rng) + 1.5f}) * q);
    }
    const Track original = t;
    ASSERT_TRUE(space_rotation_keys(t, "test"));
    ASSERT_TRUE(validate_track(t));
    EXPECT_LT(worst_nlerp_angle_rad(original, t, 3000), kPlayerAgreement_deg * kDeg + 1e-6) << run;
    worst_unspaced = std::max(worst_unspaced, worst_nlerp_angle_rad(original, original, 3000));
    for (int i = 0; i <= 500; ++i) {
      const float s = original.end_s() * static_cast<float>(i) / 500;
      EXPECT_LT(quat_angle_rad(at(original, s).data(), at(t, s).data()), 1e-5) << run << " at " << s;
    }
  }
  EXPECT_GT(worst_unspaced, 1.0 * kDeg);  // the test can fail: unspaced keys do disagree
}

}  // namespace
}  // namespace anim
