// Tests for track concatenation and interleaving: hand-checked seams and gaps, interpolation
// conversion, and seeded properties (the joined track samples as its parts do).
#include "libanim/track/concat.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/track/validate.h"
#include "support/near.h"
#include "support/tracks.h"

namespace anim {
namespace {

constexpr Interpolation kAll[] = {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline};
// Shifted key times round to float; values of curves with slopes below ~4/s move by far less.
constexpr float kSampleTolerance = 2e-5f;

::testing::AssertionResult same(const Track& a, double ta, const Track& b, double tb, float tol = kSampleTolerance) {
  const auto x = at(a, ta);
  const auto y = at(b, tb);
  float d = 0.0f, d_neg = 0.0f;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d = std::max(d, std::fabs(x[i] - y[i]));
    d_neg = std::max(d_neg, std::fabs(x[i] + y[i]));
  }
  if (a.kind == ValueKind::kQuaternion) d = std::min(d, d_neg);
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "at " << ta << " vs " << tb << ": differ by " << d;
}

TEST(CommonInterpolation, IsTheMoreGeneral) {
  EXPECT_EQ(common_interpolation(Interpolation::kStep, Interpolation::kLinear), Interpolation::kLinear);
  EXPECT_EQ(common_interpolation(Interpolation::kCubicSpline, Interpolation::kStep), Interpolation::kCubicSpline);
  EXPECT_EQ(common_interpolation(Interpolation::kLinear, Interpolation::kCubicSpline), Interpolation::kCubicSpline);
  EXPECT_EQ(common_interpolation(Interpolation::kStep, Interpolation::kStep), Interpolation::kStep);
}

TEST(ConvertInterpolation, KeepsTheCurveOfVectorTracks) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const auto from : {Interpolation::kStep, Interpolation::kLinear}) {
    for (const auto to : {Interpolation::kLinear, Interpolation::kCubicSpline}) {
      if (common_interpolation(from, to) != to || from == to) continue;
      const Track original = random_track(rng, from, ValueKind::kVector, 8);
      Track converted = original;
      convert_interpolation(converted, to);
      EXPECT_EQ(converted.interpolation, to);
      ASSERT_TRUE(validate_track(converted).has_value());
      for (int s = 0; s < 200; ++s) {
        const double t = u(rng) * (original.end_s() + 0.2);
        // A step changes within one float step before its key; stay clear of that sliver.
        bool near_key = false;
        for (float k : original.times) near_key = near_key || std::fabs(t - k) < 1e-5;
        if (!near_key) {
          EXPECT_TRUE(same(original, t, converted, t, 1e-5f)) << static_cast<int>(from) << "->" << static_cast<int>(to);
        }
      }
    }
  }
}

TEST(ConvertInterpolation, LinearRotationsBecomeCloseCubicCurves) {
  std::mt19937 rng(12);
  const Track original = random_track(rng, Interpolation::kLinear, ValueKind::kQuaternion, 8);
  Track converted = original;
  convert_interpolation(converted, Interpolation::kCubicSpline);
  for (float k : original.times) EXPECT_TRUE(same(original, k, converted, k, 1e-6f));
  for (double t = 0.0; t < original.end_s(); t += 0.01) EXPECT_TRUE(same(original, t, converted, t, 5e-3f));
}

