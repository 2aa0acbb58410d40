// Tests for per-track key reduction: the error measures, quantisation as readers decode it, and
// reduction of LINEAR, STEP and CUBICSPLINE tracks checked against the original at many instants.
#include "libanim/compress/key_reduction.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "libanim/math/quat.h"
#include "support/tracks.h"

namespace anim {
namespace {

// Rotation about z by angle_rad, glTF order x, y, z, w.
std::vector<float> z_turn(double angle_rad) {
  return {0.0f, 0.0f, static_cast<float>(std::sin(angle_rad / 2)), static_cast<float>(std::cos(angle_rad / 2))};
}

// A LINEAR track sampled from f at `keys` even keys over [0, 1] s.
template <typename F>
Track sampled(ValueKind kind, int width, int keys, F f) {
  Track t = make(Interpolation::kLinear, kind, width, {}, {});
  for (int k = 0; k < keys; ++k) {
    const double time = static_cast<double>(k) / (keys - 1);
    t.times.push_back(static_cast<float>(time));
    const std::vector<float> v = f(time);
    t.values.insert(t.values.end(), v.begin(), v.end());
  }
  return t;
}

// The largest error of `b` against `a` over `samples` even instants of a's span.
double max_error(const Track& a, const Track& b, const ErrorMeasure& m, int samples = 4001) {
  double worst = 0;
  for (int i = 0; i < samples; ++i) {
    const double t = a.start_s() + (a.end_s() - a.start_s()) * i / (samples - 1);
    const std::vector<float> va = at(a, t), vb = at(b, t);
    worst = std::max(worst, value_error(m, va.data(), vb.data(), a.width));
  }
  return worst;
}

ReductionOptions options_for(ValueMetric metric, double tolerance, double scale = 1.0) {
  ReductionOptions o;
  o.measure.metric = metric;
  o.measure.scale = scale;
  o.tolerance = tolerance;
  return o;
}

TEST(ValueError, AngleIsTheRotationBetweenTheTwoTimesScaleAndIgnoresSign) {
  const ErrorMeasure m{ValueMetric::kAngle, 2.0, {}};
  const std::vector<float> a = z_turn(0.1), b = z_turn(0.35);
  EXPECT_NEAR(value_error(m, a.data(), b.data(), 4), 2.0 * 0.25, 1e-6);
  const std::vector<float> minus_b{-b[0], -b[1], -b[2], -b[3]};
  EXPECT_NEAR(value_error(m, a.data(), minus_b.data(), 4), 2.0 * 0.25, 1e-6);
  // Accurate far below where acos of a dot product has any digit left.
  const std::vector<float> c = z_turn(1e-5);
  EXPECT_NEAR(value_error({ValueMetric::kAngle, 1.0, {}}, z_turn(0).data(), c.data(), 4), 1e-5, 1e-9);
}

TEST(ValueError, EuclideanAndWeighted) {
  const float a[3] = {0, 0, 0}, b[3] = {3, 4, 0};
  EXPECT_DOUBLE_EQ(value_error({ValueMetric::kEuclidean, 0.5, {}}, a, b, 3), 2.5);
  EXPECT_DOUBLE_EQ(value_error({ValueMetric::kWeighted, 1.0, {1.0, 10.0, 100.0}}, a, b, 3), 3.0 + 40.0);
}

TEST(Quantization, TheIntegerCodeRoundsHalfAwayFromZeroAndClamps) {
  EXPECT_EQ(quantized_code(0.5f, Quantization::kSigned16), 16384) << "16383.5 rounds up";
  EXPECT_EQ(quantized_code(-0.5f, Quantization::kSigned16), -16384);
  EXPECT_EQ(quantized_code(-3.0f, Quantization::kSigned16), -32767) << "clamped to -1, never -32768";
  EXPECT_EQ(quantized_code(2.0f, Quantization::kUnsigned16), 65535);
  EXPECT_EQ(quantized_code(-0.1f, Quantization::kUnsigned16), 0);
  EXPECT_EQ(quantized_code(0.7f, Quantization::kNone), 0);
  EXPECT_EQ(quantize_value(0.3f, Quantization::kUnsigned16),
            static_cast<float>(quantized_code(0.3f, Quantization::kUnsigned16) / 65535.0));
  EXPECT_EQ(quantized_code(0.5f, Quantization::kUnsigned8), 128) << "127.5 rounds up";
  EXPECT_EQ(quantized_code(0.3f, Quantization::kUnsigned8), 77) << "76.5 rounds up";
  EXPECT_EQ(quantized_code(1.5f, Quantization::kUnsigned8), 255);
  EXPECT_EQ(quantized_code(-0.5f, Quantization::kUnsigned8), 0);
  EXPECT_EQ(quantized_code(0.5f, Quantization::kSigned8), 64) << "63.5 rounds up";
  EXPECT_EQ(quantized_code(-0.5f, Quantization::kSigned8), -64);
  EXPECT_EQ(quantized_code(-3.0f, Quantization::kSigned8), -127) << "clamped to -1, never -128";
}

TEST(Quantization, DecodesAsGltfReadersDoAndIsChosenByRange) {
  EXPECT_EQ(quantize_value(0.5f, Quantization::kSigned16), static_cast<float>(16384 / 32767.0));
  EXPECT_EQ(quantize_value(-2.0f, Quantization::kSigned16), -1.0f);
  EXPECT_EQ(quantize_value(0.25f, Quantization::kUnsigned16), static_cast<float>(16384 / 65535.0));
  EXPECT_EQ(quantize_value(0.3f, Quantization::kNone), 0.3f);
  EXPECT_EQ(quantize_value(0.3f, Quantization::kUnsigned8), static_cast<float>(77 / 255.0));
  EXPECT_EQ(quantize_value(1.0f, Quantization::kUnsigned8), 1.0f);
  EXPECT_EQ(quantize_value(0.0f, Quantization::kUnsigned8), 0.0f);
  EXPECT_EQ(quantize_value(-0.5f, Quantization::kSigned8), static_cast<float>(-64 / 127.0));
  EXPECT_EQ(quantization_bytes(Quantization::kSigned8), 1u);
  using Q = std::vector<Quantization>;
  const Track weights = make(Interpolation::kLinear, ValueKind::kVector, 2, {0, 1}, {0, 0.5f, 1, 0.25f});
  EXPECT_EQ(quantizations_for(weights, TrackPath::kWeights), (Q{Quantization::kUnsigned8, Quantization::kUnsigned16}));
  const Track signed_weights = make(Interpolation::kLinear, ValueKind::kVector, 1, {0, 1}, {-0.5f, 1});
  EXPECT_EQ(quantizations_for(signed_weights, TrackPath::kWeights),
            (Q{Quantization::kSigned8, Quantization::kSigned16}));
  const Track big = make(Interpolation::kLinear, ValueKind::kVector, 1, {0, 1}, {0, 2});
  EXPECT_EQ(quantizations_for(big, TrackPath::kWeights), Q{});
  EXPECT_EQ(quantizations_for(big, TrackPath::kTranslation), Q{});
  EXPECT_EQ(quantizations_for(weights, TrackPath::kScale), Q{});
  const Track turn = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0}, z_turn(1));
  EXPECT_EQ(quantizations_for(turn, TrackPath::kRotation), (Q{Quantization::kSigned8, Quantization::kSigned16}));
}

