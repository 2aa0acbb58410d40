// Document-level anim-mix: the spec file, defaults, baking on the sample rig and Fox, rejections.
#include <gtest/gtest.h>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/mix.h"
#include "support/assets.h"
#include "support/hostile_clips.h"
#include "support/near.h"

namespace anim::test {
namespace {

const char* const kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";

// World position of every node of `doc` playing animation `index` at time t.
std::vector<glm::vec3> positions(const Document& doc, int index, float t) {
  auto tree = read_node_tree(doc);
  auto clip = read_clip(doc, index);
  EXPECT_TRUE(tree && clip);
  Pose pose = rest_pose(*tree);
  apply_clip(*clip, t, pose);
  std::vector<glm::mat4> world;
  local_to_world(tree->parents, pose.local, world);
  std::vector<glm::vec3> out;
  for (const auto& m : world) out.emplace_back(m[3]);
  return out;
}

void expect_same_positions(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b, float tol,
                           const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(vec_near(a[i], b[i], tol)) << what << ", node " << i;
}

TEST(MixSpecJson, ParsesAndRejectsWithPointers) {
  auto spec = parse_mix_spec(Json::parse(R"({"name": "m", "duration": 2, "fps": 24,
      "layers": [{"animation": "Walk", "mode": "cycle"}, {"animation": 1, "weight": 2, "joints": ["Hand_*", "Head"], "fade_in": 0.1}]})"));
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(spec->name, "m");
  EXPECT_EQ(spec->fps, 24.0);
  ASSERT_EQ(spec->layers.size(), 2u);
  EXPECT_EQ(spec->layers[1].animation, "1");
  EXPECT_EQ(spec->layers[1].joints.size(), 2u);
  struct Case {
    const char* json;
    const char* pointer;
  };
  for (const Case& c : {Case{R"({"duration": 1})", "/layers"}, Case{R"({"layers": [{"mode": "cycle"}]})", "/layers/0"},
                        Case{R"({"layers": [{"animation": "W", "mode": "loop"}]})", "/layers/0/mode"},
                        Case{R"({"layers": [{"animation": "W", "weight": "x"}]})", "/layers/0/weight"},
                        Case{R"({"layers": [{"animation": "W", "speeed": 1}]})", "/layers/0/speeed"},
                        Case{R"({"duration": "long", "layers": []})", "/duration"}}) {
    auto r = parse_mix_spec(Json::parse(c.json));
    ASSERT_FALSE(r.has_value()) << c.json;
    EXPECT_EQ(r.error().pointer, c.pointer) << c.json;
  }
  auto negative = parse_mix_spec(Json::parse(R"({"layers": [{"animation": "W", "fade_out": -1}]})"));
  ASSERT_FALSE(negative.has_value());
  EXPECT_NE(negative.error().message.find("fade-out"), std::string::npos);
}

TEST(Mix, OneLayerOfWeightOneReproducesTheAnimation) {
  const Document original = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Walk", .mode = PlayMode::kCycle}};
  spec.duration_s = 0.708333;
  auto report = mix(doc, spec, PlayInfo{});
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->animation, 3);
  EXPECT_TRUE(report->warnings.empty());
  for (int i = 0; i <= 21; ++i) {
    const float t = i / 30.0f;
    expect_same_positions(positions(original, 1, t), positions(doc, 3, t), 1e-4f, "t=" + std::to_string(t));
  }
}

TEST(Mix, RefusesAMixThatOverflowsFloatInsteadOfWritingNaN) {
  // Every option is finite, but an additive layer of weight 1e300 scales translations past float.
  Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Walk", .mode = PlayMode::kCycle},
                 LayerSpec{.animation = "Run", .mode = PlayMode::kAction, .weight = 1e300, .additive = true}};
  spec.duration_s = 0.5;
  auto report = mix(doc, spec, PlayInfo{});
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kUsage);
  EXPECT_NE(report.error().message.find("is not a finite number: the layers' weights, fades or speeds are too extreme"),
            std::string::npos)
      << report.error().message;
  EXPECT_EQ(count_of(doc.json, "animations"), 3u);  // nothing appended
}

TEST(Mix, ACycleShorterThanTheDurationLoops) {
  Document doc = load_asset(kWalker);
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Walk", .mode = PlayMode::kCycle}};
  spec.duration_s = 3.5;
  spec.fps = 40;  // the 1 s loop lands on keys
  auto report = mix(doc, spec, PlayInfo{});
  ASSERT_TRUE(report.has_value());
  for (const float t : {0.1f, 0.35f, 0.8f, 1.45f})
    expect_same_positions(positions(doc, 2, t), positions(doc, 2, t + 1.0f), 1e-4f, "t=" + std::to_string(t));
}

