// Document-level retime: scale, duration, fps and trim on real assets, and their properties.
#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "libanim/ops/retime.h"
#include "support/assets.h"
#include "support/fixtures.h"
#include "support/hostile_clips.h"

namespace anim::test {
namespace {

constexpr float kValueTolerance = 1e-5f;

Document fixture_document(const FixtureKeys& keys = {}) {
  const std::string text = fixture_text(keys);
  auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                            [](const std::string&) -> Result<Bytes> { return make_error(ErrorCode::kIo, "none"); });
  EXPECT_TRUE(doc.has_value());
  return std::move(*doc);
}

std::vector<float> sample(const Track& t, float time) {
  std::vector<float> out(t.width);
  sample_track(t, time, out);
  return out;
}

// For every track: edited(map(t)) == original(t) at many t inside the original's range.
void expect_same_motion(const Clip& original, const Clip& edited, double scale, double shift) {
  ASSERT_EQ(original.tracks.size(), edited.tracks.size());
  for (std::size_t i = 0; i < original.tracks.size(); ++i) {
    const Track& a = original.tracks[i];
    const Track& b = edited.tracks[i];
    for (int s = 0; s <= 50; ++s) {
      const float t = a.start_s() + (a.end_s() - a.start_s()) * s / 50.0f;
      const auto va = sample(a, t);
      const auto vb = sample(b, static_cast<float>(t * scale + shift));
      for (int c = 0; c < a.width; ++c) ASSERT_NEAR(va[c], vb[c], kValueTolerance) << "track " << i << " t=" << t;
    }
  }
}

TEST(Retime, ScaleStretchesEveryAnimationAboutTimeZero) {
  const auto path = asset("Fox/glTF-Binary/Fox.glb");
  const Document original = load_asset(path);
  Document doc = load_asset(path);
  RetimeOptions o;
  o.scale = 2.0;
  auto report = retime(doc, o);
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->animations.size(), 3u);
  for (int a = 0; a < 3; ++a) {
    auto before = read_clip(original, a);
    auto after = read_clip(doc, a);
    ASSERT_TRUE(before && after);
    EXPECT_NEAR(after->duration_s(), 2 * before->duration_s(), 1e-5);
    expect_same_motion(*before, *after, 2.0, 0.0);
  }
}

TEST(Retime, ScaleThenInverseIsIdentityOnEveryInterpolation) {
  for (const char* file : {"InterpolationTest/glTF-Binary/InterpolationTest.glb",
                           "BoxAnimated/glTF-Binary/BoxAnimated.glb", "RiggedSimple/glTF-Binary/RiggedSimple.glb"}) {
    const Document original = load_asset(asset(file));
    Document doc = load_asset(asset(file));
    for (const double k : {3.0, 1.0 / 3.0}) {
      RetimeOptions o;
      o.scale = k;
      ASSERT_TRUE(retime(doc, o).has_value());
    }
    for (std::size_t a = 0; a < count_of(doc.json, "animations"); ++a) {
      auto before = read_clip(original, static_cast<int>(a));
      auto after = read_clip(doc, static_cast<int>(a));
      ASSERT_TRUE(before && after);
      for (std::size_t t = 0; t < before->tracks.size(); ++t)
        for (std::size_t k = 0; k < before->tracks[t].times.size(); ++k)
          EXPECT_NEAR(before->tracks[t].times[k], after->tracks[t].times[k], 1e-6) << file;
      expect_same_motion(*before, *after, 1.0, 0.0);
    }
  }
}