// A rotation takes a signed byte where its rounding (about 1/127 a component, some 0.5 degrees)
// stays within half the bound: a bone of short reach (a large angle tolerance), else a short.
TEST(ReduceNarrowest, SignedBytesForRotationsWhereTheReachAllowsShortsOtherwise) {
  const std::vector<Quantization> signed_widths = {Quantization::kSigned8, Quantization::kSigned16};
  const Track wave = sampled(ValueKind::kQuaternion, 4, 61, [](double t) { return z_turn(1.5 * std::sin(3 * t)); });
  // A bone 1 m long at a 1 mm bound: 1e-3 rad; a byte's rounding is well over half of that.
  ReductionOptions o = options_for(ValueMetric::kAngle, 1e-3);
  const ReducedTrack long_bone = reduce_narrowest(wave, o, signed_widths);
  EXPECT_EQ(long_bone.quantization, Quantization::kSigned16);
  EXPECT_LE(max_error(wave, long_bone.track, o.measure), o.tolerance * (1 + 1e-4));
  // A bone 1 cm long at the same bound: 0.1 rad, and the byte is the fewer bytes.
  o.measure.scale = 0.01;
  const ReducedTrack short_bone = reduce_narrowest(wave, o, signed_widths);
  EXPECT_EQ(short_bone.quantization, Quantization::kSigned8);
  EXPECT_LE(max_error(wave, short_bone.track, o.measure), o.tolerance * (1 + 1e-4));
  for (const float v : short_bone.track.values) EXPECT_EQ(v, quantize_value(v, Quantization::kSigned8));
}