TEST(Mix, AfterAnActionEndsThePoseIsTheCyclesAgain) {
  const Document original = load_asset(kWalker);
  Document doc = load_asset(kWalker);
  MixSpec spec;
  spec.layers = {
      LayerSpec{.animation = "Walk", .mode = PlayMode::kCycle},
      LayerSpec{.animation = "Wave", .mode = PlayMode::kAction, .start_s = 0.25, .fade_in_s = 0.2, .fade_out_s = 0.3}};
  spec.duration_s = 3;
  spec.fps = 40;
  ASSERT_TRUE(mix(doc, spec, PlayInfo{}).has_value());
  // The wave lasts 1.5 s from 0.25 s; from 1.75 s on only the walk plays.
  for (const float t : {1.8f, 2.25f, 2.5f})
    expect_same_positions(positions(original, 0, std::fmod(t, 1.0f)), positions(doc, 2, t), 1e-4f,
                          "t=" + std::to_string(t));
  // During the wave the hand is clearly elsewhere than in the walk.
  const auto walk = positions(original, 0, 0.0f), mixed = positions(doc, 2, 1.0f);
  float moved = 0;
  for (std::size_t i = 0; i < walk.size(); ++i) moved = std::max(moved, glm::length(walk[i] - mixed[i]));
  EXPECT_GT(moved, 0.1f);
}

TEST(Mix, KeepsStepChangesSharp) {
  Document doc = load_asset(kWalker);
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Wave", .mode = PlayMode::kAction}};
  spec.duration_s = 1.5;
  ASSERT_TRUE(mix(doc, spec, PlayInfo{}).has_value());
  auto clip = read_clip(doc, 2);
  ASSERT_TRUE(clip.has_value());
  int head = -1;
  for (std::size_t n = 0; n < count_of(doc.json, "nodes"); ++n)
    if (node_name(doc, static_cast<int>(n)) == "Head") head = static_cast<int>(n);
  bool found = false;
  for (const Channel& c : clip->channels) {
    if (c.node != head) continue;
    found = true;
    EXPECT_EQ(clip->tracks[c.track].interpolation, Interpolation::kStep) << "only STEP input: STEP output";
  }
  EXPECT_TRUE(found);
  // The CUBICSPLINE arm becomes LINEAR keys.
  for (const Channel& c : clip->channels) {
    if (node_name(doc, c.node) == "UpperArm_R") {
      EXPECT_EQ(clip->tracks[c.track].interpolation, Interpolation::kLinear);
    }
  }
}

// The rotation that animation `index` gives node `node` at time t.
glm::quat rotation_at(const Document& doc, int index, int node, float t) {
  auto clip = read_clip(doc, index);
  EXPECT_TRUE(clip.has_value());
  for (const Channel& c : clip->channels)
    if (c.node == node && c.path == TrackPath::kRotation) {
      float v[4];
      sample_track(clip->tracks[c.track], t, std::span<float>(v, 4));
      return glm::quat(v[3], v[0], v[1], v[2]);
    }
  ADD_FAILURE() << "no rotation for node " << node;
  return {};
}

TEST(Mix, ActionsDefaultToAHeavierWeightAndExtrasAreRead) {
  Document doc = load_asset(kWalker);
  write_play_info(doc, 0, PlayInfo{PlayMode::kCycle, 2.0});
  const Document original = doc;
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Walk"}, LayerSpec{.animation = "Wave", .mode = PlayMode::kAction}};
  spec.duration_s = 1;
  spec.fps = 40;  // 0.75 s is a key
  ASSERT_TRUE(mix(doc, spec, PlayInfo{}).has_value());
  int arm = -1;
  for (std::size_t n = 0; n < count_of(doc.json, "nodes"); ++n)
    if (node_name(doc, static_cast<int>(n)) == "UpperArm_R") arm = static_cast<int>(n);
  // Walk: a cycle of weight 2 (its extras); Wave: an action of kDefaultActionWeight = 4.
  const glm::quat walk = rotation_at(original, 0, arm, 0.75f);
  glm::quat wave = rotation_at(original, 1, arm, 0.75f);
  if (glm::dot(walk, wave) < 0) wave = -wave;
  const glm::quat expected = glm::normalize(2.0f * walk + 4.0f * wave);
  EXPECT_TRUE(quat_equal_up_to_sign(rotation_at(doc, 2, arm, 0.75f), expected, 1e-5f));
  auto info = read_play_info(doc, 2);
  ASSERT_TRUE(info.has_value() && info->has_value());
  EXPECT_EQ((*info)->mode, PlayMode::kAction) << "the baked result is marked as the options say";
}

TEST(Mix, MaskedLayerMovesOnlyItsJoints) {
  const Document original = load_asset(kWalker);
  Document doc = load_asset(kWalker);
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Walk", .mode = PlayMode::kCycle, .joints = {"*_L"}}};
  spec.duration_s = 1;
  ASSERT_TRUE(mix(doc, spec, PlayInfo{}).has_value());
  auto clip = read_clip(doc, 2);
  ASSERT_TRUE(clip.has_value());
  for (const Channel& c : clip->channels) {
    const std::string name = node_name(doc, c.node);
    EXPECT_EQ(name.substr(name.size() - 2), "_L") << name;
  }
}

