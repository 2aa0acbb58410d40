// Tests for the clip time edits: hand-checked cases, error branches, and seeded property tests.
#include "libanim/track/retime.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/track/validate.h"
#include "support/near.h"

namespace anim {
namespace {

using test::kTimeTolerance_s;
using test::kUnitTolerance;

constexpr Interpolation kAllInterpolations[] = {Interpolation::kStep, Interpolation::kLinear,
                                                Interpolation::kCubicSpline};

Track make_track(Interpolation interpolation, ValueKind kind, int width, std::vector<float> times,
                 std::vector<float> values) {
  Track track;
  track.interpolation = interpolation;
  track.kind = kind;
  track.width = width;
  track.times = std::move(times);
  track.values = std::move(values);
  return track;
}

std::vector<float> sample(const Track& track, double t) {
  std::vector<float> out(static_cast<std::size_t>(track.width));
  sample_track(track, static_cast<float>(t), out);
  return out;
}

// A random walk from first_s with random gaps: values change by at most 0.1 (rotations by 0.2 rad)
// from key to key, so slopes stay below about 2 per second as in real animation; the float
// rounding of key times then moves sampled values by well under 1e-6.
Track random_track(std::mt19937& rng, Interpolation interpolation, ValueKind kind, int width, int keys,
                   float first_s = 0.0f) {
  std::uniform_real_distribution<float> gap(0.05f, 0.4f);
  std::uniform_real_distribution<float> step(-0.1f, 0.1f);
  std::uniform_real_distribution<float> tangent(-1.0f, 1.0f);
  std::normal_distribution<float> n(0.0f, 1.0f);
  const bool cubic = interpolation == Interpolation::kCubicSpline;
  Track track = make_track(interpolation, kind, width, {}, {});
  std::vector<float> v(static_cast<std::size_t>(width));
  for (float& c : v) c = 4.0f * step(rng);
  glm::quat q = glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
  float t = first_s;
  for (int k = 0; k < keys; ++k) {
    track.times.push_back(t);
    t += gap(rng);
    if (cubic)
      for (int i = 0; i < width; ++i) track.values.push_back(tangent(rng));
    if (kind == ValueKind::kQuaternion) {
      q = glm::normalize(glm::angleAxis(0.2f, glm::normalize(glm::vec3(n(rng), n(rng), n(rng)))) * q);
      track.values.insert(track.values.end(), {q.x, q.y, q.z, q.w});
    } else {
      for (float& c : v) c += step(rng);
      track.values.insert(track.values.end(), v.begin(), v.end());
    }
    if (cubic)
      for (int i = 0; i < width; ++i) track.values.push_back(tangent(rng));
  }
  return track;
}

// Rotation track with small steps between keys, like real animation (slerp's short arcs).
Track smooth_rotation_track(std::mt19937& rng, Interpolation interpolation, int keys) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  Track track = make_track(interpolation, ValueKind::kQuaternion, 4, {}, {});
  glm::quat q(1, 0, 0, 0);
  for (int k = 0; k < keys; ++k) {
    track.times.push_back(0.1f * static_cast<float>(k));
    const glm::vec3 axis = glm::normalize(glm::vec3(n(rng), n(rng), n(rng)));
    q = glm::normalize(glm::angleAxis(0.3f, axis) * q);
    const float tangent_scale = interpolation == Interpolation::kCubicSpline ? 0.3f : 0.0f;
    if (interpolation == Interpolation::kCubicSpline)
      for (int i = 0; i < 4; ++i) track.values.push_back(tangent_scale * n(rng));
    track.values.insert(track.values.end(), {q.x, q.y, q.z, q.w});
    if (interpolation == Interpolation::kCubicSpline)
      for (int i = 0; i < 4; ++i) track.values.push_back(tangent_scale * n(rng));
  }
  return track;
}

// Largest difference between `a` sampled at t and `b` sampled at t + b_offset_s, over the times.
// Quaternions compare up to sign.
double max_difference(const Track& a, const Track& b, const std::vector<double>& times, double b_offset_s) {
  double worst = 0.0;
  for (const double t : times) {
    const auto va = sample(a, t);
    const auto vb = sample(b, t + b_offset_s);
    double plus = 0.0;
    double minus = 0.0;
    for (std::size_t i = 0; i < va.size(); ++i) {
      plus = std::max(plus, static_cast<double>(std::fabs(va[i] - vb[i])));
      minus = std::max(minus, static_cast<double>(std::fabs(va[i] + vb[i])));
    }
    worst = std::max(worst, a.kind == ValueKind::kQuaternion ? std::min(plus, minus) : plus);
  }
  return worst;
}

// Largest difference between two tracks with the same key count, sampled at the same fraction of
// each key interval (and at the keys, and in the holds): the curves' shapes, independent of how the
// key times were rounded.
double corresponding_difference(const Track& a, const Track& b) {
  EXPECT_EQ(a.key_count(), b.key_count());
  double worst = 0.0;
  const auto compare = [&](double ta, double tb) { worst = std::max(worst, max_difference(a, b, {ta}, tb - ta)); };
  compare(a.start_s() - 1.0, b.start_s() - 1.0);
  compare(a.end_s() + 1.0, b.end_s() + 1.0);
  for (std::size_t k = 0; k < a.key_count(); ++k) {
    compare(a.times[k], b.times[k]);
    if (k + 1 == a.key_count()) break;
    for (const double u : {0.1, 0.25, 0.5, 0.75, 0.95})
      compare(a.times[k] + u * (a.times[k + 1] - a.times[k]), b.times[k] + u * (b.times[k + 1] - b.times[k]));
  }
  return worst;
}

// Times in [from, to] that stay `margin_s` away from every key of `track` (STEP jumps there).
std::vector<double> times_away_from_keys(std::mt19937& rng, const Track& track, double from, double to, double margin_s,
                                         int count) {
  std::uniform_real_distribution<double> time(from, to);
  std::vector<double> times;
  while (static_cast<int>(times.size()) < count) {
    const double t = time(rng);
    const bool near_key =
        std::any_of(track.times.begin(), track.times.end(), [&](float key) { return std::fabs(key - t) < margin_s; });
    if (!near_key) times.push_back(t);
  }
  return times;
}

Clip one_track_clip(Track track) {
  Clip clip;
  clip.tracks.push_back(std::move(track));
  clip.channels.push_back(Channel{0, 0, TrackPath::kTranslation, -1});
  return clip;
}

// ---- scale_time / shift_time / set_duration ----------------------------------------------------

TEST(ScaleTime, ScalesTimesAboutZeroAndTangentsInversely) {
  Track track = make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {1.0f, 3.0f}, {4, 1, 0.5f, -1, 3, 8});
  const Track original = track;
  scale_time(track, 2.0);
  EXPECT_EQ(track.times, (std::vector<float>{2.0f, 6.0f}));
  EXPECT_EQ(track.values, (std::vector<float>{2, 1, 0.25f, -0.5f, 3, 4}));
  // Same curve, twice as slow.
  for (double t = 0.5; t < 4.0; t += 0.125) EXPECT_NEAR(sample(track, 2 * t)[0], sample(original, t)[0], 1e-6) << t;
}