// Morph weights of 0 and 1 (a vertex-animation bake) are exact in a byte; weights between take a
// byte only where its rounding (up to 1/510) stays within the bound, else a short.
TEST(ReduceNarrowest, BytesWhereExactOrWithinTheBoundShortsOtherwise) {
  const std::vector<Quantization> unsigned_widths = {Quantization::kUnsigned8, Quantization::kUnsigned16};
  ReductionOptions o;
  o.measure = {ValueMetric::kWeighted, 1.0, {2.0, 2.0}};
  o.tolerance = 1e-3;
  // Frame k shows target k % 2 alone (STEP: every change is a jump that stays).
  std::vector<float> times, values;
  for (int k = 0; k < 8; ++k) {
    times.push_back(k / 30.0f);
    values.insert(values.end(), {k % 2 == 0 ? 1.0f : 0.0f, k % 2 == 0 ? 0.0f : 1.0f});
  }
  const Track frames = make(Interpolation::kStep, ValueKind::kVector, 2, times, values);
  const ReducedTrack exact = reduce_narrowest(frames, o, unsigned_widths);
  EXPECT_EQ(exact.quantization, Quantization::kUnsigned8);
  EXPECT_EQ(exact.track.values, frames.values) << "0 and 1 are exact";
  EXPECT_EQ(exact.max_error, 0.0);
  EXPECT_EQ(track_bytes(exact.track, exact.quantization), 8 * 4 + 16 * 1u);
  // A smooth weight: a byte's rounding (up to 2 * 2 / 510 here) is over half of 1e-3, a short's is not.
  const Track smooth = sampled(ValueKind::kVector, 2, 61, [](double t) {
    return std::vector<float>{static_cast<float>(0.5 + 0.5 * std::sin(3 * t)),
                              static_cast<float>(0.5 - 0.5 * std::cos(2 * t))};
  });
  const ReducedTrack tight = reduce_narrowest(smooth, o, unsigned_widths);
  EXPECT_EQ(tight.quantization, Quantization::kUnsigned16);
  EXPECT_LE(tight.max_error, o.tolerance);
  // At a bound 100 times looser the byte's rounding fits, and it is the fewer bytes.
  o.tolerance = 0.1;
  const ReducedTrack loose = reduce_narrowest(smooth, o, unsigned_widths);
  EXPECT_EQ(loose.quantization, Quantization::kUnsigned8);
  EXPECT_LE(loose.max_error, o.tolerance);
  for (const float v : loose.track.values) EXPECT_EQ(v, quantize_value(v, Quantization::kUnsigned8));
  // Without quantisations: floats.
  EXPECT_EQ(reduce_narrowest(smooth, o, {}).quantization, Quantization::kNone);
}

TEST(ReduceTrack, AStraightLineKeepsItsEnds) {
  const Track line = sampled(ValueKind::kVector, 3, 121, [](double t) {
    return std::vector<float>{float(t), float(2 * t), 0};
  });
  const ReducedTrack r = reduce_track(line, options_for(ValueMetric::kEuclidean, 1e-4));
  ASSERT_EQ(r.track.key_count(), 2u);
  EXPECT_EQ(r.track.times.front(), 0.0f);
  EXPECT_EQ(r.track.times.back(), 1.0f);
  EXPECT_LE(r.max_error, 1e-4);
}

