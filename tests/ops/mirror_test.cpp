// Document-level mirror: time mirroring and closing on every shared asset with animations (the
// cycle properties), --joints, left/right mirroring (reflected world positions, twice is identity),
// play info and errors.
#include "libanim/ops/mirror.h"

#include <gtest/gtest.h>

#include <tuple>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "libanim/sample/pose.h"
#include "support/assets.h"
#include "support/fixtures.h"
#include "support/hostile_clips.h"
#include "support/near.h"
#include "support/pose.h"

namespace anim::test {
namespace {

constexpr float kPoseTolerance = 1e-4f;  // reflected key times round to float

Document parse_text(const std::string& text) {
  auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                            [](const std::string&) -> Result<Bytes> { return make_error(ErrorCode::kIo, "none"); });
  EXPECT_TRUE(doc.has_value());
  return std::move(*doc);
}

Document walker() { return load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf"); }

Clip clip_of(const Document& doc, int index) {
  auto clip = read_clip(doc, index);
  EXPECT_TRUE(clip.has_value());
  return clip ? *clip : Clip{};
}

Pose pose_at(const Document& doc, const Clip& clip, double t) {
  auto tree = read_node_tree(doc);
  EXPECT_TRUE(tree.has_value());
  Pose pose = rest_pose(*tree);
  apply_clip(clip, static_cast<float>(t), pose);
  return pose;
}

// Times inside the clip that stay clear of every key time and its reflection (STEP changes there).
std::vector<double> probe_times(const Clip& clip, int count) {
  std::vector<double> out;
  const double end = clip.end_s();
  for (int s = 0; s < count; ++s) {
    const double t = clip.start_s() + (s + 0.37) / count * clip.duration_s();
    bool near = false;
    for (const Track& track : clip.tracks)
      for (float k : track.times) near = near || std::fabs(t - k) < 1e-3 || std::fabs(2 * end - t - k) < 1e-3;
    if (!near) out.push_back(t);
  }
  return out;
}

std::vector<std::filesystem::path> animated_assets() {
  std::vector<std::filesystem::path> out;
  for (const auto& path : all_shared_assets())
    if (count_of(load_asset(path).json, "animations") > 0) out.push_back(path);
  out.push_back(ANIM_SOURCE_DIR "/samples/walker.gltf");
  return out;
}

TEST(MirrorTime, EveryAnimationPlaysForwardThenBack) {
  for (const auto& path : animated_assets()) {
    const Document original = load_asset(path);
    for (std::size_t a = 0; a < count_of(original.json, "animations"); ++a) {
      SCOPED_TRACE(path.string() + " animation " + std::to_string(a));
      const Clip before = clip_of(original, static_cast<int>(a));
      if (!(before.duration_s() > 0)) continue;
      Document doc = load_asset(path);
      MirrorOptions options;
      options.animation = std::to_string(a);
      auto report = mirror(doc, options);
      ASSERT_TRUE(report.has_value()) << report.error().message;
      const Clip after = clip_of(doc, static_cast<int>(a));
      const double d = before.end_s();
      EXPECT_NEAR(after.duration_s(), 2 * before.duration_s(), 1e-5);
      for (const double t : probe_times(before, 17)) {
        EXPECT_TRUE(same_pose(pose_at(doc, after, 2 * d - t), pose_at(doc, after, t), kPoseTolerance)) << t;
        EXPECT_TRUE(same_pose(pose_at(doc, after, t), pose_at(original, before, t), kPoseTolerance)) << t;
      }
      // Twice: the first half is still the original.
      MirrorOptions again = options;
      ASSERT_TRUE(mirror(doc, again).has_value());
      const Clip twice = clip_of(doc, static_cast<int>(a));
      for (const double t : probe_times(before, 17))
        EXPECT_TRUE(same_pose(pose_at(doc, twice, t), pose_at(original, before, t), kPoseTolerance)) << t;
      auto play = read_play_info(doc, static_cast<int>(a));
      ASSERT_TRUE(play.has_value() && play->has_value());
      EXPECT_EQ((*play)->mode, PlayMode::kCycle);
    }
  }
}

TEST(MirrorClose, EveryAnimationEndsInItsStartPose) {
  for (const auto& path : animated_assets()) {
    const Document original = load_asset(path);
    for (std::size_t a = 0; a < count_of(original.json, "animations"); ++a) {
      SCOPED_TRACE(path.string() + " animation " + std::to_string(a));
      const Clip before = clip_of(original, static_cast<int>(a));
      Document doc = load_asset(path);
      MirrorOptions options;
      options.animation = std::to_string(a);
      options.mode = MirrorMode::kClose;
      options.close_s = 0.3;
      options.name = "closed";
      auto report = mirror(doc, options);
      ASSERT_TRUE(report.has_value()) << report.error().message;
      const Clip closed = clip_of(doc, report->animation);
      EXPECT_NEAR(closed.end_s(), before.end_s() + 0.3, 1e-5);
      EXPECT_TRUE(same_pose(pose_at(doc, closed, closed.end_s()), pose_at(doc, closed, closed.start_s()), 1e-6f));
      for (const double t : probe_times(before, 11))
        EXPECT_TRUE(same_pose(pose_at(doc, closed, t), pose_at(original, before, t), 1e-6f)) << t;
    }
  }
}

TEST(MirrorTime, RefusesKeyTimesThatWouldLeaveFloatRange) {
  Document doc = document_of(huge_span_clip());  // keys up to 3e38 s: mirrored, they would reach 6e38
  MirrorOptions options;
  options.animation = "0";
  auto report = mirror(doc, options);
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(report.error().pointer, "/animations/0");
  EXPECT_NE(report.error().message.find("the mirrored end"), std::string::npos) << report.error().message;
  EXPECT_NE(report.error().message.find("beyond the range of glTF key times"), std::string::npos);
}

TEST(MirrorClose, RefusesAClosingGapPastFloatRange) {
  Document doc = walker();
  MirrorOptions options;
  options.animation = "0";
  options.mode = MirrorMode::kClose;
  options.close_s = 1e39;
  auto report = mirror(doc, options);
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kUsage);
  EXPECT_NE(report.error().message.find("`close_s` 1e+39 s after the end is beyond the range"), std::string::npos)
      << report.error().message;
}

TEST(MirrorTime, JointsLimitTheEditedTracks) {
  const Document original = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  MirrorOptions options;
  options.animation = "Walk";
  options.joints = {"b_Tail*"};
  auto report = mirror(doc, options);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->tracks, 3);
  const Clip before = clip_of(original, 1), after = clip_of(doc, 1);
  for (std::size_t c = 0; c < after.channels.size(); ++c) {
    const bool tail = node_name(doc, after.channels[c].node).rfind("b_Tail", 0) == 0;
    const Track& a = before.tracks[before.channels[c].track];
    const Track& b = after.tracks[after.channels[c].track];
    EXPECT_EQ(b.key_count(), tail ? 2 * a.key_count() - 1 : a.key_count());
  }
}

