// Document-level concat: on every shared asset with animations, the result plays each part in its
// span (holding earlier values and the rest pose as documented); files matched by joint names; errors.
#include "libanim/ops/concat.h"

#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/sample/pose.h"
#include "support/assets.h"
#include "support/hostile_clips.h"
#include "support/near.h"
#include "support/pose.h"

namespace anim::test {
namespace {

constexpr float kPoseTolerance = 1e-4f;  // shifted key times round to float

Pose pose_at(const Document& doc, const std::vector<std::pair<const Clip*, double>>& steps) {
  auto tree = read_node_tree(doc);
  EXPECT_TRUE(tree.has_value());
  Pose pose = rest_pose(*tree);
  for (const auto& [clip, t] : steps) apply_clip(*clip, static_cast<float>(t), pose);
  return pose;
}

std::vector<std::filesystem::path> animated_assets() {
  std::vector<std::filesystem::path> out;
  for (const auto& path : all_shared_assets()) {
    const Document doc = load_asset(path);
    if (count_of(doc.json, "animations") > 0) out.push_back(path);
  }
  return out;
}

Clip clip_of(const Document& doc, int index) {
  auto clip = read_clip(doc, index);
  EXPECT_TRUE(clip.has_value());
  return clip ? *clip : Clip{};
}

TEST(Concat, EveryAnimatedAssetPlaysEachPartInItsSpan) {
  for (const auto& path : animated_assets()) {
    SCOPED_TRACE(path.string());
    Document doc = load_asset(path);
    const int n = static_cast<int>(count_of(doc.json, "animations"));
    std::vector<int> order{0};
    for (int i = 1; i < n; ++i) order.push_back(i);
    if (n == 1) order.push_back(0);  // an animation after itself
    std::vector<Clip> parts;
    for (int i : order) parts.push_back(clip_of(doc, i));
    ConcatOptions options;
    options.animation = "0";
    for (std::size_t i = 1; i < order.size(); ++i) options.then.push_back({std::to_string(order[i]), nullptr, ""});
    options.name = "joined";
    const double gap = path.string().find("Box") != std::string::npos ? 0.25 : 0.0;
    options.gap_s = gap;
    auto report = concat(doc, options);
    ASSERT_TRUE(report.has_value()) << report.error().message;
    EXPECT_EQ(report->animation, n);
    const Clip joined = clip_of(doc, n);
    double expected = 0.0;
    for (const Clip& c : parts) expected += c.duration_s();
    expected += gap * (parts.size() - 1);
    EXPECT_NEAR(joined.duration_s(), expected, 1e-5);
    // Part i at its own time t: the parts before it played to their ends, then part i at t.
    double offset = joined.start_s();
    std::vector<std::pair<const Clip*, double>> before;
    for (const Clip& part : parts) {
      for (int s = 0; s < 23; ++s) {
        const double local = part.start_s() + (s + 0.5) / 23.0 * part.duration_s();
        auto steps = before;
        steps.push_back({&part, local});
        ASSERT_TRUE(same_pose(pose_at(doc, {{&joined, offset + (local - part.start_s())}}), pose_at(doc, steps),
                              kPoseTolerance))
            << "part '" << part.name << "' at " << local;
      }
      before.push_back({&part, part.end_s()});
      offset += part.duration_s() + gap;
    }
    // The inputs are untouched.
    for (std::size_t i = 0; i < order.size(); ++i)
      EXPECT_EQ(clip_of(doc, order[i]).tracks.size(), parts[i].tracks.size());
  }
}

TEST(Concat, FoxWalkThenRunReplacesWalkAndIsAnAction) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Clip walk = clip_of(doc, 1), run = clip_of(doc, 2);
  ConcatOptions options;
  options.animation = "Walk";
  options.then = {{"Run", nullptr, ""}};
  auto report = concat(doc, options);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->animation, 1);
  EXPECT_EQ(count_of(doc.json, "animations"), 3u);
  EXPECT_NEAR(report->duration_s, walk.duration_s() + run.duration_s(), 1e-5);
  const Clip joined = clip_of(doc, 1);
  EXPECT_EQ(joined.name, "Walk");
  for (double t = 0.01; t < walk.duration_s(); t += 0.05)
    EXPECT_TRUE(same_pose(pose_at(doc, {{&joined, t}}), pose_at(doc, {{&walk, t}}), kPoseTolerance)) << t;
  for (double t = 0.0; t < run.duration_s(); t += 0.05)
    EXPECT_TRUE(same_pose(pose_at(doc, {{&joined, walk.duration_s() + t}}), pose_at(doc, {{&run, t}}), kPoseTolerance))
        << t;
  auto play = read_play_info(doc, 1);
  ASSERT_TRUE(play.has_value() && play->has_value());
  EXPECT_EQ((*play)->mode, PlayMode::kAction);
  EXPECT_EQ((*play)->weight, kDefaultActionWeight) << "a generated action outweighs cycles (paper 4.4)";
}