TEST(ScaleTime, ThenInverseIsIdentity) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> log_k(-3.0, 3.0);
  for (const Interpolation interpolation : kAllInterpolations) {
    for (const ValueKind kind : {ValueKind::kVector, ValueKind::kQuaternion}) {
      for (int round = 0; round < 20; ++round) {
        const Track original = random_track(rng, interpolation, kind, kind == ValueKind::kQuaternion ? 4 : 3, 12);
        Track track = original;
        const double k = std::exp(log_k(rng));
        scale_time(track, k);
        scale_time(track, 1.0 / k);
        ASSERT_TRUE(validate_track(track));
        for (std::size_t i = 0; i < track.key_count(); ++i)
          EXPECT_NEAR(track.times[i], original.times[i], kTimeTolerance_s) << "k = " << k;
        EXPECT_LE(corresponding_difference(track, original), 1e-6) << "k = " << k;
      }
    }
  }
}

TEST(ShiftTime, MovesEveryKey) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 1.0f}, {0, 1}));
  shift_time(clip, 0.5);
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.5f, 1.5f}));
  EXPECT_EQ(clip.start_s(), 0.5f);
}

TEST(ShiftTime, ThenBackIsIdentity) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> offset(-10.0, 10.0);
  for (const Interpolation interpolation : kAllInterpolations) {
    for (int round = 0; round < 30; ++round) {
      const Track original = random_track(rng, interpolation, ValueKind::kVector, 3, 12);
      Track track = original;
      const double d = offset(rng);
      shift_time(track, d);
      shift_time(track, -d);
      for (std::size_t i = 0; i < track.key_count(); ++i)
        EXPECT_NEAR(track.times[i], original.times[i], kTimeTolerance_s) << "d = " << d;
      EXPECT_EQ(track.values, original.values);
      EXPECT_LE(corresponding_difference(track, original), 1e-6) << "d = " << d;
    }
  }
}

