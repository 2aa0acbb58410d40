// Tests for track sampling: every glTF interpolation against hand-computed values, holds, and the cursor.
#include "libanim/track/track.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/near.h"

namespace anim {
namespace {

using test::kUnitTolerance;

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

std::vector<float> sample(const Track& track, float t) {
  std::vector<float> out(static_cast<std::size_t>(track.width));
  sample_track(track, t, out);
  return out;
}

glm::quat as_quat(const std::vector<float>& xyzw) { return glm::quat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]); }

// Rotation about z by angle_rad, in glTF order x, y, z, w.
std::vector<float> z_rotation(double angle_rad) {
  return {0.0f, 0.0f, static_cast<float>(std::sin(angle_rad / 2)), static_cast<float>(std::cos(angle_rad / 2))};
}

std::vector<float> concat(std::vector<float> a, const std::vector<float>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Reference slerp in double, straight from glTF Appendix C.
glm::dquat reference_slerp(const float* a, const float* b, double u) {
  glm::dquat qa(a[3], a[0], a[1], a[2]);
  glm::dquat qb(b[3], b[0], b[1], b[2]);
  double d = glm::dot(qa, qb);
  if (d < 0.0) {
    qb = -qb;
    d = -d;
  }
  if (d > 1.0 - 1e-12) return glm::normalize(qa * (1.0 - u) + qb * u);
  const double angle = std::acos(d);
  return glm::normalize(qa * (std::sin((1.0 - u) * angle) / std::sin(angle)) +
                        qb * (std::sin(u * angle) / std::sin(angle)));
}

std::vector<float> random_unit_quat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  glm::vec4 q(n(rng), n(rng), n(rng), n(rng));
  q = glm::normalize(q);
  return {q.x, q.y, q.z, q.w};
}

Track random_track(std::mt19937& rng, Interpolation interpolation, ValueKind kind, int width, int keys) {
  std::uniform_real_distribution<float> gap(0.05f, 0.5f);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  Track track = make_track(interpolation, kind, width, {}, {});
  float t = 0.25f;
  for (int k = 0; k < keys; ++k) {
    track.times.push_back(t);
    t += gap(rng);
    for (int element = 0; element < (interpolation == Interpolation::kCubicSpline ? 3 : 1); ++element) {
      const bool is_value = interpolation != Interpolation::kCubicSpline || element == 1;
      if (kind == ValueKind::kQuaternion && is_value) {
        const auto q = random_unit_quat(rng);
        track.values.insert(track.values.end(), q.begin(), q.end());
      } else {
        for (int i = 0; i < width; ++i) track.values.push_back(value(rng));
      }
    }
  }
  return track;
}

TEST(ClipRange, SpansEveryTrackAndIsZeroWhenEmpty) {
  Clip clip;
  EXPECT_EQ(clip.start_s(), 0.0f);
  EXPECT_EQ(clip.end_s(), 0.0f);
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {1.0f, 2.0f}, {0, 0}));
  clip.tracks.push_back(make_track(Interpolation::kLinear, ValueKind::kVector, 1, {0.5f, 1.5f}, {0, 0}));
  clip.tracks.push_back(Track{});  // no keys: ignored
  EXPECT_EQ(clip.start_s(), 0.5f);
  EXPECT_EQ(clip.end_s(), 2.0f);
  EXPECT_EQ(clip.duration_s(), 1.5f);
}

TEST(SampleTrack, StepHoldsThePreviousKey) {
  const Track track = make_track(Interpolation::kStep, ValueKind::kVector, 1, {0.0f, 1.0f, 2.0f}, {10, 20, 30});
  EXPECT_EQ(sample(track, 0.0f)[0], 10.0f);
  EXPECT_EQ(sample(track, 0.5f)[0], 10.0f);
  EXPECT_EQ(sample(track, 0.999f)[0], 10.0f);
  EXPECT_EQ(sample(track, 1.0f)[0], 20.0f);
  EXPECT_EQ(sample(track, 1.9999f)[0], 20.0f);
  EXPECT_EQ(sample(track, 2.0f)[0], 30.0f);
}