TEST(ReduceTrack, ACurveStaysWithinTheToleranceEverywhereWithFewerKeys) {
  const Track wave = sampled(ValueKind::kVector, 3, 241, [](double t) {
    return std::vector<float>{float(std::sin(6 * t)), float(std::cos(3 * t)), float(t * t)};
  });
  for (const double tolerance : {1e-2, 1e-3, 1e-4}) {
    const auto o = options_for(ValueMetric::kEuclidean, tolerance);
    const ReducedTrack r = reduce_track(wave, o);
    EXPECT_LT(r.track.key_count(), wave.key_count()) << tolerance;
    EXPECT_LE(max_error(wave, r.track, o.measure), tolerance * (1 + 1e-6)) << tolerance;
    EXPECT_EQ(r.track.times.front(), wave.times.front());
    EXPECT_EQ(r.track.times.back(), wave.times.back());
  }
}

TEST(ReduceTrack, RotationsAreCheckedBetweenKeysWhereSlerpLeavesTheChord) {
  // A wobbling turn: about z, then tilting about x.
  const Track turn = sampled(ValueKind::kQuaternion, 4, 181, [](double t) {
    const glm::quat q = glm::angleAxis(float(3 * t), glm::vec3(0, 0, 1)) *
                        glm::angleAxis(float(0.3 * std::sin(10 * t)), glm::vec3(1, 0, 0));
    return std::vector<float>{q.x, q.y, q.z, q.w};
  });
  const auto o = options_for(ValueMetric::kAngle, 1e-3, 1.0);
  const ReducedTrack r = reduce_track(turn, o);
  EXPECT_LT(r.track.key_count(), turn.key_count() / 2);
  EXPECT_LE(max_error(turn, r.track, o.measure), 1e-3 * (1 + 1e-4));
}

TEST(ReduceTrack, ConstantBecomesOneKeyAndStepKeepsItsJumpsExactly) {
  const Track still = sampled(ValueKind::kVector, 3, 30, [](double t) {
    return std::vector<float>{1, 2, float(1e-6 * t)};
  });
  EXPECT_EQ(reduce_track(still, options_for(ValueMetric::kEuclidean, 1e-4)).track.key_count(), 1u);

  const Track step = make(Interpolation::kStep, ValueKind::kVector, 1, {0, 1, 2, 3, 4, 5}, {0, 0, 1, 1, 1, 0.5f});
  const ReducedTrack r = reduce_track(step, options_for(ValueMetric::kEuclidean, 1e-3));
  EXPECT_EQ(r.track.interpolation, Interpolation::kStep);
  EXPECT_EQ(r.track.times, (std::vector<float>{0, 2, 5}));
  EXPECT_EQ(r.track.values, (std::vector<float>{0, 1, 0.5f}));
  EXPECT_EQ(
      max_error(step, r.track,
                r.track.kind == ValueKind::kVector ? options_for(ValueMetric::kEuclidean, 0).measure : ErrorMeasure{}),
      0.0);
}

TEST(ReduceTrack, SeamsStayAsTheyAre) {
  // A line that jumps at 0.5 s through two keys 0.1 ms apart, as anim-mix writes a jump.
  Track seam = make(Interpolation::kLinear, ValueKind::kVector, 1, {}, {});
  for (int k = 0; k <= 10; ++k) {
    seam.times.push_back(0.05f * k);
    seam.values.push_back(0.0f);
  }
  seam.times.push_back(0.5001f);
  seam.values.push_back(1.0f);
  for (int k = 11; k <= 20; ++k) {
    seam.times.push_back(0.05f * k);
    seam.values.push_back(1.0f);
  }
  const ReducedTrack r = reduce_track(seam, options_for(ValueMetric::kEuclidean, 1e-3));
  EXPECT_EQ(r.track.times, (std::vector<float>{0.0f, 0.5f, 0.5001f, 1.0f}));
  EXPECT_EQ(r.track.values, (std::vector<float>{0, 0, 1, 1}));
}