TEST(ConcatTracks, PlaysEachPartInItsSpan) {
  std::mt19937 rng(1);
  for (const auto ia : kAll) {
    for (const auto ib : kAll) {
      for (const auto kind : {ValueKind::kVector, ValueKind::kQuaternion}) {
        const Track a = random_track(rng, ia, kind, 6);
        const Track b = random_track(rng, ib, kind, 5, 0.1f);  // B starts 0.1 s after its clip start 0
        const double a_end = a.end_s() + 0.2;                  // A's clip is longer than this track
        const double b_dur = b.end_s() + 0.3;
        const std::vector<float> rest(static_cast<std::size_t>(a.width), 0.5f);
        const Track joined = concat_tracks({{&a, 0.0, 0.0, a_end}, {&b, a_end, a_end, a_end + b_dur}}, rest, kind);
        ASSERT_TRUE(validate_track(joined).has_value());
        EXPECT_EQ(joined.interpolation, common_interpolation(ia, ib));
        // A LINEAR rotation made CUBICSPLINE is close to, not equal to, its slerp (see the header).
        const bool to_cubic = kind == ValueKind::kQuaternion && joined.interpolation == Interpolation::kCubicSpline;
        const float tol_a = to_cubic && ia == Interpolation::kLinear ? 5e-3f : kSampleTolerance;
        const float tol_b = to_cubic && ib == Interpolation::kLinear ? 5e-3f : kSampleTolerance;
        for (int s = 0; s <= 100; ++s) {
          const double t = a_end * s / 101.0;
          bool near_key = false;
          for (float k : a.times) near_key = near_key || std::fabs(t - k) < 1e-5;
          if (!near_key) {
            EXPECT_TRUE(same(joined, t, a, t, tol_a)) << "in A";
          }
          const double tb = b_dur * s / 100.0;
          near_key = false;
          for (float k : b.times) near_key = near_key || std::fabs(tb - k) < 1e-5;
          if (!near_key) {
            EXPECT_TRUE(same(joined, a_end + tb, b, tb, tol_b)) << "in B at " << tb;
          }
        }
      }
    }
  }
}

TEST(ConcatTracks, HoldsRestBeforeAndLastValueAfter) {
  const Track b = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {1, 1, 1, 2, 2, 2});
  const std::vector<float> rest{7, 8, 9};
  // A does not move this joint (no track), C neither.
  const Track joined = concat_tracks({{nullptr, 0, 0, 2}, {&b, 2, 2, 3}, {nullptr, 0, 3, 5}}, rest, ValueKind::kVector);
  EXPECT_EQ(at(joined, 0.0), rest);
  EXPECT_EQ(at(joined, 1.999), rest);
  EXPECT_EQ(at(joined, 2.0), (std::vector<float>{1, 1, 1}));
  EXPECT_EQ(at(joined, 2.5), (std::vector<float>{1.5f, 1.5f, 1.5f}));
  EXPECT_EQ(at(joined, 4.0), (std::vector<float>{2, 2, 2}));
  EXPECT_FLOAT_EQ(joined.end_s(), 5.0f);  // the track spans the whole result
  EXPECT_FLOAT_EQ(joined.start_s(), 0.0f);
}

TEST(ConcatTracks, EqualValuesAtASeamBecomeOneKey) {
  // A cycle joined to itself: its last key equals its first.
  const Track a = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 0.5f, 1.0f}, {0, 0, 0, 1, 1, 1, 0, 0, 0});
  const Track joined = concat_tracks({{&a, 0, 0, 1}, {&a, 1, 1, 2}}, {0, 0, 0}, ValueKind::kVector);
  EXPECT_EQ(joined.key_count(), 5u);
  EXPECT_EQ(joined.times, (std::vector<float>{0.0f, 0.5f, 1.0f, 1.5f, 2.0f}));
}

TEST(ConcatTracks, DifferentValuesAtASeamJumpAndTheLaterWins) {
  const Track a = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {0, 0, 0, 1, 1, 1});
  const Track b = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {5, 5, 5, 6, 6, 6});
  const Track joined = concat_tracks({{&a, 0, 0, 1}, {&b, 1, 1, 2}}, {0, 0, 0}, ValueKind::kVector);
  EXPECT_EQ(at(joined, 1.0), (std::vector<float>{5, 5, 5}));
  EXPECT_NEAR(at(joined, 0.9999)[0], 0.9999f, 1e-4);
  EXPECT_EQ(joined.key_count(), 4u);
}

