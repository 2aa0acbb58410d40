// Document-level offset: whole-animation and per-joint shifts, shared samplers, rejections.
#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "libanim/ops/offset.h"
#include "support/assets.h"
#include "support/fixtures.h"

namespace anim::test {
namespace {

Document parse_text(const std::string& text) {
  auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                            [](const std::string&) -> Result<Bytes> { return make_error(ErrorCode::kIo, "none"); });
  EXPECT_TRUE(doc.has_value());
  return std::move(*doc);
}

// The track a channel of (node, path) uses in animation 0.
const Track& track_of(const Clip& clip, int node, TrackPath path) {
  for (const Channel& c : clip.channels)
    if (c.node == node && c.path == path) return clip.tracks[c.track];
  ADD_FAILURE() << "no channel for node " << node;
  return clip.tracks.front();
}

TEST(Offset, ByShiftsEveryTrackAndBackIsIdentity) {
  const Document original = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  Document doc = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  OffsetOptions o;
  o.by_s = 0.75;
  ASSERT_TRUE(offset(doc, o).has_value());
  auto shifted = read_clip(doc, 0);
  auto before = read_clip(original, 0);
  ASSERT_TRUE(shifted && before);
  EXPECT_NEAR(shifted->start_s(), before->start_s() + 0.75, 1e-6);
  o.by_s = -0.75;
  ASSERT_TRUE(offset(doc, o).has_value());
  auto back = read_clip(doc, 0);
  ASSERT_TRUE(back.has_value());
  for (std::size_t t = 0; t < before->tracks.size(); ++t) {
    ASSERT_EQ(before->tracks[t].times.size(), back->tracks[t].times.size());
    for (std::size_t k = 0; k < before->tracks[t].times.size(); ++k)
      EXPECT_NEAR(before->tracks[t].times[k], back->tracks[t].times[k], 1e-6);
    EXPECT_EQ(before->tracks[t].values, back->tracks[t].values);
  }
}

TEST(Offset, JointGlobShiftsOnlyThoseJointsTracks) {
  const Document original = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  OffsetOptions o;
  o.animation = "Walk";
  o.joints = {{"b_Tail*", 0.2}};
  ASSERT_TRUE(offset(doc, o).has_value());
  auto before = read_clip(original, 1);
  auto after = read_clip(doc, 1);
  ASSERT_TRUE(before && after);
  int shifted = 0;
  for (std::size_t c = 0; c < before->channels.size(); ++c) {
    const Channel& ch = before->channels[c];
    const Track& a = before->tracks[ch.track];
    const Track& b = track_of(*after, ch.node, ch.path);
    const bool tail = node_name(doc, ch.node).rfind("b_Tail", 0) == 0;
    shifted += tail;
    for (std::size_t k = 0; k < a.times.size(); ++k) EXPECT_NEAR(b.times[k], a.times[k] + (tail ? 0.2f : 0.0f), 1e-6);
  }
  EXPECT_GT(shifted, 0);
  // Survey is not selected, so it is untouched.
  auto survey_before = read_clip(original, 0);
  auto survey_after = read_clip(doc, 0);
  EXPECT_EQ(survey_before->tracks[0].times, survey_after->tracks[0].times);
}

TEST(Offset, SharedSamplerIsSplitWhenItsJointsGetDifferentOffsets) {
  auto j = fixture_json();
  // Both channels use sampler 0 (a rotation), on different nodes.
  j["animations"][0]["channels"][1] = {{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}};
  j["animations"][0]["samplers"].erase(1);
  Document doc = parse_text(j.dump());
  OffsetOptions o;
  o.joints = {{"Arm", 0.5}};
  ASSERT_TRUE(offset(doc, o).has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  ASSERT_EQ(clip->tracks.size(), 2u);
  EXPECT_NEAR(track_of(*clip, 1, TrackPath::kRotation).start_s(), 0.5, 1e-6);
  EXPECT_NEAR(track_of(*clip, 0, TrackPath::kRotation).start_s(), 0.0, 1e-6);
}

TEST(Offset, FirstMatchingPatternWins) {
  Document doc = parse_text(fixture_text());
  OffsetOptions o;
  o.joints = {{"Arm", 0.5}, {"*", 0.25}};
  ASSERT_TRUE(offset(doc, o).has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  EXPECT_NEAR(track_of(*clip, 1, TrackPath::kRotation).start_s(), 0.5, 1e-6);
  EXPECT_NEAR(track_of(*clip, 0, TrackPath::kTranslation).start_s(), 0.25, 1e-6);
}

TEST(Offset, KeepsSamplerAndAnimationExtras) {
  Document doc = parse_text(fixture_text());
  OffsetOptions o;
  o.by_s = 1;
  ASSERT_TRUE(offset(doc, o).has_value());
  EXPECT_EQ(doc.json["animations"][0]["extras"]["note"], "kept");
  EXPECT_EQ(doc.json["animations"][0]["name"], "Turn");
}

TEST(Offset, RejectsNegativeKeyTimes) {
  Document doc = parse_text(fixture_text());
  OffsetOptions o;
  o.by_s = -0.1;
  auto r = offset(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("negative"), std::string::npos);
  EXPECT_EQ(r.error().pointer.rfind("/animations/0/", 0), 0u) << r.error().pointer;
}

TEST(Offset, ANodeIndexNamesAnUnnamedJoint) {
  Document doc = parse_text(fixture_text());
  for (auto& node : doc.json["nodes"]) node.erase("name");
  OffsetOptions o;
  o.joints = {{"1", 0.25}};
  ASSERT_TRUE(offset(doc, o).has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  EXPECT_FLOAT_EQ(track_of(*clip, 1, TrackPath::kRotation).start_s(), 0.25f);
  EXPECT_FLOAT_EQ(track_of(*clip, 0, TrackPath::kTranslation).start_s(), 0.0f);
  o.joints = {{"2", 0.25}};
  auto r = offset(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().message, "`joints`: no joint matches '2' (and 2 is not a node index: 2 nodes)");
}

// Key times are float32: a shift past float range, or one so large that neighbouring keys round to
// the same float, is refused instead of converted (undefined) or written as invalid glTF.
TEST(Offset, RejectsShiftsFloatTimesCannotHold) {
  for (const auto& [by_s, words] :
       {std::pair{1e39, "beyond the range of glTF key times"}, std::pair{1e30, "merges keys 0 and 1"}}) {
    Document doc = parse_text(fixture_text());
    const std::string before = doc.json.dump();
    OffsetOptions o;
    o.by_s = by_s;
    auto r = offset(doc, o);
    ASSERT_FALSE(r.has_value()) << by_s;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().pointer.rfind("/animations/0/", 0), 0u) << r.error().pointer;
    EXPECT_EQ(doc.json.dump(), before);
    o.by_s = 0;
    o.joints = {{"Arm", by_s}};
    r = offset(doc, o);
    ASSERT_FALSE(r.has_value()) << by_s;
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  }
}

TEST(Offset, RejectsPatternMatchingNoJoint) {
  Document doc = parse_text(fixture_text());
  OffsetOptions o;
  o.joints = {{"Leg_*", 0.1}};
  auto r = offset(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("Leg_*"), std::string::npos);
}

TEST(Offset, RejectsNonFiniteShift) {
  Document doc = parse_text(fixture_text());
  OffsetOptions o;
  o.by_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(offset(doc, o).has_value());
}

TEST(Offset, WarnsWhenMatchedJointsHaveNoTrack) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  OffsetOptions o;
  o.joints = {{"fox", 0.1}};  // the mesh node: matched, but never animated
  auto r = offset(doc, o);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->warnings.size(), 3u);
}

}  // namespace
}  // namespace anim::test