TEST(SetDuration, ScalesAboutZeroToTheRequestedDuration) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {1.0f, 3.0f}, {0, 1}));
  ASSERT_TRUE(set_duration(clip, 4.0));
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{2.0f, 6.0f}));
  EXPECT_FLOAT_EQ(clip.duration_s(), 4.0f);
}

TEST(SetDuration, RejectsAZeroDurationClip) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {1.0f}, {0}));
  const Result<void> result = set_duration(clip, 2.0);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{1.0f}));
}

TEST(SetDuration, RejectsANonPositiveOrNonFiniteDuration) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 1.0f}, {0, 1}));
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    const Result<void> result = set_duration(clip, bad);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::kUsage);
  }
  const Result<void> overflow = set_duration(clip, 1e300);
  ASSERT_FALSE(overflow);
  EXPECT_EQ(overflow.error().code, ErrorCode::kUsage);
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.0f, 1.0f}));
}

// ---- resample ----------------------------------------------------------------------------------

TEST(Resample, PutsKeysOnTheGridPlusTheExactEnd) {
  Track track = make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.1f, 1.05f}, {0, 1});
  resample(track, 10.0, 0.1, 1.05);
  ASSERT_EQ(track.key_count(), 11u);  // 0.1, 0.2, ..., 1.0, then 1.05
  for (std::size_t i = 0; i + 1 < track.key_count(); ++i)
    EXPECT_EQ(track.times[i], static_cast<float>(0.1 + static_cast<double>(i) / 10.0));
  EXPECT_EQ(track.times.back(), 1.05f);
  EXPECT_TRUE(validate_track(track));
}

TEST(Resample, AGridPointOnTheEndIsNotDuplicated) {
  // 31/30 s is not exact in float; the grid point 31 must give way to the stored end time.
  const float end = static_cast<float>(31.0 / 30.0);
  Track track = make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, end}, {0, 1});
  resample(track, 30.0, 0.0, end);
  EXPECT_EQ(track.key_count(), 32u);
  EXPECT_EQ(track.times.back(), end);
  EXPECT_TRUE(validate_track(track));
}

TEST(Resample, ATrackAlreadyLinearOnTheGridHasNoError) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(-5.0f, 5.0f);
  constexpr double kFps = 30.0;
  Track track = make_track(Interpolation::kLinear, ValueKind::kVector, 3, {}, {});
  for (int i = 0; i <= 60; i += 3) {  // every third grid point: the breaks all lie on the grid
    track.times.push_back(static_cast<float>(i / kFps));
    for (int c = 0; c < 3; ++c) track.values.push_back(value(rng));
  }
  Clip clip = one_track_clip(track);
  const ResampleError error = *resample(clip, kFps);
  EXPECT_EQ(clip.tracks[0].key_count(), 61u);
  EXPECT_LE(error.max_vector_error, 1e-5);
  EXPECT_EQ(error.max_rotation_error_rad, 0.0);
}

TEST(Resample, CubicBecomesLinearWithAnErrorThatShrinksWithTheRate) {
  std::mt19937 rng(4);
  Track original = random_track(rng, Interpolation::kCubicSpline, ValueKind::kVector, 3, 10);
  // Equal in- and out-tangents: a smooth curve, whose linear approximation error falls as 1/fps^2.
  for (std::size_t k = 0; k < original.key_count(); ++k)
    std::copy_n(original.values.begin() + k * 9, 3, original.values.begin() + k * 9 + 6);
  Track coarse = original;
  Track fine = original;
  const ResampleError coarse_error = resample(coarse, 10.0, original.start_s(), original.end_s());
  const ResampleError fine_error = resample(fine, 100.0, original.start_s(), original.end_s());
  EXPECT_EQ(fine.interpolation, Interpolation::kLinear);
  EXPECT_EQ(fine.values.size(), fine.key_count() * 3);
  EXPECT_GT(coarse_error.max_vector_error, 1e-3);
  EXPECT_LT(fine_error.max_vector_error, coarse_error.max_vector_error / 50);
  // The reported error is what a dense comparison finds.
  std::vector<double> times;
  for (double t = original.start_s(); t <= original.end_s(); t += 1e-3) times.push_back(t);
  EXPECT_NEAR(max_difference(coarse, original, times, 0.0), coarse_error.max_vector_error,
              0.2 * coarse_error.max_vector_error);
}