TEST(ReduceTrack, CubicBecomesLinearOnlyWhereThatIsSmallerWithinTheBound) {
  // A smooth S with many keys: the linear version is smaller and within the bound.
  Track cubic = make(Interpolation::kCubicSpline, ValueKind::kVector, 1, {}, {});
  for (int k = 0; k <= 40; ++k) {
    const double t = k / 40.0;
    cubic.times.push_back(static_cast<float>(t));
    const float slope = static_cast<float>(std::cos(3 * t) * 3);
    cubic.values.insert(cubic.values.end(), {slope, static_cast<float>(std::sin(3 * t)), slope});
  }
  const auto o = options_for(ValueMetric::kEuclidean, 1e-3);
  const ReducedTrack r = reduce_track(cubic, o);
  EXPECT_EQ(r.track.interpolation, Interpolation::kLinear);
  EXPECT_LT(track_bytes(r.track, Quantization::kNone), track_bytes(cubic, Quantization::kNone));
  EXPECT_LE(max_error(cubic, r.track, o.measure), 1e-3 * (1 + 1e-6));

  // Two keys whose tangents make an S through its chord's middle: cubic is already the smallest.
  const Track s = make(Interpolation::kCubicSpline, ValueKind::kVector, 1, {0, 1}, {0, 0, 5, 5, 1, 0});
  const ReducedTrack kept = reduce_track(s, options_for(ValueMetric::kEuclidean, 1e-3));
  EXPECT_EQ(kept.track.interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(kept.track.values, s.values);
  EXPECT_EQ(kept.max_error, 0.0);
}

TEST(ReduceTrack, QuantisedRotationsStayWithinTheBoundOrStayFloat) {
  std::mt19937 rng(7);
  const Track turn = random_track(rng, Interpolation::kLinear, ValueKind::kQuaternion, 60);
  auto o = options_for(ValueMetric::kAngle, 1e-3, 1.0);
  o.quantization = Quantization::kSigned16;
  const ReducedTrack r = reduce_track(turn, o);
  EXPECT_EQ(r.quantization, Quantization::kSigned16);
  for (const float v : r.track.values) EXPECT_EQ(v, quantize_value(v, Quantization::kSigned16));
  EXPECT_LE(max_error(turn, r.track, o.measure), 1e-3 * (1 + 1e-4));

  // A half turn between two keys: quantising could flip the way slerp goes, so floats stay.
  std::vector<float> half = z_turn(0);
  const std::vector<float> end = z_turn(std::numbers::pi - 1e-5);
  half.insert(half.end(), end.begin(), end.end());
  const Track flip = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0, 1}, half);
  const ReducedTrack f = reduce_track(flip, o);
  EXPECT_LE(max_error(flip, f.track, o.measure), 1e-3);
}

TEST(ReduceToKeys, KeepsACommonSubsetOnlyWhereItFits) {
  const Track line = sampled(ValueKind::kVector, 3, 9, [](double t) {
    return std::vector<float>{float(t), 0, float(3 * t)};
  });
  const auto o = options_for(ValueMetric::kEuclidean, 1e-4);
  const auto every_other = reduce_to_keys(line, {0, 2, 4, 6, 8}, o);
  ASSERT_TRUE(every_other.has_value());
  EXPECT_EQ(every_other->track.times, (std::vector<float>{0, 0.25f, 0.5f, 0.75f, 1}));
  // A bend between kept keys: the subset misses it.
  Track bent = line;
  bent.values[3 * 3 + 1] = 0.01f;
  EXPECT_FALSE(reduce_to_keys(bent, {0, 2, 4, 6, 8}, o).has_value());
  EXPECT_TRUE(reduce_to_keys(bent, {0, 2, 3, 4, 6, 8}, o).has_value());
  // The ends must be kept, and CUBICSPLINE is never reduced onto a subset.
  EXPECT_FALSE(reduce_to_keys(line, {0, 4}, o).has_value());
  const Track cubic = make(Interpolation::kCubicSpline, ValueKind::kVector, 1, {0, 1}, {0, 0, 0, 0, 1, 0});
  EXPECT_FALSE(reduce_to_keys(cubic, {0, 1}, o).has_value());
}