TEST(SampleTrack, LinearVectorIsComponentWiseLerp) {
  const Track track = make_track(Interpolation::kLinear, ValueKind::kVector, 3, {1.0f, 3.0f}, {0, 0, 0, 2, 4, -6});
  const auto v = sample(track, 1.5f);  // u = 0.25
  EXPECT_FLOAT_EQ(v[0], 0.5f);
  EXPECT_FLOAT_EQ(v[1], 1.0f);
  EXPECT_FLOAT_EQ(v[2], -1.5f);
}

TEST(SampleTrack, LinearQuaternionIsSlerp) {
  // Identity to 90 degrees about z: a quarter of the way is 22.5 degrees (not what lerp gives).
  const Track track = make_track(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f},
                                 concat({0, 0, 0, 1}, z_rotation(std::numbers::pi / 2)));
  const auto q = sample(track, 0.25f);
  const auto expected = z_rotation(std::numbers::pi / 8);
  EXPECT_TRUE(test::quat_equal_up_to_sign(as_quat(q), as_quat(expected), kUnitTolerance));
}

TEST(SampleTrack, LinearQuaternionTakesTheShortestPathWhenDotIsNegative) {
  // -q is the same 90 degree rotation; the naive arc would pass through 135 degrees the long way.
  auto negated = z_rotation(std::numbers::pi / 2);
  for (float& c : negated) c = -c;
  const Track track =
      make_track(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f}, concat({0, 0, 0, 1}, negated));
  const auto q = sample(track, 0.5f);
  EXPECT_TRUE(test::quat_equal_up_to_sign(as_quat(q), as_quat(z_rotation(std::numbers::pi / 4)), kUnitTolerance));
}

TEST(SampleTrack, LinearQuaternionNearlyEqualKeysFallBackSmoothly) {
  const Track track = make_track(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f},
                                 concat(z_rotation(0.3), z_rotation(0.3 + 1e-4)));
  const auto q = sample(track, 0.5f);
  EXPECT_TRUE(test::quat_equal_up_to_sign(as_quat(q), as_quat(z_rotation(0.3 + 0.5e-4)), kUnitTolerance));
}

TEST(SampleTrack, LinearQuaternionMatchesReferenceSlerp) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const auto a = random_unit_quat(rng);
    auto b = random_unit_quat(rng);
    if (i % 3 == 0) {  // also nearby keys, the common case in real animation
      for (int c = 0; c < 4; ++c) b[c] = a[c] + 0.02f * (b[c] - a[c]);
      glm::vec4 n = glm::normalize(glm::vec4(b[0], b[1], b[2], b[3]));
      b = {n.x, n.y, n.z, n.w};
    }
    const Track track = make_track(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f}, concat(a, b));
    const float u = unit(rng);
    const glm::dquat expected = reference_slerp(a.data(), b.data(), u);
    const auto q = sample(track, u);
    EXPECT_TRUE(test::quat_equal_up_to_sign(as_quat(q), glm::quat(expected), 1e-6f)) << "case " << i;
  }
}

TEST(SampleTrack, CubicSplineUsesTangentsScaledByTheInterval) {
  // Keys at 1 s and 3 s (td = 2): key 0 value 1, out-tangent 0.5; key 1 in-tangent -1, value 3.
  // At s = 0.5: 0.5*1 + 2*0.125*0.5 + 0.5*3 + 2*(-0.125)*(-1) = 2.375 (2.1875 if td were ignored).
  const Track track =
      make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {1.0f, 3.0f}, {0, 1, 0.5f, -1, 3, 0});
  EXPECT_FLOAT_EQ(sample(track, 2.0f)[0], 2.375f);
  // At s = 0.25: 0.84375*1 + 0.28125*0.5 + 0.15625*3 + (-0.09375)*(-1) = 1.546875.
  EXPECT_FLOAT_EQ(sample(track, 1.5f)[0], 1.546875f);
  EXPECT_EQ(sample(track, 1.0f)[0], 1.0f);
  EXPECT_EQ(sample(track, 3.0f)[0], 3.0f);
}