TEST(Resample, StepStaysSharpAndQuaternionsStayUnit) {
  Track step = make_track(Interpolation::kStep, ValueKind::kVector, 1, {0.0f, 0.25f, 1.0f}, {1, 2, 3});
  const ResampleError error = resample(step, 10.0, 0.0, 1.0);
  EXPECT_EQ(step.interpolation, Interpolation::kStep);
  for (std::size_t i = 0; i < step.key_count(); ++i) {
    const float expected = step.times[i] < 0.25f ? 1.0f : step.times[i] < 1.0f ? 2.0f : 3.0f;
    EXPECT_EQ(step.values[i], expected) << step.times[i];
  }
  EXPECT_EQ(sample(step, 0.35)[0], 2.0f);  // no blend between the grid keys
  EXPECT_EQ(error.max_vector_error, 1.0);  // the change at 0.25 s moved to 0.3 s

  std::mt19937 rng(5);
  Track rotation = smooth_rotation_track(rng, Interpolation::kCubicSpline, 20);
  const ResampleError rotation_error = resample(rotation, 24.0, 0.0, rotation.end_s());
  EXPECT_GT(rotation_error.max_rotation_error_rad, 0.0);
  for (std::size_t k = 0; k < rotation.key_count(); ++k) {
    const float* q = rotation.key_value(k);
    EXPECT_NEAR(glm::length(glm::vec4(q[0], q[1], q[2], q[3])), 1.0f, kUnitTolerance);
  }
}

TEST(Resample, AllTracksOfAClipShareOneGrid) {
  Clip clip;
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 0.5f}, {0, 1}));
  clip.tracks.push_back(make_track(Interpolation::kStep, ValueKind::kVector, 1, {0.3f, 1.0f}, {0, 1}));
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.7f}, {5}));
  const ResampleError error = *resample(clip, 10.0);
  for (const Track& track : clip.tracks) EXPECT_EQ(track.times, clip.tracks[0].times);
  EXPECT_EQ(clip.tracks[0].key_count(), 11u);
  EXPECT_LE(error.max_vector_error, 1e-6);
  EXPECT_EQ(sample(clip.tracks[0], 0.9)[0], 1.0f);  // held after its last key, as before
}

TEST(Resample, RefusesAGridPastTheKeyLimitBeforeAnyWork) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 2.0f}, {0, 1}));
  const Result<ResampleError> result = resample(clip, 1e9);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kUsage);
  EXPECT_EQ(result.error().message,
            "resampling at 1e9 keys per second over 2 s would write 2e9 keys per track; at most 4194304 "
            "(kMaxKeysPerTrack)");
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.0f, 2.0f}));  // untouched
}

TEST(Resample, RefusesAClipTooLongForAnyGridAsUnsupported) {
  // Valid float times, strictly increasing, spanning 0..3e38 s.
  Clip clip =
      one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 1.5e38f, 3e38f}, {0, 1, 2}));
  const Result<ResampleError> result = resample(clip, 30.0);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(result.error().message.find("over 3e38 s would write 9e39 keys per track"), std::string::npos)
      << result.error().message;
}

TEST(Resample, RefusesPastTheTotalKeyLimitOverTheClip) {
  // 3 000 002 keys per track is allowed; 23 tracks of it are over 2^26 keys in all.
  Clip clip;
  for (int i = 0; i < 23; ++i)
    clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 3.0f}, {0, 1}));
  const Result<ResampleError> result = resample(clip, 1e6);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kUsage);
  EXPECT_NE(
      result.error().message.find("would write 3000002 keys per track, 6.9e7 in all; at most 67108864 (kMaxTotalKeys)"),
      std::string::npos)
      << result.error().message;
}

// ---- trim --------------------------------------------------------------------------------------

TEST(Trim, InsertsBoundaryKeysAndStartsAtZero) {
  Clip clip =
      one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 1.0f, 2.0f}, {0, 10, 20}));
  ASSERT_TRUE(trim(clip, 0.5, 1.5));
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.0f, 0.5f, 1.0f}));
  EXPECT_EQ(clip.tracks[0].values, (std::vector<float>{5, 10, 15}));
  EXPECT_EQ(clip.channels.size(), 1u);
}