TEST(ConcatTracks, GapBlendsLinearHoldsStepEasesCubic) {
  const Track lin_a = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {0, 0, 0, 1, 1, 1});
  const Track lin_b = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {3, 3, 3, 4, 4, 4});
  const Track lin = concat_tracks({{&lin_a, 0, 0, 1}, {&lin_b, 2, 2, 3}}, {0, 0, 0}, ValueKind::kVector);
  EXPECT_FLOAT_EQ(at(lin, 1.5)[0], 2.0f);
  Track step_a = lin_a, step_b = lin_b;
  step_a.interpolation = step_b.interpolation = Interpolation::kStep;
  const Track step = concat_tracks({{&step_a, 0, 0, 1}, {&step_b, 2, 2, 3}}, {0, 0, 0}, ValueKind::kVector);
  EXPECT_FLOAT_EQ(at(step, 1.9)[0], 1.0f);
  EXPECT_FLOAT_EQ(at(step, 2.0)[0], 3.0f);
  Track cub_a = lin_a, cub_b = lin_b;
  convert_interpolation(cub_a, Interpolation::kCubicSpline);
  convert_interpolation(cub_b, Interpolation::kCubicSpline);
  const Track cub = concat_tracks({{&cub_a, 0, 0, 1}, {&cub_b, 2, 2, 3}}, {0, 0, 0}, ValueKind::kVector);
  EXPECT_FLOAT_EQ(at(cub, 1.5)[0], 2.0f);  // symmetric ease: the midpoint is halfway
  EXPECT_LT(at(cub, 1.1)[0], 1.1f);        // flat start, unlike the linear blend
}

TEST(ConcatTracks, RotationsOfTheNextPartAreSignAligned) {
  const Track a =
      make(Interpolation::kCubicSpline, ValueKind::kQuaternion, 4, {0.0f}, {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0});
  const Track b = make(Interpolation::kCubicSpline, ValueKind::kQuaternion, 4, {0.0f},
                       {0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0});  // the same rotation, other sign
  const Track joined = concat_tracks({{&a, 0, 0, 0}, {&b, 1, 1, 1}}, {0, 0, 0, 1}, ValueKind::kQuaternion);
  const auto mid = at(joined, 0.5);
  EXPECT_NEAR(std::fabs(mid[3]), 1.0f, 1e-6f);  // no swing through zero
}

TEST(ConcatTracks, DropsKeysInsideConstantRuns) {
  const Track a = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f}, {1, 1, 1, 1, 1, 1});
  const Track joined =
      concat_tracks({{&a, 0, 0, 1}, {nullptr, 0, 1, 2}, {nullptr, 0, 2, 3}}, {0, 0, 0}, ValueKind::kVector);
  EXPECT_EQ(joined.times, (std::vector<float>{0.0f, 3.0f}));
}

TEST(InterleaveTracks, MergesKeysInTimeOrderAndTheLaterWinsTies) {
  const Track a = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 1.0f, 2.0f}, {0, 0, 0, 1, 1, 1, 2, 2, 2});
  const Track b = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.5f, 1.0f}, {9, 9, 9, 8, 8, 8});
  const Track later = interleave_tracks({&a, &b}, Prefer::kLater);
  EXPECT_EQ(later.times, (std::vector<float>{0.0f, 0.5f, 1.0f, 2.0f}));
  EXPECT_EQ(at(later, 1.0), (std::vector<float>{8, 8, 8}));
  EXPECT_EQ(at(later, 0.5), (std::vector<float>{9, 9, 9}));
  const Track first = interleave_tracks({&a, &b}, Prefer::kFirst);
  EXPECT_EQ(at(first, 1.0), (std::vector<float>{1, 1, 1}));
}

TEST(InterleaveTracks, MixedInterpolationsKeepEveryKeyValue) {
  std::mt19937 rng(5);
  const Track a = random_track(rng, Interpolation::kStep, ValueKind::kVector, 5);
  const Track b = random_track(rng, Interpolation::kCubicSpline, ValueKind::kVector, 5, 0.01f);
  const Track merged = interleave_tracks({&a, &b}, Prefer::kLater);
  ASSERT_TRUE(validate_track(merged).has_value());
  EXPECT_EQ(merged.interpolation, Interpolation::kCubicSpline);
  for (float t : b.times) EXPECT_TRUE(same(merged, t, b, t, 0.0f));
}

TEST(ConstantTrack, HoldsItsValue) {
  const Track t = constant_track({1, 2, 3}, 0.5f, ValueKind::kVector);
  ASSERT_TRUE(validate_track(t).has_value());
  EXPECT_EQ(at(t, 0.0), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(at(t, 9.0), (std::vector<float>{1, 2, 3}));
}

}  // namespace
}  // namespace anim
