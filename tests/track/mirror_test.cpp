// Tests for time mirroring and cycle closing of tracks: hand-checked keys and seeded properties
// (the pose at D+x equals the pose at D-x; mirroring twice keeps the first half; a closed track ends
// where it starts).
#include "libanim/track/mirror.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/track/validate.h"
#include "support/tracks.h"

namespace anim {
namespace {

constexpr Interpolation kAll[] = {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline};
constexpr float kTolerance = 2e-5f;  // reflected key times round to float

float distance(const std::vector<float>& x, const std::vector<float>& y, ValueKind kind) {
  float d = 0.0f, d_neg = 0.0f;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d = std::max(d, std::fabs(x[i] - y[i]));
    d_neg = std::max(d_neg, std::fabs(x[i] + y[i]));
  }
  return kind == ValueKind::kQuaternion ? std::min(d, d_neg) : d;
}

bool near_any_key(const Track& t, double time, double end) {
  for (float k : t.times)
    if (std::fabs(time - k) < 1e-4 || std::fabs(time - (2 * end - k)) < 1e-4) return true;
  return false;
}

TEST(MirrorTime, LinearKeysAreReflectedWithoutDoublingTheTurn) {
  Track t = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 0.5f, 1.0f}, {0, 0, 0, 1, 1, 1, 4, 4, 4});
  mirror_time(t, 1.0f);
  EXPECT_EQ(t.times, (std::vector<float>{0.0f, 0.5f, 1.0f, 1.5f, 2.0f}));
  EXPECT_EQ(t.values, (std::vector<float>{0, 0, 0, 1, 1, 1, 4, 4, 4, 1, 1, 1, 0, 0, 0}));
}

TEST(MirrorTime, AShortTrackHoldsAcrossTheTurn) {
  Track t = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f, 0.5f}, {0, 0, 0, 1, 1, 1});
  mirror_time(t, 1.0f);  // the clip ends at 1 s, this track at 0.5 s
  EXPECT_EQ(t.times, (std::vector<float>{0.0f, 0.5f, 1.5f, 2.0f}));
  EXPECT_EQ(at(t, 1.0)[0], 1.0f);
}

TEST(MirrorTime, StepValuesMoveToTheOtherEndOfTheirStep) {
  Track t = make(Interpolation::kStep, ValueKind::kVector, 1, {0.0f, 1.0f, 2.0f}, {10, 20, 30});
  mirror_time(t, 2.0f);
  EXPECT_EQ(at(t, 2.0)[0], 30.0f);  // the original's value at the end
  EXPECT_EQ(at(t, 2.5)[0], 20.0f);  // mirror of 1.5
  EXPECT_EQ(at(t, 3.5)[0], 10.0f);  // mirror of 0.5
  EXPECT_EQ(at(t, 9.0)[0], 10.0f);
}

TEST(MirrorTime, OneKeyTrackIsUnchanged) {
  Track t = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.25f}, {1, 2, 3});
  const Track before = t;
  mirror_time(t, 1.0f);
  EXPECT_EQ(t.times, before.times);
  EXPECT_EQ(t.values, before.values);
}

TEST(MirrorTime, PoseAtDPlusXEqualsPoseAtDMinusX) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int round = 0; round < 10; ++round) {
    for (const auto i : kAll) {
      for (const auto kind : {ValueKind::kVector, ValueKind::kQuaternion}) {
        const Track original = random_track(rng, i, kind, 7, round % 2 ? 0.1f : 0.0f);
        const double end = original.end_s() + (round % 3 == 0 ? 0.25 : 0.0);
        Track t = original;
        mirror_time(t, static_cast<float>(end));
        ASSERT_TRUE(validate_track(t).has_value());
        for (int s = 0; s < 50; ++s) {
          const double x = u(rng) * end;
          if (near_any_key(original, end - x, end)) continue;
          EXPECT_LE(distance(at(t, end + x), at(t, end - x), kind), kTolerance) << static_cast<int>(i) << " x " << x;
          EXPECT_LE(distance(at(t, end - x), at(original, end - x), kind), kTolerance);
        }
      }
    }
  }
}

TEST(MirrorTime, TwiceKeepsTheFirstHalf) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto i : kAll) {
    const Track original = random_track(rng, i, ValueKind::kQuaternion, 6, 0.0f);
    Track t = original;
    mirror_time(t, original.end_s());
    mirror_time(t, t.end_s());
    for (int s = 0; s < 100; ++s) {
      const double time = u(rng) * original.end_s();
      if (near_any_key(original, time, original.end_s())) continue;
      EXPECT_LE(distance(at(t, time), at(original, time), ValueKind::kQuaternion), kTolerance);
    }
  }
}

TEST(CloseCycle, EndsWhereItStarts) {
  std::mt19937 rng(23);
  for (const auto i : kAll) {
    for (const auto kind : {ValueKind::kVector, ValueKind::kQuaternion}) {
      const Track original = random_track(rng, i, kind, 6, 0.0f);
      const float end = original.end_s() + 0.2f;
      Track t = original;
      close_cycle(t, end, 0.5);
      ASSERT_TRUE(validate_track(t).has_value());
      EXPECT_FLOAT_EQ(t.end_s(), end + 0.5f);
      EXPECT_LE(distance(at(t, t.end_s()), at(t, 0.0), kind), 1e-6f);
      // Up to D the track plays as before, holding its last value after its last key.
      for (double time = 0.0; time <= end; time += 0.01) {
        if (near_any_key(original, time, 1e9)) continue;
        EXPECT_LE(distance(at(t, time), at(original, time), kind), 1e-6f) << time;
      }
    }
  }
}

TEST(CloseCycle, LinearBlendsBackAndStepJumpsBack) {
  Track lin = make(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 1.0f}, {0, 4});
  close_cycle(lin, 1.0f, 1.0);
  EXPECT_FLOAT_EQ(at(lin, 1.5)[0], 2.0f);
  Track step = make(Interpolation::kStep, ValueKind::kVector, 1, {0.0f, 1.0f}, {0, 4});
  close_cycle(step, 1.0f, 1.0);
  EXPECT_FLOAT_EQ(at(step, 1.9)[0], 4.0f);
  EXPECT_FLOAT_EQ(at(step, 2.0)[0], 0.0f);
}

TEST(CloseCycle, CubicArrivesWithTheFirstKeysTangent) {
  // value 0 with out-tangent 2 at t=0; value 1 with in-tangent 3 at t=1.
  Track t = make(Interpolation::kCubicSpline, ValueKind::kVector, 1, {0.0f, 1.0f}, {0, 0, 2, 3, 1, 0});
  close_cycle(t, 1.0f, 0.5);
  EXPECT_EQ(t.values, (std::vector<float>{0, 0, 2, 3, 1, 3, 2, 0, 2}));
}

TEST(CloseCycle, RotationsCloseOnTheShortPath) {
  // The first key is the identity stored as -1: the closing key is stored as +1 to follow the last.
  Track t =
      make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f}, {0, 0, 0, -1, 0, 0.2f, 0, 0.9797959f});
  close_cycle(t, 1.0f, 1.0);
  EXPECT_FLOAT_EQ(t.values.back(), 1.0f);
}

TEST(CloseCycle, OneKeyTrackIsUnchanged) {
  Track t = make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f}, {1, 2, 3});
  close_cycle(t, 1.0f, 0.5);
  EXPECT_EQ(t.key_count(), 1u);
}

}  // namespace
}  // namespace anim