TEST(Trim, KeepsExistingKeysAtTheBounds) {
  Clip clip = one_track_clip(make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {0.0f, 1.0f, 2.0f, 3.0f},
                                        {1, 0, 2, 3, 10, 4, 5, 20, 6, 7, 30, 8}));
  ASSERT_TRUE(trim(clip, 1.0, 2.0));
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.0f, 1.0f}));
  EXPECT_EQ(clip.tracks[0].values, (std::vector<float>{3, 10, 4, 5, 20, 6}));
}

TEST(Trim, ThenSampleEqualsTheOriginalShifted) {
  std::mt19937 rng(6);
  for (const Interpolation interpolation : kAllInterpolations) {
    for (int round = 0; round < 40; ++round) {
      Clip clip;
      // Tracks with different ranges, so that bounds fall inside segments and inside holds.
      clip.tracks.push_back(random_track(rng, interpolation, ValueKind::kVector, 3, 12, 0.0f));
      clip.tracks.push_back(random_track(rng, interpolation, ValueKind::kVector, 2, 5, 0.6f));
      clip.tracks.push_back(random_track(rng, interpolation, ValueKind::kQuaternion, 4, 8, 0.3f));
      if (interpolation == Interpolation::kCubicSpline) clip.tracks.pop_back();  // checked below
      const Clip original = clip;
      std::uniform_real_distribution<double> bound(clip.start_s(), clip.end_s());
      double from = bound(rng);
      double to = bound(rng);
      if (from > to) std::swap(from, to);
      if (to - from < 1e-3) continue;
      if (round == 0) {  // also the whole clip
        from = clip.start_s();
        to = clip.end_s();
      }
      ASSERT_TRUE(trim(clip, from, to));
      const float from_f = static_cast<float>(from);
      const float length_s = static_cast<float>(to) - from_f;
      for (std::size_t i = 0; i < clip.tracks.size(); ++i) {
        const Track& track = clip.tracks[i];
        ASSERT_TRUE(validate_track(track));
        EXPECT_EQ(track.interpolation, interpolation);
        EXPECT_GE(track.start_s(), 0.0f);
        EXPECT_LE(track.end_s(), length_s + kTimeTolerance_s);
        std::vector<double> times = times_away_from_keys(rng, original.tracks[i], from_f, to, 1e-4, 60);
        for (double& t : times) t -= from_f;
        EXPECT_LE(max_difference(track, original.tracks[i], times, from_f), 2e-6)
            << "track " << i << " from " << from << " to " << to;
      }
      // Zero only when every track is constant over the range (see trim()).
      if (std::any_of(clip.tracks.begin(), clip.tracks.end(), [](const Track& t) { return t.key_count() > 1; })) {
        EXPECT_NEAR(clip.duration_s(), length_s, kTimeTolerance_s);
      }
    }
  }
}

TEST(Trim, CubicQuaternionBoundaryKeysAreUnitAndClose) {
  std::mt19937 rng(8);
  for (int round = 0; round < 40; ++round) {
    const Track original = smooth_rotation_track(rng, Interpolation::kCubicSpline, 20);
    Clip clip = one_track_clip(original);
    std::uniform_real_distribution<double> bound(original.start_s(), original.end_s());
    double from = bound(rng);
    double to = bound(rng);
    if (from > to) std::swap(from, to);
    if (to - from < 1e-3) continue;
    ASSERT_TRUE(trim(clip, from, to));
    const Track& track = clip.tracks[0];
    for (std::size_t k = 0; k < track.key_count(); ++k) {
      const float* q = track.key_value(k);
      EXPECT_NEAR(glm::length(glm::vec4(q[0], q[1], q[2], q[3])), 1.0f, kUnitTolerance);
    }
    const float from_f = static_cast<float>(from);
    std::vector<double> times;
    for (double t = 0.0; t <= track.end_s(); t += 1e-3) times.push_back(t);
    // Exact at the keys and to first order next to them; the normalisation costs a little between.
    EXPECT_LE(max_difference(track, original, times, from_f), 1e-3) << "from " << from << " to " << to;
    EXPECT_LE(max_difference(track, original, {0.0, static_cast<double>(track.end_s())}, from_f), 1e-6);
  }
}