TEST(Concat, ModeAndWeightAreStored) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  ConcatOptions options;
  options.animation = "Walk";
  options.then = {{"Walk", nullptr, ""}};
  options.name = "TwoWalks";
  options.play = PlayInfo{PlayMode::kCycle, 0.5};
  auto report = concat(doc, options);
  ASSERT_TRUE(report.has_value());
  auto play = read_play_info(doc, report->animation);
  ASSERT_TRUE(play.has_value() && play->has_value());
  EXPECT_EQ((*play)->mode, PlayMode::kCycle);
  EXPECT_EQ((*play)->weight, 0.5);
}

TEST(Concat, ThenFileMatchesJointsByName) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Document other = load_asset(asset("Fox/glTF/Fox.gltf"));
  const Clip walk = clip_of(doc, 1), run = clip_of(other, 2);
  ConcatOptions options;
  options.animation = "Walk";
  options.then = {{"Run", &other, "'Fox.gltf'"}};
  options.name = "WalkRun";
  auto report = concat(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  const Clip joined = clip_of(doc, report->animation);
  for (double t = 0.0; t < run.duration_s(); t += 0.05)
    EXPECT_TRUE(same_pose(pose_at(doc, {{&joined, walk.duration_s() + t}}), pose_at(doc, {{&run, t}}), kPoseTolerance));
}

TEST(Concat, SkeletonMismatchBetweenFilesIsBadInput) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Document other = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  ConcatOptions options;
  options.animation = "Walk";
  options.then = {{"", &other, "'CesiumMan.glb'"}};
  auto report = concat(doc, options);
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kBadInput);
  EXPECT_EQ(report.error().pointer, "/nodes");
  EXPECT_NE(report.error().message.find("'CesiumMan.glb'"), std::string::npos);
  EXPECT_NE(report.error().message.find("skeleton mismatch"), std::string::npos);
}

TEST(Concat, InterleaveMergesKeysAndTheLaterWins) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Clip walk = clip_of(doc, 1), run = clip_of(doc, 2);
  for (const Prefer prefer : {Prefer::kLater, Prefer::kFirst}) {
    Document d = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
    ConcatOptions options;
    options.animation = "Walk";
    options.then = {{"Run", nullptr, ""}};
    options.mode = ConcatMode::kInterleave;
    options.prefer = prefer;
    options.name = "Mixed";
    auto report = concat(d, options);
    ASSERT_TRUE(report.has_value());
    const Clip mixed = clip_of(d, report->animation);
    EXPECT_NEAR(mixed.end_s(), std::max(walk.end_s(), run.end_s()), 1e-6);
    // Both have a key at 0: whose pose it is depends on prefer.
    const Clip& winner = prefer == Prefer::kLater ? run : walk;
    EXPECT_TRUE(same_pose(pose_at(d, {{&mixed, 0.0}}), pose_at(d, {{&winner, 0.0}}), 1e-6f));
    std::size_t keys = 0, walk_keys = 0;
    for (const Track& t : mixed.tracks) keys += t.key_count();
    for (const Track& t : walk.tracks) walk_keys += t.key_count();
    EXPECT_GT(keys, walk_keys);
  }
}