TEST(MirrorTime, ASharedSamplerIsSplit) {
  auto j = fixture_json();
  j["animations"][0]["channels"][1] = {{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}};
  j["animations"][0]["samplers"].erase(1);
  Document doc = parse_text(j.dump());
  MirrorOptions options;
  options.joints = {"Arm"};
  ASSERT_TRUE(mirror(doc, options).has_value());
  const Clip after = clip_of(doc, 0);
  ASSERT_EQ(after.tracks.size(), 2u);
  EXPECT_EQ(after.tracks[after.channels[0].track].key_count(), 5u);  // Arm: mirrored
  EXPECT_EQ(after.tracks[after.channels[1].track].key_count(), 3u);  // Root: as it was
}

TEST(MirrorLeftRight, WorldPositionsAreReflected) {
  // The walker (identity rest rotations) and the Fox (Blender bone rolls: rest rotations everywhere).
  const std::vector<std::pair<std::string, const char*>> cases = {
      {ANIM_SOURCE_DIR "/samples/walker.gltf", "Walk"},
      {ANIM_SOURCE_DIR "/samples/walker.gltf", "Wave"},
      {asset("Fox/glTF-Binary/Fox.glb").string(), "Walk"},
      {asset("Fox/glTF-Binary/Fox.glb").string(), "Survey"}};
  for (const auto& [file, name] : cases) {
    SCOPED_TRACE(file + " " + name);
    // The Fox (about 130 units long) is modelled symmetric only to within about 0.03 units (its left
    // and right forearms, hands and feet differ that much at rest); the walker is exactly symmetric.
    const float tolerance = file.find("Fox") != std::string::npos ? 0.05f : kPoseTolerance;
    const Document original = load_asset(file);
    Document doc = load_asset(file);
    MirrorOptions options;
    options.animation = name;
    options.mode = MirrorMode::kLeftRight;
    options.name = std::string(name) + "Mirrored";
    auto report = mirror(doc, options);
    ASSERT_TRUE(report.has_value()) << report.error().message;
    if (file.find("Fox") != std::string::npos) {
      // Its largest asymmetry, at the hands, is stated.
      ASSERT_EQ(report->warnings.size(), 1u);
      EXPECT_NE(report->warnings[0].message.find("the largest asymmetry is 0.02"), std::string::npos)
          << report->warnings[0].message;
      EXPECT_NE(report->warnings[0].message.find("Hand"), std::string::npos) << report->warnings[0].message;
      EXPECT_NE(report->warnings[0].message.find("approximate"), std::string::npos) << report->warnings[0].message;
    } else {
      EXPECT_TRUE(report->warnings.empty());
    }
    const int source = *find_animation(original, name);
    const Clip before = clip_of(original, source), after = clip_of(doc, report->animation);
    auto tree = read_node_tree(original);
    std::vector<std::string> names;
    for (std::size_t n = 0; n < tree->parents.size(); ++n) names.push_back(node_name(original, static_cast<int>(n)));
    const auto pair = pair_by_name(names, default_pair_rules());
    const auto hand_l = std::find(names.begin(), names.end(), "Hand_L") - names.begin();
    if (file.find("walker") != std::string::npos) {
      EXPECT_EQ(names[pair[hand_l]], "Hand_R");
    }
    for (double t = 0.013; t < before.duration_s(); t += 0.071) {
      std::vector<glm::mat4> w0, w1;
      local_to_world(tree->parents, pose_at(original, before, t).local, w0);
      local_to_world(tree->parents, pose_at(doc, after, t).local, w1);
      for (std::size_t n = 0; n < w0.size(); ++n) {
        const glm::vec3 p = glm::vec3(w0[pair[n]][3]);
        EXPECT_TRUE(vec_near(glm::vec3(w1[n][3]), glm::vec3(-p.x, p.y, p.z), tolerance)) << names[n] << " at " << t;
      }
    }
  }
}