TEST(Retime, DurationSetsEndMinusStart) {
  Document doc = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  RetimeOptions o;
  o.duration_s = 4.0;
  ASSERT_TRUE(retime(doc, o).has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  EXPECT_NEAR(clip->duration_s(), 4.0, 1e-5);
}

TEST(Retime, FpsPutsEveryTrackOnOneGridAndReportsTheError) {
  const Document original = load_asset(asset("InterpolationTest/glTF-Binary/InterpolationTest.glb"));
  Document doc = load_asset(asset("InterpolationTest/glTF-Binary/InterpolationTest.glb"));
  RetimeOptions o;
  o.fps = 120.0;
  auto report = retime(doc, o);
  ASSERT_TRUE(report.has_value());
  for (std::size_t a = 0; a < count_of(doc.json, "animations"); ++a) {
    auto before = read_clip(original, static_cast<int>(a));
    auto after = read_clip(doc, static_cast<int>(a));
    ASSERT_TRUE(before && after);
    const Track& t = after->tracks[0];
    const auto expected_keys = static_cast<std::size_t>(std::ceil(before->duration_s() * 120.0 - 1e-3)) + 1;
    EXPECT_EQ(t.key_count(), expected_keys);
    EXPECT_NEAR(t.times[1] - t.times[0], 1.0 / 120.0, 1e-6);
    EXPECT_NE(t.interpolation, Interpolation::kCubicSpline);
    EXPECT_EQ(t.interpolation == Interpolation::kStep, before->tracks[0].interpolation == Interpolation::kStep);
    EXPECT_TRUE(report->animations[a].resampled);
  }
  // The LINEAR samplers lie on the grid already except between grid points: tiny error; the
  // CUBICSPLINE ones are approximated by chords: a measurable but small error.
  double worst = 0;
  for (const auto& e : report->animations) worst = std::max({worst, e.max_vector_error, e.max_rotation_error_rad});
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 0.05);
}

TEST(Retime, TrimKeepsTheMotionAndStartsAtFrom) {
  const Document original = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  RetimeOptions o;
  o.animation = "Survey";
  o.trim_from_s = 1.0;
  o.trim_to_s = 2.0;
  ASSERT_TRUE(retime(doc, o).has_value());
  auto before = read_clip(original, 0);
  auto after = read_clip(doc, 0);
  ASSERT_TRUE(before && after);
  EXPECT_NEAR(after->start_s(), 0.0, 1e-6);
  EXPECT_NEAR(after->end_s(), 1.0, 1e-5);
  for (std::size_t i = 0; i < before->tracks.size(); ++i)
    for (int s = 0; s <= 20; ++s) {
      const float t = 1.0f + s / 20.0f;
      const auto va = sample(before->tracks[i], t);
      const auto vb = sample(after->tracks[i], t - 1.0f);
      for (int c = 0; c < before->tracks[i].width; ++c) ASSERT_NEAR(va[c], vb[c], kValueTolerance);
    }
  // The other animations are untouched.
  auto walk_before = read_clip(original, 1);
  auto walk_after = read_clip(doc, 1);
  ASSERT_TRUE(walk_before && walk_after);
  EXPECT_EQ(walk_before->tracks[0].times, walk_after->tracks[0].times);
}

TEST(Retime, TrimStartingBeforeTheFirstKeyKeepsTheLeadIn) {
  // RiggedSimple's keys start at 0.0417 s: trimming from 0 keeps that lead-in.
  Document doc = load_asset(asset("RiggedSimple/glTF-Binary/RiggedSimple.glb"));
  RetimeOptions o;
  o.trim_from_s = 0.0;
  o.trim_to_s = 1.0;
  ASSERT_TRUE(retime(doc, o).has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  EXPECT_NEAR(clip->start_s(), 0.0416667, 1e-5);
  EXPECT_NEAR(clip->end_s(), 1.0, 1e-5);
}

TEST(Retime, RejectsOptionValuesOutOfRange) {
  struct Case {
    RetimeOptions options;
    const char* mentions;
  };
  std::vector<Case> cases(7);
  cases[0].options.scale = -1;
  cases[0].mentions = "`scale` must be a positive finite number, not -1.0";
  cases[1].options.scale = std::numeric_limits<double>::infinity();
  cases[1].mentions = "`scale` must be a positive finite number, not inf";
  cases[2].options.duration_s = 0;
  cases[2].mentions = "`duration_s` must be a positive finite number, not 0.0";
  cases[3].options.fps = -30;
  cases[3].mentions = "`fps` must be a positive finite number, not -30.0";
  cases[4].options.scale = 2;
  cases[4].options.duration_s = 2;
  cases[4].mentions = "`scale` and `duration_s` cannot be combined";
  cases[5].options.trim_from_s = 2;
  cases[5].options.trim_to_s = 1;
  cases[5].mentions = "`trim_from_s` must be less than `trim_to_s`";
  cases[6].options.trim_from_s = 5;
  cases[6].options.trim_to_s = 6;
  cases[6].mentions = "does not overlap";
  {
    Document doc = fixture_document();
    RetimeOptions baseline;
    baseline.scale = 2;
    baseline.trim_from_s = 0.25;
    baseline.trim_to_s = 0.75;
    ASSERT_TRUE(retime(doc, baseline).has_value()) << "the baseline succeeds";
  }
  for (const Case& c : cases) {
    Document doc = fixture_document();
    auto r = retime(doc, c.options);
    ASSERT_FALSE(r.has_value()) << c.mentions;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << r.error().message;
  }
}

TEST(Retime, RejectsUnknownAnimation) {
  Document doc = fixture_document();
  RetimeOptions o;
  o.animation = "Walk";
  o.scale = 2;
  auto r = retime(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().pointer, "/animations");
  EXPECT_NE(r.error().message.find("'Turn'"), std::string::npos) << "lists the animations there are";
}

TEST(Retime, ScaleThatOverflowsFloatTimesIsRejected) {
  Document doc = fixture_document();
  RetimeOptions o;
  o.scale = 1e300;
  auto r = retime(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("`scale` 1e300 takes the last key (at 1 s)"), std::string::npos)
      << r.error().message;
}

TEST(Retime, SelectsAnimationByIndex) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  RetimeOptions o;
  o.animation = "2";
  o.scale = 2;
  auto report = retime(doc, o);
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->animations.size(), 1u);
  EXPECT_EQ(report->animations[0].name, "Run");
}