TEST(SampleTrack, CubicSplineQuaternionIsNormalised) {
  // Zero tangents, s = 0.5: the raw result is the average of the keys, which normalises to 45 degrees.
  const std::vector<float> zero{0, 0, 0, 0};
  const Track track = make_track(
      Interpolation::kCubicSpline, ValueKind::kQuaternion, 4, {0.0f, 1.0f},
      concat(concat(concat(zero, {0, 0, 0, 1}), zero), concat(concat(zero, z_rotation(std::numbers::pi / 2)), zero)));
  const auto q = sample(track, 0.5f);
  EXPECT_NEAR(glm::length(glm::vec4(q[0], q[1], q[2], q[3])), 1.0f, kUnitTolerance);
  EXPECT_TRUE(test::quat_equal_up_to_sign(as_quat(q), as_quat(z_rotation(std::numbers::pi / 4)), kUnitTolerance));
}

TEST(SampleTrack, HoldsTheEndValuesOutsideTheKeys) {
  const Track linear = make_track(Interpolation::kLinear, ValueKind::kVector, 2, {1.0f, 2.0f}, {1, 2, 3, 4});
  EXPECT_EQ(sample(linear, -5.0f), (std::vector<float>{1, 2}));
  EXPECT_EQ(sample(linear, 0.999f), (std::vector<float>{1, 2}));
  EXPECT_EQ(sample(linear, 2.0f), (std::vector<float>{3, 4}));
  EXPECT_EQ(sample(linear, 100.0f), (std::vector<float>{3, 4}));
  EXPECT_EQ(sample(linear, std::nanf("")), (std::vector<float>{1, 2}));
  // CUBICSPLINE holds the value, not a tangent.
  const Track cubic = make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {1.0f, 2.0f}, {9, 1, 9, 9, 3, 9});
  EXPECT_EQ(sample(cubic, 0.0f)[0], 1.0f);
  EXPECT_EQ(sample(cubic, 5.0f)[0], 3.0f);
}

TEST(SampleTrack, OneKeyTrackIsConstant) {
  for (const Interpolation interpolation : {Interpolation::kStep, Interpolation::kLinear}) {
    const Track track = make_track(interpolation, ValueKind::kVector, 3, {0.5f}, {1, 2, 3});
    for (const float t : {-1.0f, 0.0f, 0.5f, 0.7f, 100.0f}) EXPECT_EQ(sample(track, t), (std::vector<float>{1, 2, 3}));
  }
  const Track cubic = make_track(Interpolation::kCubicSpline, ValueKind::kVector, 1, {0.5f}, {7, 1, 7});
  EXPECT_EQ(sample(cubic, 3.0f)[0], 1.0f);
  TrackCursor cursor(cubic);
  float out = 0.0f;
  cursor.sample(0.0f, std::span(&out, 1));
  EXPECT_EQ(out, 1.0f);
  cursor.sample(2.0f, std::span(&out, 1));
  EXPECT_EQ(out, 1.0f);
}

TEST(SampleTrack, SamplingAtAKeyReturnsItsValue) {
  std::mt19937 rng(11);
  for (const Interpolation interpolation :
       {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline}) {
    for (const ValueKind kind : {ValueKind::kVector, ValueKind::kQuaternion}) {
      const int width = kind == ValueKind::kQuaternion ? 4 : 3;
      const Track track = random_track(rng, interpolation, kind, width, 20);
      for (std::size_t k = 0; k < track.key_count(); ++k) {
        const auto v = sample(track, track.times[k]);
        for (int i = 0; i < width; ++i) EXPECT_NEAR(v[i], track.key_value(k)[i], kUnitTolerance) << "key " << k;
      }
    }
  }
}

TEST(SampleTrack, QuaternionsStayUnit) {
  std::mt19937 rng(5);
  for (const Interpolation interpolation :
       {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline}) {
    const Track track = random_track(rng, interpolation, ValueKind::kQuaternion, 4, 30);
    std::uniform_real_distribution<float> time(track.start_s() - 1.0f, track.end_s() + 1.0f);
    for (int i = 0; i < 2000; ++i) {
      const auto q = sample(track, time(rng));
      EXPECT_NEAR(glm::length(glm::vec4(q[0], q[1], q[2], q[3])), 1.0f, kUnitTolerance);
    }
  }
}