// Mirrors animation 0 of `file` into a new animation and checks with libanim's FK that every node of
// the mirrored pose sits where its expected partner sat in the original pose, reflected across x.
void expect_reflected_by_fk(const std::string& file, const std::vector<std::pair<int, int>>& expected_pairs,
                            std::vector<std::string>* warnings) {
  const Document original = load_asset(file);
  Document doc = load_asset(file);
  MirrorOptions options;
  options.animation = "0";
  options.mode = MirrorMode::kLeftRight;
  options.name = "Mirrored";
  auto report = mirror(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  if (warnings)
    for (const Warning& w : report->warnings) warnings->push_back(w.message);
  auto tree = read_node_tree(original);
  ASSERT_TRUE(tree.has_value());
  std::vector<int> partner(tree->parents.size());
  for (std::size_t n = 0; n < partner.size(); ++n) partner[n] = static_cast<int>(n);
  for (const auto& [a, b] : expected_pairs) {
    partner[a] = b;
    partner[b] = a;
  }
  const Clip before = clip_of(original, 0), after = clip_of(doc, report->animation);
  for (double t = before.start_s() + 0.013; t < before.end_s(); t += 0.097) {
    std::vector<glm::mat4> w0, w1;
    local_to_world(tree->parents, pose_at(original, before, t).local, w0);
    local_to_world(tree->parents, pose_at(doc, after, t).local, w1);
    for (std::size_t n = 0; n < w0.size(); ++n) {
      const glm::vec3 p = glm::vec3(w0[partner[n]][3]);
      EXPECT_TRUE(vec_near(glm::vec3(w1[n][3]), glm::vec3(-p.x, p.y, p.z), 1e-4f))
          << node_name(original, static_cast<int>(n)) << " at " << t;
    }
  }
}

TEST(MirrorLeftRight, CesiumMansArmsPairByStructureAndTheHandsLandMirrored) {
  // CesiumMan's arm names do not follow its hierarchy: Skeleton_arm_joint_R__2_ (15, the right
  // upper arm) is named like Skeleton_arm_joint_L__2_ (19, the left hand). Its scene is Z-up (a
  // matrix on the root), so the plane x is a world plane across the figure.
  const std::string file = asset("CesiumMan/glTF-Binary/CesiumMan.glb").string();
  const Document original = load_asset(file);
  std::vector<std::string> names;
  for (std::size_t n = 0; n < count_of(original.json, "nodes"); ++n)
    names.push_back(node_name(original, static_cast<int>(n)));
  ASSERT_EQ(pair_by_name(names, default_pair_rules())[15], 19) << "the names cross-pair upper arm and hand";
  std::vector<std::string> warnings;
  expect_reflected_by_fk(file, {{4, 8}, {5, 9}, {6, 10}, {7, 11}, {14, 17}, {15, 18}, {16, 19}}, &warnings);
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_NE(
      all.find("the names pair 'Skeleton_arm_joint_R__2_' with 'Skeleton_arm_joint_L__2_', but the skeleton pairs "
               "'Skeleton_arm_joint_R__2_' with 'Skeleton_arm_joint_L__3_'"),
      std::string::npos)
      << all;
  EXPECT_EQ(all.find("approximate"), std::string::npos) << "its rest pose is symmetric about x = 0.005: " << all;
}

TEST(MirrorLeftRight, RiggedFiguresNamesAndStructureAgree) {
  std::vector<std::string> warnings;
  expect_reflected_by_fk(asset("RiggedFigure/glTF-Binary/RiggedFigure.glb").string(),
                         {{3, 7}, {4, 8}, {5, 9}, {6, 10}, {13, 16}, {14, 17}, {15, 18}}, &warnings);
  for (const auto& w : warnings) EXPECT_EQ(w.find("the names pair"), std::string::npos) << w;
}

TEST(MirrorLeftRight, PlainPairOptionsNameNodesByNameOrIndex) {
  // --pair A=B without '*' pairs two nodes outright, overriding the structure (a warning says the
  // parents are not partners); an unnamed node is named by its index.
  Document doc = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  MirrorOptions options;
  options.animation = "0";
  options.mode = MirrorMode::kLeftRight;
  options.pairs = {{"Skeleton_arm_joint_R__2_", "19"}, {"16", "Skeleton_arm_joint_L__3_"}};
  auto report = mirror(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  std::string all;
  for (const auto& w : report->warnings) all += w.message + "\n";
  EXPECT_NE(all.find("are partners but their parents are not"), std::string::npos) << all;
  for (const auto& [a, b, mentions] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"NoSuchJoint", "19", "no node named 'NoSuchJoint'"},
           {"15", "999", "no node named '999' (and 999 is not a node index"},
           {"15", "19", "twice"}}) {
    Document d = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
    options.pairs = {{a, b}};
    if (mentions == "twice") options.pairs.push_back({"19", "16"});
    auto r = mirror(d, options);
    ASSERT_FALSE(r.has_value()) << mentions;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find(mentions), std::string::npos) << r.error().message;
  }
}

