// Document-level anim-clip: cuts equal the take at its keys, start at 0 s and carry their play info;
// the loop search finds the sample take's period; every rejection of a spec, a clip list and the options.
#include <gtest/gtest.h>

#include <cmath>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/ops/clip.h"
#include "support/assets.h"

namespace anim::test {
namespace {

const char* const kTake = ANIM_SOURCE_DIR "/samples/walker_take.gltf";
constexpr double kRelativeTolerance = 1e-6;  // of the model's size, or of unit quaternion components

std::vector<float> sample(const Track& t, float time) {
  std::vector<float> out(static_cast<std::size_t>(t.width));
  sample_track(t, time, out);
  return out;
}

const Track* track_of(const Clip& clip, int node, TrackPath path) {
  for (const Channel& c : clip.channels)
    if (c.node == node && c.path == path) return &clip.tracks[static_cast<std::size_t>(c.track)];
  return nullptr;
}

// The clip equals the take over [from, to] at every take key inside it: each channel's value, and
// every node's world position, within kRelativeTolerance.
void expect_equals_take(const Document& doc, const Clip& take, const Clip& cut, double from, double to) {
  ASSERT_TRUE(read_node_tree(doc));
  const NodeTree tree = *read_node_tree(doc);
  const double size = model_size(doc, tree);
  EXPECT_EQ(cut.start_s(), 0.0f);
  EXPECT_NEAR(cut.end_s(), to - from, 1e-6);
  std::vector<float> keys;
  for (const Track& t : take.tracks) keys.insert(keys.end(), t.times.begin(), t.times.end());
  int checked = 0;
  for (const float t : keys) {
    if (t < from || t > to) continue;
    const float local_t = static_cast<float>(t - from);
    for (const Channel& c : take.channels) {
      const Track* edited = track_of(cut, c.node, c.path);
      ASSERT_NE(edited, nullptr);
      const auto a = sample(take.tracks[static_cast<std::size_t>(c.track)], t);
      const auto b = sample(*edited, local_t);
      const double tol = c.path == TrackPath::kTranslation ? kRelativeTolerance * size : kRelativeTolerance;
      for (std::size_t k = 0; k < a.size(); ++k) ASSERT_NEAR(a[k], b[k], tol) << "t=" << t << " node " << c.node;
    }
    const ScenePose whole = pose_scene(tree, &take, t);
    const ScenePose part = pose_scene(tree, &cut, local_t);
    for (std::size_t n = 0; n < whole.world.size(); ++n)
      ASSERT_LE(glm::length(glm::vec3(whole.world[n][3]) - glm::vec3(part.world[n][3])), kRelativeTolerance * size)
          << "t=" << t << " node " << n;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(Clip, CutsEqualTheTakeAtItsKeysStartAtZeroAndCarryTheirMode) {
  Document doc = load_asset(kTake);
  const Clip take = *read_clip(doc, 0);
  ClipOptions options;
  // Cuts on keys and between them (1/24 s keys), overlapping.
  options.clips = {{"Start", 0.0, 1.5, PlayMode::kAction},
                   {"Walk", 1.0, 2.0, PlayMode::kCycle},
                   {"Odd", 1.01, 4.73, PlayMode::kAction}};
  const auto report = cut_clips(doc, options);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(count_of(doc.json, "animations"), 3u);  // the take is dropped
  ASSERT_EQ(report->clips.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const ClipSpec& spec = options.clips[i];
    EXPECT_EQ(report->clips[i].index, static_cast<int>(i));
    EXPECT_EQ(doc.json["animations"][i]["name"], spec.name);
    const Clip cut = *read_clip(doc, static_cast<int>(i));
    expect_equals_take(doc, take, cut, spec.from_s, spec.to_s);
    const auto play = read_play_info(doc, static_cast<int>(i));
    ASSERT_TRUE(play && play->has_value());
    EXPECT_EQ((*play)->mode, spec.mode);
    EXPECT_EQ((*play)->weight, default_weight(spec.mode));
  }
}

TEST(Clip, KeepTakeKeepsItFirst) {
  Document doc = load_asset(kTake);
  ClipOptions options;
  options.clips = {{"Wave", 4.0, 5.5, PlayMode::kAction}};
  options.keep_take = true;
  const auto report = cut_clips(doc, options);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(count_of(doc.json, "animations"), 2u);
  EXPECT_EQ(doc.json["animations"][0]["name"], "Take");
  EXPECT_EQ(report->clips[0].index, 1);
}

// The take walks three exact cycles of 1 s; the search must find that period within one frame, on a
// grid that lands on the take's keys and on one that does not.
TEST(Clip, FindLoopFindsTheTakesPeriodWithinOneFrame) {
  for (const double fps : {30.0, 25.0, 17.0}) {
    Document doc = load_asset(kTake);
    ClipOptions options;
    options.find_loop = ClipSpec{"Walk", 1.1, 3.9, PlayMode::kCycle};
    options.loop_fps = fps;
    const auto report = cut_clips(doc, options);
    ASSERT_TRUE(report) << report.error().message;
    ASSERT_TRUE(report->loop);
    EXPECT_NEAR(report->loop->period_s, 1.0, 1.0 / fps) << fps;
    EXPECT_GE(report->loop->from_s, 1.1 - 1e-9);
    EXPECT_LE(report->loop->to_s, 3.9 + 1e-9);
    const auto play = read_play_info(doc, 0);
    ASSERT_TRUE(play && play->has_value());
    EXPECT_EQ((*play)->mode, PlayMode::kCycle);
    // Closed: the last key is the first pose again, the hips one cycle's travel further along +Z.
    const Clip loop = *read_clip(doc, 0);
    EXPECT_NEAR(loop.duration_s(), report->loop->period_s, 1e-6);
    const NodeTree tree = *read_node_tree(doc);
    for (const Channel& c : loop.channels) {
      const Track& track = loop.tracks[static_cast<std::size_t>(c.track)];
      const auto first = sample(track, 0.0f);
      const auto last = sample(track, loop.end_s());
      const std::string name = node_name(doc, c.node);
      for (std::size_t k = 0; k < first.size(); ++k) {
        const bool travel = name == "Hips" && c.path == TrackPath::kTranslation && k == 2;
        const double expected = travel ? first[k] + 1.5 * report->loop->period_s : first[k];
        // The sample walk's period is exactly 1 s: on a grid that misses it, the travel is the grid's.
        EXPECT_NEAR(last[k], expected, fps == 30.0 ? 1e-5 : 0.1) << name << " " << k << " fps " << fps;
      }
    }
    EXPECT_NEAR(report->loop->seam_distance, 0.0, fps == 30.0 ? 1e-5 : 1.0);
  }
}

struct Refusal {
  std::string what;
  ClipOptions options;
  std::string message;
};

TEST(Clip, RefusalsNameTheProblem) {
  auto with = [](std::vector<ClipSpec> clips) {
    ClipOptions o;
    o.clips = std::move(clips);
    return o;
  };
  ClipOptions keep = with({{"Take", 1, 2, PlayMode::kAction}});
  keep.keep_take = true;
  ClipOptions bad_fps = with({{"A", 1, 2, PlayMode::kAction}});
  bad_fps.loop_fps = 0;
  ClipOptions bad_min = with({{"A", 1, 2, PlayMode::kAction}});
  bad_min.min_loop_s = -1;
  ClipOptions short_loop;
  short_loop.find_loop = ClipSpec{"L", 1.0, 1.4, PlayMode::kCycle};
  ClipOptions huge_loop;
  huge_loop.find_loop = ClipSpec{"L", 0.0, 5.5, PlayMode::kCycle};
  huge_loop.loop_fps = 1e4;
  ClipOptions loop_name = with({{"L", 1, 2, PlayMode::kAction}});
  loop_name.find_loop = ClipSpec{"L", 1.0, 3.0, PlayMode::kCycle};
  ClipOptions unknown = with({{"A", 1, 2, PlayMode::kAction}});
  unknown.animation = "Run";
  const std::vector<Refusal> cases = {
      {"nothing", ClipOptions{}, "nothing to cut"},
      {"outside", with({{"A", 4.0, 6.0, PlayMode::kAction}}), "outside the take (0 s to 5.5 s)"},
      {"before", with({{"A", -1.0, 1.0, PlayMode::kAction}}), "outside the take"},
      {"empty", with({{"A", 2.0, 2.0, PlayMode::kAction}}), "is empty"},
      {"reversed", with({{"A", 3.0, 2.0, PlayMode::kAction}}), "is empty"},
      {"duplicate", with({{"A", 1, 2, PlayMode::kAction}, {"A", 2, 3, PlayMode::kAction}}), "'A' is used twice"},
      {"kept take's name", keep, "'Take' is used twice"},
      {"loop's name", loop_name, "`find_loop`: the name 'L' is used twice"},
      {"no name", with({{"", 1, 2, PlayMode::kAction}}), "has no name"},
      {"loop fps", bad_fps, "`loop_fps` must be a positive"},
      {"min loop", bad_min, "`min_loop_s` must be a positive"},
      {"short loop range", short_loop, "too short to hold a cycle"},
      {"loop work", huge_loop, "kMaxLoopPairs"},
      {"unknown take", unknown, "Run"},
  };
  for (const Refusal& c : cases) {
    Document doc = load_asset(kTake);
    const Json before = doc.json;
    const auto report = cut_clips(doc, c.options);
    ASSERT_FALSE(report) << c.what;
    EXPECT_EQ(report.error().code, ErrorCode::kUsage) << c.what;
    EXPECT_NE(report.error().message.find(c.message), std::string::npos) << c.what << ": " << report.error().message;
    EXPECT_EQ(doc.json, before) << c.what << ": a refusal leaves the document as it was";
  }
}

TEST(Clip, ParsesSpecs) {
  const auto spec = parse_clip_spec("Walk=1:2.5,cycle", "`clips`");
  ASSERT_TRUE(spec);
  EXPECT_EQ(spec->name, "Walk");
  EXPECT_EQ(spec->from_s, 1.0);
  EXPECT_EQ(spec->to_s, 2.5);
  EXPECT_EQ(spec->mode, PlayMode::kCycle);
  const auto named = parse_clip_spec("a=b=0:1", "`clips`");
  ASSERT_TRUE(named);
  EXPECT_EQ(named->name, "a=b");
  EXPECT_EQ(named->mode, PlayMode::kAction);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"Walk", "expected NAME=FROM:TO"},
           {"Walk=1", "expected NAME=FROM:TO"},
           {"=1:2", "the clip has no name"},
           {"Walk=x:2", "FROM must be a finite number"},
           {"Walk=1:inf", "TO must be a finite number"},
           {"Walk=1:2,loop", "the mode must be cycle or action, not 'loop'"}}) {
    const auto bad = parse_clip_spec(text, "`clips`");
    ASSERT_FALSE(bad) << text;
    EXPECT_EQ(bad.error().code, ErrorCode::kUsage);
    EXPECT_NE(bad.error().message.find("`clips`: " + message), std::string::npos) << bad.error().message;
  }
}

TEST(Clip, ParsesClipListsWithAHeaderAndNamesTheBadLine) {
  const auto list = parse_clip_list("name,from,to,mode\nWalk,1,2,cycle\n\n Wave , 4 , 5.5 \r\n");
  ASSERT_TRUE(list) << list.error().message;
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[1].name, "Wave");
  EXPECT_EQ((*list)[1].to_s, 5.5);
  EXPECT_EQ((*list)[0].mode, PlayMode::kCycle);
  const auto headless = parse_clip_list("Walk,1,2\n");
  ASSERT_TRUE(headless);
  EXPECT_EQ(headless->size(), 1u);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"name,from,to\nWalk,1,2\nWave,4\n", "line 3: expected name,from,to[,mode]"},
           {"Walk,1,2\nWave,4,x\n", "line 2: TO must be a finite number"},
           {"Walk,1,2,sometimes\n", "line 1: the mode must be cycle or action"},
           {"Walk,1,2,cycle,extra\n", "line 1: expected name,from,to[,mode]"},
           {"name,from,to\n,1,2\n", "line 2: the clip has no name"}}) {
    const auto bad = parse_clip_list(text);
    ASSERT_FALSE(bad) << text;
    EXPECT_NE(bad.error().message.find(message), std::string::npos) << bad.error().message;
  }
}

}  // namespace
}  // namespace anim::test