// The rotation test decides without an atan2 away from the boundary; at it, the exact error does:
// a middle key exactly `tolerance` off the chord of its neighbours goes at that tolerance (error
// not above it) and stays at the next smaller double.
TEST(ReduceTrack, ARotationExactlyAtTheToleranceGoesAndJustBelowItStays) {
  for (const double bend : {1e-5, 1e-3, 0.3}) {
    const glm::quat off =
        glm::angleAxis(static_cast<float>(bend), glm::vec3(1, 0, 0)) * glm::angleAxis(0.2f, glm::vec3(0, 0, 1));
    const std::vector<float> first = z_turn(0.0), middle{off.x, off.y, off.z, off.w}, last = z_turn(0.4);
    Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0.0f, 1.0f, 2.0f}, {});
    for (const std::vector<float>* v : {&first, &middle, &last}) t.values.insert(t.values.end(), v->begin(), v->end());
    std::vector<float> chord(4);
    slerp_shortest_xyzw(first.data(), last.data(), 0.5f, chord.data());
    ReductionOptions o = options_for(ValueMetric::kAngle, 0.0, 3.0);
    // The mid-interval points lie closer to the chord than the middle key itself.
    o.tolerance = value_error(o.measure, middle.data(), chord.data(), 4);
    EXPECT_EQ(reduce_track(t, o).track.key_count(), 2u) << bend;
    o.tolerance = std::nextafter(o.tolerance, 0.0);
    EXPECT_EQ(reduce_track(t, o).track.key_count(), 3u) << bend;
  }
}

// A prepared track gives the very results of the track itself, at any tolerance and quantisation.
TEST(PreparedTrack, ReducesAsTheTrackItselfDoes) {
  const Track wave = sampled(ValueKind::kQuaternion, 4, 97, [](double t) { return z_turn(2.0 * std::sin(7.0 * t)); });
  const std::vector<Quantization> narrowest{Quantization::kSigned16};
  const PreparedTrack prepared(wave, narrowest);
  for (const double tolerance : {1e-5, 1e-3, 1e-2}) {
    ReductionOptions o = options_for(ValueMetric::kAngle, tolerance);
    const ReducedTrack a = reduce_narrowest(wave, o, narrowest);
    const ReducedTrack b = reduce_narrowest(prepared, o, narrowest);
    EXPECT_EQ(a.track.times, b.track.times) << tolerance;
    EXPECT_EQ(a.track.values, b.track.values) << tolerance;
    EXPECT_EQ(a.quantization, b.quantization) << tolerance;
    EXPECT_EQ(a.max_error, b.max_error) << tolerance;
    o.quantization = a.quantization;
    const std::vector<std::size_t> every_other{0, 2, 4, 96};
    const auto sa = reduce_to_keys(wave, every_other, o);
    const auto sb = reduce_to_keys(prepared, every_other, o);
    ASSERT_EQ(sa.has_value(), sb.has_value()) << tolerance;
    if (sa) {
      EXPECT_EQ(sa->track.values, sb->track.values) << tolerance;
    }
  }
}

TEST(TrackBytes, CountsTimesAndValues) {
  const Track t = make(Interpolation::kLinear, ValueKind::kQuaternion, 4, {0, 1}, std::vector<float>(8, 0.0f));
  EXPECT_EQ(track_bytes(t, Quantization::kNone), 2 * 4 + 8 * 4u);
  EXPECT_EQ(track_bytes(t, Quantization::kSigned16), 2 * 4 + 8 * 2u);
  EXPECT_EQ(track_bytes(t, Quantization::kUnsigned8), 2 * 4 + 8 * 1u);
}

}  // namespace
}  // namespace anim