TEST(TrackCursor, IsBitIdenticalToSampleTrack) {
  std::mt19937 rng(42);
  for (const Interpolation interpolation :
       {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline}) {
    for (const ValueKind kind : {ValueKind::kVector, ValueKind::kQuaternion}) {
      const int width = kind == ValueKind::kQuaternion ? 4 : 3;
      const Track track = random_track(rng, interpolation, kind, width, 40);
      std::uniform_real_distribution<float> time(track.start_s() - 0.5f, track.end_s() + 0.5f);
      std::vector<float> times;
      for (int i = 0; i < 3000; ++i) times.push_back(time(rng));  // random jumps both ways
      std::vector<float> increasing = times;
      std::sort(increasing.begin(), increasing.end());
      times.insert(times.end(), increasing.begin(), increasing.end());
      times.insert(times.end(), track.times.begin(), track.times.end());  // exactly at the keys
      TrackCursor cursor(track);
      std::vector<float> a(width);
      std::vector<float> b(width);
      for (const float t : times) {
        sample_track(track, t, a);
        cursor.sample(t, b);
        ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof(float) * width), 0) << "t = " << t;
      }
    }
  }
}

}  // namespace
}  // namespace anim

// ---- some joints' tracks: select_channels / merge_channels -------------------------------------

namespace anim {
namespace {

// Node 0 and node 1 share track 0 (one sampler, two channels); node 1 also has track 1.
Clip shared_clip() {
  Clip clip;
  clip.name = "Shared";
  for (float k : {1.0f, 2.0f}) {
    Track t;
    t.width = 3;
    t.times = {0.0f, k};
    t.values = {0, 0, 0, k, k, k};
    t.source = static_cast<int>(k) - 1;
    clip.tracks.push_back(t);
  }
  clip.channels = {{0, 0, TrackPath::kTranslation, 0},
                   {0, 1, TrackPath::kScale, 1},
                   {1, 1, TrackPath::kTranslation, 2},
                   {0, -1, TrackPath::kPointer, 3}};
  return clip;
}

TEST(SelectChannels, TakesTheSelectedNodesChannelsWithOneCopyPerTrack) {
  const Clip clip = shared_clip();
  const Clip part = select_channels(clip, {false, true});
  ASSERT_EQ(part.channels.size(), 2u);
  ASSERT_EQ(part.tracks.size(), 2u);
  EXPECT_EQ(part.channels[0].node, 1);
  EXPECT_EQ(part.channels[0].path, TrackPath::kScale);
  EXPECT_EQ(part.tracks[part.channels[0].track].times, clip.tracks[0].times);
  EXPECT_EQ(part.tracks[part.channels[1].track].times, clip.tracks[1].times);
  EXPECT_TRUE(select_channels(clip, {}).channels.empty()) << "a channel without a node is never selected";
}

TEST(MergeChannels, ASharedTrackStaysForTheOthersAndTheSelectedGetTheEditedCopy) {
  Clip clip = shared_clip();
  const std::vector<bool> nodes{false, true};
  Clip part = select_channels(clip, nodes);
  for (Track& t : part.tracks)
    for (float& time : t.times) time *= 2;
  merge_channels(clip, part, nodes);
  ASSERT_EQ(clip.tracks.size(), 3u) << "track 0 is shared with node 0: the edit is appended";
  EXPECT_EQ(clip.channels[0].track, 0);
  EXPECT_EQ(clip.tracks[0].times, (std::vector<float>{0.0f, 1.0f}));
  EXPECT_EQ(clip.channels[1].track, 2);
  EXPECT_EQ(clip.tracks[2].times, (std::vector<float>{0.0f, 2.0f}));
  EXPECT_EQ(clip.channels[2].track, 1) << "a track only selected channels use is replaced in place";
  EXPECT_EQ(clip.tracks[1].times, (std::vector<float>{0.0f, 4.0f}));
  EXPECT_EQ(clip.channels[3].track, 0);
}

}  // namespace
}  // namespace anim