// ---- some joints' tracks (RetimeOptions::joints, the paper's section 5.2) -----------------------

bool is_tail(const Document& doc, const Channel& c) { return node_name(doc, c.node).rfind("b_Tail", 0) == 0; }

TEST(RetimeJoints, ScaleStretchesOnlyTheJointsTracksAndKeepsTheOthersExactly) {
  const auto path = asset("Fox/glTF-Binary/Fox.glb");
  const Document original = load_asset(path);
  Document doc = load_asset(path);
  RetimeOptions o;
  o.animation = "Walk";
  o.scale = 2.0;
  o.joints = {"b_Tail*"};
  auto report = retime(doc, o);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  ASSERT_EQ(report->animations.size(), 1u);
  const Clip before = *read_clip(original, 1), after = *read_clip(doc, 1);
  ASSERT_EQ(before.channels.size(), after.channels.size());
  int tails = 0;
  for (std::size_t c = 0; c < before.channels.size(); ++c) {
    const Track& a = before.tracks[before.channels[c].track];
    const Track& b = after.tracks[after.channels[c].track];
    EXPECT_EQ(before.channels[c].node, after.channels[c].node);
    if (is_tail(original, before.channels[c])) {
      ++tails;
      EXPECT_NEAR(b.end_s(), 2 * a.end_s(), 1e-5);
      ASSERT_EQ(a.values, b.values);
    } else {
      EXPECT_EQ(a.times, b.times) << node_name(original, before.channels[c].node);
      EXPECT_EQ(a.values, b.values);
    }
  }
  EXPECT_EQ(tails, 3);
  // The untouched tracks' samplers keep their accessors: their bytes are the input's.
  const auto& s0 = original.json["animations"][1]["samplers"];
  const auto& s1 = doc.json["animations"][1]["samplers"];
  for (std::size_t c = 0; c < before.channels.size(); ++c)
    if (!is_tail(original, before.channels[c])) {
      EXPECT_EQ(s0[before.channels[c].track]["input"], s1[after.channels[c].track]["input"]);
    }
  // The other animations are not touched at all.
  EXPECT_EQ(original.json["animations"][0].dump(), doc.json["animations"][0].dump());
}

TEST(RetimeJoints, EveryJointIsTheSameAsNoJoints) {
  for (const char* glob : {"*", "b_*"}) {
    Document all = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
    Document some = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
    RetimeOptions o;
    o.duration_s = 3.0;
    ASSERT_TRUE(retime(all, o).has_value());
    o.joints = {glob};
    ASSERT_TRUE(retime(some, o).has_value());
    EXPECT_EQ(all.json.dump(), some.json.dump()) << glob;
  }
}

TEST(RetimeJoints, TrimAndFpsSeeOnlyTheJointsKeys) {
  Document doc = fixture_document();
  RetimeOptions o;
  o.fps = 10;
  o.trim_from_s = 0.25;
  o.trim_to_s = 0.75;
  o.joints = {"Arm"};
  auto report = retime(doc, o);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  const Clip clip = *read_clip(doc, 0);
  const Track& arm = clip.tracks[clip.channels[0].track];
  const Track& root = clip.tracks[clip.channels[1].track];
  EXPECT_EQ(arm.key_count(), 6u);  // 0, 0.1, ..., 0.5
  EXPECT_NEAR(arm.end_s(), 0.5, 1e-6);
  EXPECT_EQ(root.times, (std::vector<float>{0.0f, 0.5f, 1.0f}));
  EXPECT_EQ(root.values, (std::vector<float>{0, 0, 0, 0, 1, 0, 0, 2, 0}));
  EXPECT_NEAR(report->animations[0].duration_s, 1.0, 1e-6) << "the clip keeps Root's keys to 1 s";
}