TEST(Concat, RejectsBadOptions) {
  struct Case {
    ConcatOptions options;
    ErrorCode code;
    const char* mentions;
  };
  std::vector<Case> cases;
  ConcatOptions base;
  base.animation = "Walk";
  base.then = {{"Run", nullptr, ""}};
  ConcatOptions o = base;
  o.then.clear();
  cases.push_back({o, ErrorCode::kUsage, "nothing to concatenate: give `then` B"});
  o = base;
  o.gap_s = -1;
  cases.push_back({o, ErrorCode::kUsage, "`gap_s` must be a finite number of seconds >= 0"});
  o = base;
  o.gap_s = std::numeric_limits<double>::infinity();
  cases.push_back({o, ErrorCode::kUsage, "`gap_s` must be a finite number of seconds >= 0"});
  o = base;
  o.gap_s = 1;
  o.mode = ConcatMode::kInterleave;
  cases.push_back({o, ErrorCode::kUsage, "`gap_s` applies to appending in time, not to `interleave`"});
  o = base;
  o.animation = "Nope";
  cases.push_back({o, ErrorCode::kUsage, "Nope"});
  o = base;
  o.then = {{"Sprint", nullptr, ""}};
  cases.push_back({o, ErrorCode::kUsage, "Sprint"});
  o = base;
  o.animation = "";
  cases.push_back({o, ErrorCode::kUsage, "`animation`"});
  o = base;
  o.gap_s = 1e39;
  cases.push_back({o, ErrorCode::kUsage, "gap"});
  {
    Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
    ASSERT_TRUE(concat(doc, base).has_value()) << "the baseline succeeds";
  }
  for (const Case& c : cases) {
    Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
    const std::string before = doc.json.dump();
    auto r = concat(doc, c.options);
    ASSERT_FALSE(r.has_value()) << c.mentions;
    EXPECT_EQ(r.error().code, c.code) << c.mentions;
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json.dump(), before) << "a failed concat changed the document";
  }
}

// ---- some joints' tracks (ConcatOptions::joints, the paper's section 5.2) -----------------------

bool is_tail(const Document& doc, int node) { return node_name(doc, node).rfind("b_Tail", 0) == 0; }

TEST(ConcatJoints, OnlyTheJointsTracksAreJoinedTheOthersStayAs) {
  for (const bool in_place : {true, false}) {
    SCOPED_TRACE(in_place ? "replace Walk" : "new animation");
    Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
    const Clip walk = clip_of(doc, 1), run = clip_of(doc, 2);
    ConcatOptions options;
    options.animation = "Walk";
    options.then = {{"Run", nullptr, ""}};
    options.joints = {"b_Tail*"};
    if (!in_place) options.name = "TailRun";
    auto report = concat(doc, options);
    ASSERT_TRUE(report.has_value()) << report.error().message;
    EXPECT_EQ(report->animation, in_place ? 1 : 3);
    const Clip joined = clip_of(doc, report->animation);
    ASSERT_EQ(joined.channels.size(), walk.channels.size()) << "A's channels, in A's order";
    int tails = 0;
    for (std::size_t c = 0; c < walk.channels.size(); ++c) {
      const Channel& a = walk.channels[c];
      const Channel& j = joined.channels[c];
      ASSERT_EQ(a.node, j.node);
      ASSERT_EQ(a.path, j.path);
      const Track& ta = walk.tracks[a.track];
      const Track& tj = joined.tracks[j.track];
      if (!is_tail(doc, a.node)) {
        EXPECT_EQ(ta.times, tj.times) << node_name(doc, a.node);
        EXPECT_EQ(ta.values, tj.values) << node_name(doc, a.node);
        continue;
      }
      ++tails;
      EXPECT_NEAR(tj.end_s(), walk.duration_s() + run.duration_s(), 1e-5);
      EXPECT_GT(tj.key_count(), ta.key_count());
    }
    EXPECT_EQ(tails, 3);
    // On a tail joint: Walk's motion, then Run's; elsewhere Walk's, which has ended by then.
    const Clip tail_of_run = select_channels(run, *match_joints(doc, {"b_Tail*"}, "joints"));
    for (double t = 0.0; t < run.duration_s(); t += 0.1) {
      const Pose got = pose_at(doc, {{&joined, walk.duration_s() + t}});
      const Pose want = pose_at(doc, {{&walk, walk.duration_s()}, {&tail_of_run, t}});
      EXPECT_TRUE(same_pose(got, want, kPoseTolerance)) << t;
    }
    if (!in_place) {
      EXPECT_EQ(doc.json["animations"][1], load_asset(asset("Fox/glTF-Binary/Fox.glb")).json["animations"][1]);
    }
  }
}