TEST(Mix, AllLayersSilentFallsBackToRestWithAWarning) {
  Document doc = load_asset(kWalker);
  MixSpec spec;
  spec.layers = {LayerSpec{.animation = "Wave", .mode = PlayMode::kAction, .start_s = 1}};
  spec.duration_s = 2;
  auto report = mix(doc, spec, PlayInfo{});
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->warnings.size(), 1u);
  EXPECT_NE(report->warnings[0].message.find("zero weight at 0 s"), std::string::npos) << report->warnings[0].message;
}

TEST(Mix, Rejections) {
  struct Case {
    MixSpec spec;
    std::string mentions;
  };
  std::vector<Case> cases(6);
  cases[0].spec.layers = {LayerSpec{.animation = "Run"}};
  cases[0].mentions = "no animation 'Run'";
  cases[1].spec.layers = {LayerSpec{.animation = "Walk", .joints = {"Tail*"}}};
  cases[1].mentions = "Tail*";
  cases[2].spec.layers = {};
  cases[2].mentions = "at least one";
  cases[3].spec.layers = {LayerSpec{.animation = "Walk"}};
  cases[3].spec.duration_s = 0;
  cases[3].mentions = "`duration_s`";
  cases[4].spec.layers = {LayerSpec{.animation = "Walk"}};
  cases[4].spec.fps = 0;
  cases[4].mentions = "`fps`";
  cases[5].spec.layers = {LayerSpec{.animation = "Walk"}};
  cases[5].spec.name = "";
  cases[5].mentions = "`name`";
  for (Case& c : cases) {
    if (c.spec.duration_s == 0 && c.mentions != "`duration_s`") c.spec.duration_s = 1;
    Document doc = load_asset(kWalker);
    auto r = mix(doc, c.spec, PlayInfo{});
    ASSERT_FALSE(r.has_value()) << c.mentions;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find(c.mentions), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace anim::test

// ---- stated work limits (libanim/core/limits.h) -------------------------------------------------

namespace anim::test {
namespace {

Result<MixReport> mix_one(Document& doc, const LayerSpec& layer, double duration_s, double fps = 30) {
  MixSpec spec;
  spec.layers = {layer};
  spec.duration_s = duration_s;
  spec.fps = fps;
  return mix(doc, spec, PlayInfo{});
}

TEST(MixLimits, AnAbsurdDurationIsRefusedWithTheEstimate) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  const Document before = doc;
  auto r = mix_one(doc, LayerSpec{.animation = "Turn"}, 1e9);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message,
            "`duration_s` 1e9 s at `fps` 30 would write 3e10 keys per track; at most 4194304 (kMaxKeysPerTrack)");
  EXPECT_EQ(doc.json, before.json);
}

TEST(MixLimits, ADurationBeyondFloatTimesIsRefused) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = mix_one(doc, LayerSpec{.animation = "Turn"}, 1e39, 1e-38);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "`duration_s` 1e39 s is beyond the range of glTF key times (float32, at most 3.4e38 s)");
}

TEST(MixLimits, ASpeedThatLoopsTooOftenIsTheOptionsFault) {
  Document doc = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto r = mix_one(doc, LayerSpec{.animation = "Turn", .speed = 1e6}, 10);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_NE(
      r.error().message.find("layer 'Turn' jumping 1e7 times (1e7 loops of 1e-6 s) would write 2e7 keys per track"),
      std::string::npos)
      << r.error().message;
}

TEST(MixLimits, AClipThatLoopsTooOftenIsTheInputsFault) {
  Document doc = document_of(tiny_period_clip());
  auto r = mix_one(doc, LayerSpec{.animation = "Turn"}, 2);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(r.error().pointer, "/animations/0");
  EXPECT_NE(r.error().message.find("(1e30 loops of 2e-30 s) would write 1e31 keys per track; at most 4194304"),
            std::string::npos)
      << r.error().message;
}

TEST(MixLimits, KeyTimesSpanning3e38SecondsBakeOnlyTheRequestedRange) {
  // The work is bounded by --duration and --fps, not by the clip's span: one loop, 61 grid keys.
  Document doc = document_of(huge_span_clip());
  auto r = mix_one(doc, LayerSpec{.animation = "Turn"}, 2);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->keys, 61u);
}

TEST(MixLimits, ACycleStartedLongAgoKeepsItsLoopSeams) {
  // Starting 1e6 whole periods early is the same cycle as starting at 0: the same keys (loops that
  // end before time 0 are skipped, not counted against a cap that would drop the visible ones).
  Document early = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  Document now = document_of(clip_with_times({0.0f, 0.5f, 1.0f}));
  auto a = mix_one(early, LayerSpec{.animation = "Turn", .start_s = -1000000}, 2.5);
  auto b = mix_one(now, LayerSpec{.animation = "Turn"}, 2.5);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->keys, b->keys);
  auto ca = read_clip(early, a->animation);
  auto cb = read_clip(now, b->animation);
  ASSERT_TRUE(ca && cb);
  ASSERT_EQ(ca->tracks.size(), cb->tracks.size());
  for (std::size_t i = 0; i < ca->tracks.size(); ++i) EXPECT_EQ(ca->tracks[i].times, cb->tracks[i].times);
}

}  // namespace
}  // namespace anim::test