TEST(RetimeJoints, RejectsAGlobThatMatchesNoNodeNamingIt) {
  RetimeOptions o;
  o.scale = 2;
  o.joints = {"Arm"};
  Document doc = fixture_document();
  ASSERT_TRUE(retime(doc, o).has_value()) << "the baseline succeeds";
  o.joints = {"Arm", "Leg*"};
  doc = fixture_document();
  auto r = retime(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "`joints`: no joint matches 'Leg*' (and Leg* is not a node index: 2 nodes)");
  EXPECT_EQ(r.error().pointer, "/nodes");
}

TEST(RetimeJoints, RejectsJointsThatNoAnimationMoves) {
  auto json = fixture_json();
  json["nodes"].push_back({{"name", "Prop"}});
  const std::string text = json.dump();
  auto parse = [&] {
    auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                              [](const std::string&) -> Result<Bytes> { return make_error(ErrorCode::kIo, "none"); });
    EXPECT_TRUE(doc.has_value());
    return std::move(*doc);
  };
  RetimeOptions o;
  o.scale = 2;
  o.joints = {"Root"};
  Document doc = parse();
  ASSERT_TRUE(retime(doc, o).has_value()) << "the baseline succeeds";
  o.joints = {"Prop"};
  doc = parse();
  auto r = retime(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "no animation has a track on the nodes that `joints` matches");
}

}  // namespace
}  // namespace anim::test

// ---- stated work limits (libanim/core/limits.h) -------------------------------------------------

namespace anim::test {
namespace {

Result<RetimeReport> retime_with(Document& doc, void (*set)(RetimeOptions&)) {
  RetimeOptions o;
  set(o);
  return retime(doc, o);
}

TEST(RetimeLimits, AnAbsurdFpsIsRefusedWithTheEstimateBeforeAnyWork) {
  Document doc = document_of(clip_with_times({0.0f, 1.0f, 2.0f}));
  const Document before = doc;
  auto r = retime_with(doc, [](RetimeOptions& o) { o.fps = 1e9; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "`fps` 1e9 over 2 s would write 2e9 keys per track; at most 4194304 (kMaxKeysPerTrack)");
  EXPECT_EQ(r.error().pointer, "/animations/0");
  EXPECT_EQ(doc.json, before.json);
}

TEST(RetimeLimits, KeyTimesSpanning3e38SecondsAreTheInputsFault) {
  Document doc = document_of(huge_span_clip());
  auto r = retime_with(doc, [](RetimeOptions& o) { o.fps = 30; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(r.error().message,
            "`fps` 30 over 3e38 s would write 9e39 keys per track; at most 4194304 (kMaxKeysPerTrack)");
  EXPECT_EQ(r.error().pointer, "/animations/0");
}

TEST(RetimeLimits, AScaleThatMakesTheGridAbsurdIsTheOptionsFault) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = retime_with(doc, [](RetimeOptions& o) {
    o.scale = 1e7;
    o.fps = 30;
  });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("`fps` 30 over 1e7 s would write 3e8 keys per track"), std::string::npos)
      << r.error().message;
}

TEST(RetimeLimits, AScalePastFloatRangeIsRefusedBeforeScaling) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = retime_with(doc, [](RetimeOptions& o) { o.scale = 1e39; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message,
            "`scale` 1e39 takes the last key (at 1 s) to 1e39 s, which is beyond the range of glTF key times "
            "(float32, at most 3.4e38 s)");
}

TEST(RetimeLimits, TheTotalOverEveryTrackIsBounded) {
  // Fox: 3 animations; at 1e6 keys per second its first (3.4 s, 21 tracks) passes the limit per
  // track but not the limit in all.
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  auto r = retime_with(doc, [](RetimeOptions& o) { o.fps = 1e6; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("in all; at most 67108864 (kMaxTotalKeys)"), std::string::npos) << r.error().message;
}

TEST(RetimeLimits, AHugeDurationIsRefused) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = retime_with(doc, [](RetimeOptions& o) { o.duration_s = 1e300; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("beyond float range"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace anim::test
