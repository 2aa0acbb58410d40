// Document-level track copy: copying all joints reproduces the source exactly, --to replaces only the
// copied joints, other files match by joint name; splitting FILE:ANIM; errors.
#include "libanim/ops/copy.h"

#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "support/assets.h"

namespace anim::test {
namespace {

Clip clip_of(const Document& doc, int index) {
  auto clip = read_clip(doc, index);
  EXPECT_TRUE(clip.has_value());
  return clip ? *clip : Clip{};
}

// Same channels (node, path) in the same order, and bit-identical keys.
::testing::AssertionResult same_clip(const Clip& a, const Clip& b) {
  if (a.channels.size() != b.channels.size()) return ::testing::AssertionFailure() << "channel counts differ";
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    if (a.channels[c].node != b.channels[c].node || a.channels[c].path != b.channels[c].path)
      return ::testing::AssertionFailure() << "channel " << c << " targets differ";
    const Track& x = a.tracks[a.channels[c].track];
    const Track& y = b.tracks[b.channels[c].track];
    if (x.times != y.times || x.values != y.values || x.interpolation != y.interpolation)
      return ::testing::AssertionFailure() << "channel " << c << " keys differ";
  }
  return ::testing::AssertionSuccess();
}

TEST(CopyTracks, AllJointsReproduceTheSourceOnEveryAnimatedAsset) {
  for (const auto& path : all_shared_assets()) {
    Document doc = load_asset(path);
    const std::size_t n = count_of(doc.json, "animations");
    for (std::size_t a = 0; a < n; ++a) {
      SCOPED_TRACE(path.string() + " animation " + std::to_string(a));
      const Clip source = clip_of(doc, static_cast<int>(a));
      bool has_node_channels = false;
      for (const Channel& c : source.channels) has_node_channels = has_node_channels || c.node >= 0;
      if (!has_node_channels) continue;
      CopyOptions options;
      options.from.animation = std::to_string(a);
      options.name = "copy";
      auto report = copy_tracks(doc, options);
      ASSERT_TRUE(report.has_value()) << report.error().message;
      EXPECT_TRUE(same_clip(clip_of(doc, report->animation), source));
      auto play = read_play_info(doc, report->animation);
      ASSERT_TRUE(play.has_value() && play->has_value());
      EXPECT_EQ((*play)->mode, PlayMode::kAction);
    }
  }
}

TEST(CopyTracks, ToReplacesOnlyTheCopiedJoints) {
  Document doc = load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf");
  const Clip walk = clip_of(doc, 0), wave = clip_of(doc, 1);
  CopyOptions options;
  options.from.animation = "Wave";
  options.joints = {"*Arm_R", "Hand_R"};
  options.to = "Walk";
  auto report = copy_tracks(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  const Clip after = clip_of(doc, 0);
  for (const Channel& c : after.channels) {
    const std::string name = node_name(doc, c.node);
    const bool copied = name == "UpperArm_R" || name == "LowerArm_R" || name == "Hand_R";
    const Clip& expected_from = copied ? wave : walk;
    const Track* expected = nullptr;
    for (const Channel& e : expected_from.channels)
      if (e.node == c.node && e.path == c.path) expected = &expected_from.tracks[e.track];
    ASSERT_NE(expected, nullptr) << name;
    EXPECT_EQ(after.tracks[c.track].values, expected->values) << name;
  }
  EXPECT_EQ(after.name, "Walk");
  auto play = read_play_info(doc, 0);
  ASSERT_TRUE(play.has_value());
  EXPECT_FALSE(play->has_value());  // --to keeps the target's (none) unless asked
}

TEST(CopyTracks, FromAnotherFileMatchesJointsByName) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Document other = load_asset(asset("Fox/glTF/Fox.gltf"));
  CopyOptions options;
  options.from = {"Survey", &other, "'Fox.gltf'"};
  options.joints = {"b_Tail*"};
  options.name = "TailSurvey";
  options.play = PlayInfo{PlayMode::kCycle, 3.0};
  auto report = copy_tracks(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  EXPECT_EQ(report->tracks, 3);
  const Clip copied = clip_of(doc, report->animation);
  for (const Channel& c : copied.channels) EXPECT_EQ(node_name(doc, c.node).rfind("b_Tail", 0), 0u);
  auto play = read_play_info(doc, report->animation);
  ASSERT_TRUE(play.has_value() && play->has_value());
  EXPECT_EQ((*play)->weight, 3.0);
}

// Models without node names: --joints N names node N. With another file, N is that file's node,
// matched here by its name.
TEST(CopyTracks, NodeIndicesNameJointsInThisFileAndInTheOther) {
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  for (auto& node : doc.json["nodes"]) node.erase("name");
  CopyOptions options;
  options.from.animation = "Walk";
  options.joints = {"15", "16"};
  options.name = "Tail";
  auto report = copy_tracks(doc, options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  const Clip copied = clip_of(doc, report->animation);
  ASSERT_FALSE(copied.channels.empty());
  for (const Channel& c : copied.channels) EXPECT_TRUE(c.node == 15 || c.node == 16) << c.node;
  options.joints = {"26"};
  auto none = copy_tracks(doc, options);
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().message, "`joints`: no joint matches '26' (and 26 is not a node index: 26 nodes)");

  Document named = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Document other = load_asset(asset("Fox/glTF/Fox.gltf"));
  options.from = {"Survey", &other, "'Fox.gltf'"};
  options.joints = {"17"};  // b_Tail03_014 in the other file
  auto across = copy_tracks(named, options);
  ASSERT_TRUE(across.has_value()) << across.error().message;
  for (const Channel& c : clip_of(named, across->animation).channels)
    EXPECT_EQ(node_name(named, c.node), "b_Tail03_014");
}

TEST(CopyTracks, Rejections) {
  const Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  struct Case {
    CopyOptions options;
    ErrorCode code;
    std::string mentions;
    std::string pointer;
  };
  std::vector<Case> cases;
  CopyOptions o;
  o.from.animation = "Walk";
  cases.push_back({o, ErrorCode::kUsage, "`to`", ""});
  o.to = "Run";
  o.name = "X";
  cases.push_back({o, ErrorCode::kUsage, "`to` and `name`", ""});
  o.to.clear();
  o.joints = {"nobody*"};
  cases.push_back({o, ErrorCode::kUsage, "nobody*", "/nodes"});
  o.joints = {"fox"};  // a node, but not animated
  cases.push_back({o, ErrorCode::kUsage, "no track", "/animations/1"});
  o.joints = {"*"};
  o.from.animation = "Nope";
  cases.push_back({o, ErrorCode::kUsage, "Nope", "/animations"});
  o.from.animation = "";
  cases.push_back({o, ErrorCode::kUsage, "`from.animation`", "/animations"});
  o.from = {"", &fox, "'Fox.glb'"};
  cases.push_back({o, ErrorCode::kUsage, "'Fox.glb'", ""});
  o.from = {"Walk", &fox, "'Fox.glb'"};
  cases.push_back({o, ErrorCode::kBadInput, "skeleton mismatch", "/nodes"});
  for (const Case& c : cases) {
    Document doc = load_asset(c.code == ErrorCode::kBadInput ? ANIM_SOURCE_DIR "/samples/walker.gltf"
                                                             : asset("Fox/glTF-Binary/Fox.glb").string());
    const std::string before = doc.json.dump();
    auto r = copy_tracks(doc, c.options);
    ASSERT_FALSE(r.has_value()) << c.mentions;
    EXPECT_EQ(r.error().code, c.code) << c.mentions;
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().pointer, c.pointer) << c.mentions;
    EXPECT_EQ(doc.json.dump(), before);
  }
}

TEST(SplitFileAnimation, SplitsOnlyAfterAGltfFileName) {
  EXPECT_EQ(split_file_animation("fox.glb:Run"), std::make_pair(std::string("fox.glb"), std::string("Run")));
  EXPECT_EQ(split_file_animation("dir/a.gltf:2"), std::make_pair(std::string("dir/a.gltf"), std::string("2")));
  EXPECT_EQ(split_file_animation("fox.glb"), std::make_pair(std::string("fox.glb"), std::string()));
  EXPECT_EQ(split_file_animation("c:fox.glb"), std::make_pair(std::string("c:fox.glb"), std::string()));
  EXPECT_EQ(split_file_animation("fox.glb:A:B"), std::make_pair(std::string("fox.glb:A:B"), std::string()));
}

}  // namespace
}  // namespace anim::test