TEST(MirrorLeftRight, AWrongPlaneIsWarnedAboutOnceNamingThePairs) {
  // The walker's left/right axis is x: across z its named partners lie in the plane, so the
  // skeleton gives them none (a front/back mirror) and one warning says why.
  Document doc = walker();
  MirrorOptions options;
  options.animation = "Walk";
  options.mode = MirrorMode::kLeftRight;
  options.plane = MirrorPlane::kZ;
  auto report = mirror(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  std::string all;
  for (const auto& w : report->warnings) all += w.message + "\n";
  EXPECT_NE(all.find("the names pair "), std::string::npos) << all;
  EXPECT_NE(all.find("not mirror images across the z plane (they lie in it: check `plane`)"), std::string::npos) << all;
  EXPECT_NE(all.find("mirror onto themselves"), std::string::npos) << all;
}

TEST(MirrorLeftRight, TwiceIsTheIdentity) {
  for (const auto& path : animated_assets()) {
    const Document original = load_asset(path);
    for (std::size_t a = 0; a < count_of(original.json, "animations"); ++a) {
      SCOPED_TRACE(path.string() + " animation " + std::to_string(a));
      Document doc = load_asset(path);
      MirrorOptions options;
      options.animation = std::to_string(a);
      options.mode = MirrorMode::kLeftRight;
      ASSERT_TRUE(mirror(doc, options).has_value());
      ASSERT_TRUE(mirror(doc, options).has_value());
      const Clip before = clip_of(original, static_cast<int>(a)), twice = clip_of(doc, static_cast<int>(a));
      for (int s = 0; s <= 10; ++s) {
        const double t = before.start_s() + before.duration_s() * s / 10.0;
        EXPECT_TRUE(same_pose(pose_at(doc, twice, t), pose_at(original, before, t), 1e-4f)) << t;
      }
    }
  }
}

TEST(MirrorLeftRight, PlayInfoIsKeptInPlaceAndCopiedToANewAnimation) {
  Document doc = walker();
  write_play_info(doc, 0, PlayInfo{PlayMode::kCycle, 2.0});
  MirrorOptions options;
  options.animation = "Walk";
  options.mode = MirrorMode::kLeftRight;
  options.name = "WalkM";
  auto report = mirror(doc, options);
  ASSERT_TRUE(report.has_value());
  auto play = read_play_info(doc, report->animation);
  ASSERT_TRUE(play.has_value() && play->has_value());
  EXPECT_EQ((*play)->mode, PlayMode::kCycle);
  EXPECT_EQ((*play)->weight, 2.0);
  options.name.clear();
  options.animation = "Wave";
  report = mirror(doc, options);
  ASSERT_TRUE(report.has_value());
  play = read_play_info(doc, report->animation);
  ASSERT_TRUE(play.has_value());
  EXPECT_FALSE(play->has_value());  // Wave had none and keeps none
}

TEST(Mirror, RejectsBadOptionsAndOneKeyAnimations) {
  struct Case {
    MirrorOptions options;
    ErrorCode code;
    const char* mentions;
    bool one_key = false;
  };
  std::vector<Case> cases;
  MirrorOptions o;
  o.mode = MirrorMode::kClose;
  o.close_s = 0;
  cases.push_back({o, ErrorCode::kUsage, "`close_s`"});
  o.close_s = -1;
  cases.push_back({o, ErrorCode::kUsage, "`close_s`"});
  o.close_s = std::nan("");
  cases.push_back({o, ErrorCode::kUsage, "`close_s`"});
  o = MirrorOptions{};
  o.joints = {"NoSuchJoint*"};
  cases.push_back({o, ErrorCode::kUsage, "NoSuchJoint"});
  o.mode = MirrorMode::kLeftRight;
  cases.push_back({o, ErrorCode::kUsage, "NoSuchJoint"});
  o = MirrorOptions{};
  o.animation = "Nope";
  cases.push_back({o, ErrorCode::kUsage, "Nope"});
  o = MirrorOptions{};
  cases.push_back({o, ErrorCode::kBadInput, "single key", true});
  for (const Case& c : cases) {
    auto j = fixture_json();
    if (c.one_key) {
      FixtureKeys keys;
      keys.times = {0.5f};
      keys.rotations = {0, 0, 0, 1};
      j = fixture_json(keys);
      j["animations"][0]["channels"].erase(1);
      j["animations"][0]["samplers"].erase(1);
    }
    Document doc = parse_text(j.dump());
    const std::string before = doc.json.dump();
    auto r = mirror(doc, c.options);
    ASSERT_FALSE(r.has_value()) << c.mentions;
    EXPECT_EQ(r.error().code, c.code) << c.mentions;
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json.dump(), before);
  }
}

}  // namespace
}  // namespace anim::test