TEST(Trim, TracksConstantOverTheRangeBecomeOneKeyAtZero) {
  Clip clip;
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 4.0f}, {0, 4}));
  clip.tracks.push_back(make_track(Interpolation::kStep, ValueKind::kVector, 1, {0.0f, 0.5f}, {1, 2}));  // before
  clip.tracks.push_back(
      make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {3.5f, 3.8f}, {9, 3, 9, 9, 4, 9}));  // after
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {1.5f}, {7}));          // one key
  ASSERT_TRUE(trim(clip, 1.0, 2.0));
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.0f, 1.0f}));
  EXPECT_EQ(clip.tracks[1].times, (std::vector<float>{0.0f}));
  EXPECT_EQ(clip.tracks[1].values, (std::vector<float>{2}));
  EXPECT_EQ(clip.tracks[1].interpolation, Interpolation::kStep);
  EXPECT_EQ(clip.tracks[2].times, (std::vector<float>{0.0f}));
  EXPECT_EQ(clip.tracks[2].values, (std::vector<float>{0, 3, 0}));
  EXPECT_EQ(clip.tracks[3].times, (std::vector<float>{0.0f}));
  EXPECT_EQ(clip.tracks[3].values, (std::vector<float>{7}));
  EXPECT_FLOAT_EQ(clip.duration_s(), 1.0f);
}

TEST(Trim, ABoundInAHoldKeepsTheHoldFlat) {
  // The cubic track starts at 1 s with a steep in-tangent that the original never uses.
  Clip clip;
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 3.0f}, {0, 3}));
  clip.tracks.push_back(
      make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {1.0f, 2.0f}, {50, 1, 0, 0, 2, -50}));
  ASSERT_TRUE(trim(clip, 0.5, 2.5));
  const Track& cubic = clip.tracks[1];
  EXPECT_EQ(cubic.times, (std::vector<float>{0.0f, 0.5f, 1.5f, 2.0f}));
  for (double t = 0.0; t <= 0.5; t += 0.01) EXPECT_FLOAT_EQ(sample(cubic, t)[0], 1.0f) << t;
  for (double t = 1.5; t <= 2.0; t += 0.01) EXPECT_FLOAT_EQ(sample(cubic, t)[0], 2.0f) << t;
}

TEST(Trim, StepStaysSharp) {
  Clip clip = one_track_clip(make_track(Interpolation::kStep, ValueKind::kVector, 1, {0.0f, 1.0f, 2.0f}, {1, 2, 3}));
  ASSERT_TRUE(trim(clip, 0.5, 1.5));
  const Track& track = clip.tracks[0];
  EXPECT_EQ(track.interpolation, Interpolation::kStep);
  EXPECT_EQ(track.times, (std::vector<float>{0.0f, 0.5f, 1.0f}));
  EXPECT_EQ(track.values, (std::vector<float>{1, 2, 2}));
  EXPECT_EQ(sample(track, 0.49)[0], 1.0f);
  EXPECT_EQ(sample(track, 0.5)[0], 2.0f);
}

TEST(Trim, RejectsAnEmptyOrReversedRange) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 2.0f}, {0, 1}));
  for (const auto& [from, to] : {std::pair{1.0, 1.0}, std::pair{1.5, 0.5}}) {
    const Result<void> result = trim(clip, from, to);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::kUsage);
  }
  EXPECT_EQ(trim(clip, 1.5, 0.5).error().message, "trim range start 1.5 s is not before its end 0.5 s");
}

TEST(Trim, RejectsANonFiniteRange) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.0f, 2.0f}, {0, 1}));
  for (const auto& [from, to] :
       {std::pair{std::nan(""), 1.0}, std::pair{0.0, std::numeric_limits<double>::infinity()}, std::pair{0.0, 1e300}}) {
    const Result<void> result = trim(clip, from, to);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::kUsage);
  }
}

TEST(Trim, RejectsARangeOutsideTheClip) {
  Clip clip = one_track_clip(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.5f, 2.0f}, {0, 1}));
  for (const auto& [from, to] : {std::pair{0.0, 1.0}, std::pair{1.0, 2.5}, std::pair{3.0, 4.0}}) {
    const Result<void> result = trim(clip, from, to);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::kUsage);
  }
  EXPECT_EQ(trim(clip, 1.0, 2.5).error().message, "trim range [1 s, 2.5 s] is not inside the clip's [0.5 s, 2 s]");
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.5f, 2.0f}));
}

}  // namespace
}  // namespace anim