TEST(ConcatJoints, EveryJointIsTheSameAsNoJoints) {
  Document all = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  Document some = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  ConcatOptions options;
  options.animation = "Walk";
  options.then = {{"Run", nullptr, ""}};
  options.gap_s = 0.5;
  ASSERT_TRUE(concat(all, options).has_value());
  options.joints = {"*"};
  ASSERT_TRUE(concat(some, options).has_value());
  EXPECT_EQ(all.json.dump(), some.json.dump());
}

// Fox's Walk then Run on `good` (which succeeds), then the same on `bad` (the result).
Result<ConcatReport> walk_then_run_on(const std::vector<std::string>& good, const std::vector<std::string>& bad) {
  ConcatOptions options;
  options.animation = "Walk";
  options.then = {{"Run", nullptr, ""}};
  options.joints = good;
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  EXPECT_TRUE(concat(doc, options).has_value()) << "the baseline succeeds";
  options.joints = bad;
  doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const std::string before = doc.json.dump();
  auto r = concat(doc, options);
  EXPECT_EQ(doc.json.dump(), before) << "a failed concat changed the document";
  return r;
}

TEST(ConcatJoints, RejectsAGlobThatMatchesNoNodeNamingIt) {
  auto r = walk_then_run_on({"b_Tail*"}, {"b_Tail*", "b_Wing*"});
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "`joints`: no joint matches 'b_Wing*' (and b_Wing* is not a node index: 26 nodes)");
}

TEST(ConcatJoints, RejectsJointsThatNoPartMoves) {
  auto r = walk_then_run_on({"b_Tail01_012"}, {"fox"});  // the mesh node: no animation moves it
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "no part has a track on the nodes that `joints` matches");
}

}  // namespace
}  // namespace anim::test

// ---- stated work limits (libanim/core/limits.h) -------------------------------------------------

namespace anim::test {
namespace {

ConcatOptions turn_then_turn(std::size_t parts, double gap_s) {
  ConcatOptions options;
  options.animation = "Turn";
  for (std::size_t p = 1; p < parts; ++p) options.then.push_back({"Turn", nullptr, ""});
  options.gap_s = gap_s;
  return options;
}

TEST(ConcatLimits, KeyTimesThatOverflowFloatBecauseOfTheInputAreUnsupported) {
  Document doc = document_of(huge_span_clip());
  auto r = concat(doc, turn_then_turn(2, 0));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(r.error().pointer, "/animations/0");
  EXPECT_EQ(r.error().message,
            "the end of part 2 ('Turn') at 6e38 s is beyond the range of glTF key times (float32, at most 3.4e38 s)");
}

TEST(ConcatLimits, AGapBeyondFloatTimesIsTheOptionsFault) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = concat(doc, turn_then_turn(2, 1e39));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("at 1e39 s (with `gap_s` 1e39 s) is beyond the range of glTF key times"),
            std::string::npos)
      << r.error().message;
}

TEST(ConcatLimits, AGapThatMergesKeysInFloatIsRefused) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = concat(doc, turn_then_turn(2, 3e38));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(r.error().message.find("float32 key times cannot keep its keys 0 s and 0.5 s apart"), std::string::npos)
      << r.error().message;
}

TEST(ConcatLimits, RepeatedPartsAreBoundedByTheKeysPerTrack) {
  // 600 000 keys, 8 times: 4.8 million keys on one track.
  Document doc = document_of(many_key_clip(600000));
  auto r = concat(doc, turn_then_turn(8, 0));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message,
            "joining 8 parts on 1 track would write 4800016 keys per track; at most 4194304 (kMaxKeysPerTrack)");
}

}  // namespace
}  // namespace anim::test
