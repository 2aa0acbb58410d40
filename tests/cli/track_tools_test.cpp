// The track tools (track-concat, track-mirror, track-copy) from the command line: help, every
// rejection (exit code, one error line naming input and pointer, no output), outputs of every
// animated shared asset through the Khronos validator, pipes, determinism, and the Fox pipeline.
#include <gtest/gtest.h>

#include <algorithm>
#include <string_view>

#include <nlohmann/json.hpp>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "libanim/sample/pose.h"
#include "support/assets.h"
#include "support/fixtures.h"
#include "support/near.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::vector<std::string> kTools = {"track-concat", "track-mirror", "track-copy"};

std::string quoted(const fs::path& p) { return "\"" + p.string() + "\""; }

// Fox (three clips), the walker, a one-key animation and a file that is not glTF, in one folder.
void stage_inputs(const TempDir& dir) {
  fs::copy_file(asset("Fox/glTF-Binary/Fox.glb"), dir / "fox.glb");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/walker.gltf", dir / "walker.gltf");
  FixtureKeys keys;
  keys.times = {0.5f};
  keys.rotations = {0, 0, 0, 1};
  auto j = fixture_json(keys);
  j["animations"][0]["channels"].erase(1);
  j["animations"][0]["samplers"].erase(1);
  write_file_text(dir / "onekey.gltf", j.dump());
  write_file_text(dir / "broken.glb", "glTF but not really");
  // Four unnamed look-alike bones under Root, none the reflection of another: their left/right
  // partners cannot be told without --pair.
  auto look_alikes = fixture_json();
  look_alikes["nodes"][0]["children"] = {1, 2, 3, 4, 5};
  for (const auto& t :
       std::vector<std::vector<float>>{{0.6f, 0.8f, 0}, {0.6f, -0.8f, 0}, {0.6f, 0, 0.8f}, {0.6f, 0, -0.8f}})
    look_alikes["nodes"].push_back({{"translation", t}});
  write_file_text(dir / "lookalikes.gltf", look_alikes.dump());
}

TEST(TrackTools, HelpDescribesTheToolsAndTheContract) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::vector<std::string>>> wanted = {
      {"track-concat",
       {"--then", "--then-file", "--gap", "--interleave", "--prefer", "--name", "--mode", "--weight", "interleave",
        "equal times", "rest pose"}},
      {"track-mirror",
       {"--close", "--joints", "--left-right", "--plane", "--pair", "--name", "--mode", "reverse order", "*_L/*_R"}},
      {"track-copy", {"--from", "--from-file", "--joints", "--to", "--name", "--mode", "--weight"}}};
  for (const auto& [tool, parts] : wanted) {
    const RunResult r = run(tool + " --help", dir.path());
    EXPECT_EQ(r.exit_code, 0) << tool;
    EXPECT_TRUE(r.err.empty()) << r.err;
    for (const std::string& p : std::vector<std::string>{"Exit codes", "Example:", "-o,--output"})
      EXPECT_NE(r.out.find(p), std::string::npos) << tool << ": " << p;
    for (const std::string& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << tool << ": " << p;
    const RunResult v = run(tool + " --version", dir.path());
    EXPECT_EQ(v.out, tool + " (anim-tools) " ANIM_VERSION "\n");
  }
}

struct Rejection {
  std::string command;
  int exit_code;
  std::vector<std::string> parts;
};

TEST(TrackTools, RejectionsAreOneErrorLineAndNoOutput) {
  TempDir dir;
  stage_inputs(dir);
  const std::vector<Rejection> cases = {
      {"track-concat --anim Nope --then Run fox.glb", 2, {"fox.glb: /animations: ", "Nope"}},
      {"track-concat --anim Walk --then Sprint fox.glb", 2, {"fox.glb: /animations: ", "Sprint"}},
      {"track-concat --anim Walk fox.glb", 2, {"--then"}},
      {"track-concat --anim Walk --then-file walker.gltf:Walk fox.glb",
       1,
       {"fox.glb: /nodes: ", "skeleton mismatch", "walker.gltf"}},
      {"track-concat --anim Walk --then-file walker.gltf fox.glb", 2, {"walker.gltf", "/animations", "--then-file"}},
      {"track-concat --anim Walk --then-file missing.glb fox.glb", 3, {"missing.glb"}},
      {"track-concat --anim Walk --then-file broken.glb fox.glb", 1, {"fox.glb: ", "broken.glb"}},
      {"track-concat --anim Walk --then Run --gap -1 fox.glb", 2, {"--gap"}},
      {"track-concat --anim Walk --then Run --gap 1 --interleave fox.glb", 2, {"--interleave"}},
      {"track-concat --anim Walk --then Run --prefer first fox.glb", 2, {"--prefer"}},
      {"track-concat --anim Walk --then Run --interleave --prefer last fox.glb", 2, {"--prefer"}},
      {"track-concat --anim Walk --then Run --mode loop fox.glb", 2, {"--mode"}},
      {"track-concat --anim Walk --then Run --weight 0 fox.glb", 2, {"--weight"}},
      {"track-mirror --anim Walk --close 0 fox.glb", 2, {"--close"}},
      {"track-mirror --anim Walk --close -0.5 fox.glb", 2, {"--close"}},
      {"track-mirror onekey.gltf", 1, {"onekey.gltf: /animations/0: ", "single key"}},
      {"track-mirror --anim Walk --joints \"b_Nope*\" fox.glb", 2, {"fox.glb: /nodes: ", "b_Nope*"}},
      {"track-mirror --anim Walk --left-right --joints \"b_Nope*\" fox.glb", 2, {"fox.glb: /nodes: ", "b_Nope*"}},
      {"track-mirror --anim Nope fox.glb", 2, {"fox.glb: /animations: ", "Nope"}},
      {"track-mirror fox.glb", 2, {"fox.glb: /animations: ", "--anim"}},
      {"track-mirror --anim Walk --left-right --pair LR fox.glb", 2, {"--pair"}},
      {"track-mirror --anim Walk --left-right --pair \"L*=R\" fox.glb", 2, {"--pair"}},
      {"track-mirror --anim Walk --left-right --plane w fox.glb", 2, {"--plane"}},
      {"track-mirror --anim Walk --left-right --close 1 fox.glb", 2, {"--close"}},
      {"track-mirror --anim Walk --plane y fox.glb", 2, {"--plane"}},
      {"track-mirror --left-right lookalikes.gltf",
       2,
       {"lookalikes.gltf: /nodes/", "cannot tell the left/right partner of node ", "--pair A=B"}},
      {"track-mirror --left-right --pair 2=Nope lookalikes.gltf",
       2,
       {"lookalikes.gltf: /nodes: ", "no node named 'Nope'"}},
      {"track-mirror --left-right --pair 2=77 lookalikes.gltf",
       2,
       {"lookalikes.gltf: /nodes: ", "no node named '77' (and 77 is not a node index"}},
      {"track-mirror --left-right --pair 2=3 --pair 3=4 lookalikes.gltf", 2, {"lookalikes.gltf: /nodes/3: ", "twice"}},
      {"track-copy --from Walk fox.glb", 2, {"--to"}},
      {"track-copy --from Walk --to Run --name X fox.glb", 2, {"--name"}},
      {"track-copy --from Walk --joints \"zzz*\" --name X fox.glb", 2, {"fox.glb: /nodes: ", "zzz*"}},
      {"track-copy --from Walk --joints fox --name X fox.glb", 2, {"fox.glb: /animations/1: ", "no track"}},
      {"track-copy --from Nope --name X fox.glb", 2, {"fox.glb: /animations: ", "Nope"}},
      {"track-copy --from-file fox.glb:Walk --name X walker.gltf",
       1,
       {"walker.gltf: /nodes: ", "skeleton mismatch", "fox.glb"}},
      {"track-copy --from-file nowhere.gltf --name X walker.gltf", 3, {"nowhere.gltf"}},
      {"track-copy --from Walk --from-file fox.glb:Run --name X fox.glb", 2, {"--from-file"}},
  };
  const std::string look_alikes = read_file_text(dir / "lookalikes.gltf");
  for (const Rejection& c : cases) {
    const std::string tool = c.command.substr(0, c.command.find(' '));
    const RunResult r = run(c.command + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.exit_code) << c.command << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, tool, c.parts)) << c.command;
    EXPECT_TRUE(r.out.empty()) << c.command;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.command;
  }
  EXPECT_EQ(read_file_text(dir / "lookalikes.gltf"), look_alikes);
  // Naming two partners by index settles the other two (the only look-alikes left).
  const RunResult named = run("track-mirror --left-right --pair 2=3 lookalikes.gltf -o out.glb", dir.path());
  EXPECT_EQ(named.exit_code, 0) << named.err;
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
}

TEST(TrackTools, MirrorPairsCesiumMansArmsByStructureAndTheHandLandsMirrored) {
  TempDir dir;
  const fs::path in = asset("CesiumMan/glTF-Binary/CesiumMan.glb");
  const RunResult r = run("track-mirror --anim 0 --left-right --name M " + quoted(in) + " -o out.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(
      r.err.find("track-mirror: warning: " + in.string() +
                 ": the names pair 'Skeleton_arm_joint_R__2_' with 'Skeleton_arm_joint_L__2_', but the skeleton pairs"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("approximate"), std::string::npos) << r.err;
  // The result, by FK: the right hand (node 16) of the mirrored pose is the left hand (19) of the
  // original pose reflected across x.
  const Document original = load_asset(in);
  const Document out = load_asset(dir / "out.glb");
  auto tree = read_node_tree(original);
  ASSERT_TRUE(tree.has_value());
  const Clip before = *read_clip(original, 0), after = *read_clip(out, 1);
  for (const float t : {0.3f, 1.1f, 1.9f}) {
    Pose p0 = rest_pose(*tree), p1 = rest_pose(*tree);
    apply_clip(before, t, p0);
    apply_clip(after, t, p1);
    std::vector<glm::mat4> w0, w1;
    local_to_world(tree->parents, p0.local, w0);
    local_to_world(tree->parents, p1.local, w1);
    const glm::vec3 left = glm::vec3(w0[19][3]);
    EXPECT_TRUE(vec_near(glm::vec3(w1[16][3]), glm::vec3(-left.x, left.y, left.z), 1e-4f)) << t;
  }
}

TEST(TrackTools, OutputsOfEveryAnimatedAssetValidate) {
  if (!fs::exists(ANIM_SOURCE_DIR "/tests/validator/node_modules/gltf-validator"))
    GTEST_FAIL() << "the validator is not installed: run make deps (npm ci in tests/validator)";
  TempDir dir;
  std::vector<fs::path> inputs;
  for (const auto& path : all_shared_assets())
    if (count_of(load_asset(path).json, "animations") > 0) inputs.push_back(path);
  inputs.push_back(ANIM_SOURCE_DIR "/samples/walker.gltf");
  ASSERT_GE(inputs.size(), 15u);
  std::vector<fs::path> outputs;
  int k = 0;
  for (const fs::path& input : inputs) {
    const std::size_t n = count_of(load_asset(input).json, "animations");
    const std::string last = std::to_string(n - 1);
    const std::vector<std::string> steps = {
        "track-concat --anim 0 --then 0 --then " + last + " --gap 0.1",
        "track-concat --anim 0 --then " + last + " --name Joined --mode cycle --weight 2",
        "track-concat --anim 0 --then " + last + " --interleave --prefer first",
        "track-mirror --anim 0",
        "track-mirror --anim 0 --close 0.2 --name Closed",
        "track-mirror --anim 0 --left-right",
        "track-mirror --anim " + last + " --left-right --name Mirrored --plane z",
        "track-copy --from 0 --name Copied",
        "track-copy --from 0 --to " + last + " --joints \"*\" --mode cycle",
    };
    for (const std::string& step : steps) {
      ++k;
      const fs::path out = dir / ("out" + std::to_string(k) + (k % 4 == 0 ? ".gltf" : ".glb"));
      const RunResult r = run(step + " -q " + quoted(input) + " -o " + quoted(out), dir.path());
      EXPECT_EQ(r.exit_code, 0) << step << " " << input << ": " << r.err;
      if (r.exit_code == 0) outputs.push_back(out);
    }
  }
  // --then-file with a .gltf whose buffer sits beside it.
  const fs::path out = dir / "then-file.glb";
  const RunResult r = run("track-concat --anim Walk --then-file " + quoted(asset("Fox/glTF/Fox.gltf")) + ":Run " +
                              quoted(asset("Fox/glTF-Binary/Fox.glb")) + " -o " + quoted(out),
                          dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  outputs.push_back(out);
  EXPECT_TRUE(validates(dir.path(), outputs));
}

TEST(TrackTools, PipesAreDeterministic) {
  TempDir dir;
  stage_inputs(dir);
  const std::string rest =
      " | track-mirror --anim WalkRun --left-right | track-copy --from WalkRun --joints \"b_Tail*\" --to Survey"
      " | track-mirror --anim Survey";
  const RunResult a =
      run("cat fox.glb | track-concat --anim Walk --then Run --name WalkRun" + rest + " > a.glb", dir.path());
  const RunResult b = run("track-concat --anim Walk --then Run --name WalkRun fox.glb" + rest + " > b.glb", dir.path());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // The one warning: the Fox's rest pose is symmetric only to 0.027 units (its hands).
  EXPECT_TRUE(line_count(a.err) == 1 && a.err.find("the largest asymmetry is 0.02683") != std::string::npos) << a.err;
  EXPECT_TRUE(read_file_text(dir / "a.glb") == read_file_text(dir / "b.glb")) << "the same pipe gave different bytes";
  EXPECT_GT(read_file_text(dir / "a.glb").size(), 1000u);
  EXPECT_TRUE(validates(dir.path(), {"a.glb"}));
}

// --joints on anim-retime and track-concat (the paper's section 5.2 works on tracks): the tail's
// tracks change, every other track keeps its key bytes (same accessors), the output validates, and
// a glob that matches nothing is one error line naming it.
TEST(TrackTools, JointsRetimeAndConcatOnlyThoseTracks) {
  TempDir dir;
  stage_inputs(dir);
  const Document fox = load_asset(dir / "fox.glb");
  const Clip walk = *read_clip(fox, 1);
  for (const char* command : {"anim-retime --anim Walk --scale 2 --joints \"b_Tail*\" fox.glb -o out.glb",
                              "track-concat --anim Walk --then Run --joints \"b_Tail*\" fox.glb -o out.glb"}) {
    SCOPED_TRACE(command);
    const RunResult r = run(command, dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const Document out = load_asset(dir / "out.glb");
    const Clip after = *read_clip(out, 1);
    ASSERT_EQ(after.channels.size(), walk.channels.size());
    int changed = 0;
    for (std::size_t c = 0; c < walk.channels.size(); ++c) {
      const Track& a = walk.tracks[walk.channels[c].track];
      const Track& b = after.tracks[after.channels[c].track];
      if (node_name(fox, walk.channels[c].node).rfind("b_Tail", 0) == 0) {
        changed += a.times != b.times;
        continue;
      }
      EXPECT_EQ(a.times, b.times);
      EXPECT_EQ(a.values, b.values);
      // anim-retime edits in place, so an untouched track keeps its very accessors; track-concat
      // replaces the tail's accessors, and the writer drops the old ones and renumbers the rest, so
      // there the equal keys above are what stays.
      if (std::string_view(command).starts_with("anim-retime")) {
        const auto& s0 = fox.json["animations"][1]["samplers"][walk.channels[c].track];
        const auto& s1 = out.json["animations"][1]["samplers"][after.channels[c].track];
        EXPECT_EQ(s0["input"], s1["input"]);
        EXPECT_EQ(s0["output"], s1["output"]);
      }
    }
    EXPECT_EQ(changed, 3);
    EXPECT_EQ(fox.json["animations"][0], out.json["animations"][0]) << "Survey is not touched";
    EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  }
  for (const char* tool : {"anim-retime --scale 2", "track-concat --anim Walk --then Run"}) {
    fs::remove(dir / "out.glb");
    const RunResult r =
        run(std::string(tool) + " --joints \"b_Tail*\" --joints \"b_Wing*\" fox.glb -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << tool;
    const std::string name = std::string(tool).substr(0, std::string(tool).find(' '));
    EXPECT_TRUE(is_error_line(r.err, name, {"fox.glb: /nodes: ", "--joints: no joint matches 'b_Wing*'"})) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
  }
}

TEST(TrackTools, FoxWalkRunCyclePipeline) {
  TempDir dir;
  const RunResult r = run(
      "sh " ANIM_SOURCE_DIR "/pipelines/fox-walk-run-cycle.sh " + quoted(asset("Fox/glTF-Binary/Fox.glb")) + " out.glb",
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));

  const Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  const Document doc = load_asset(dir / "out.glb");
  ASSERT_EQ(count_of(doc.json, "animations"), 4u);
  auto index = find_animation(doc, "WalkRun");
  ASSERT_TRUE(index.has_value());
  auto walk = read_clip(fox, 1), run_clip = read_clip(fox, 2), cycle = read_clip(doc, *index);
  ASSERT_TRUE(walk && run_clip && cycle);
  EXPECT_NEAR(cycle->duration_s(), walk->duration_s() + run_clip->duration_s() + 0.25, 1e-5);
  auto play = read_play_info(doc, *index);
  ASSERT_TRUE(play.has_value() && play->has_value());
  EXPECT_EQ((*play)->mode, PlayMode::kCycle);
  EXPECT_EQ((*play)->weight, 1.0);
  // A cycle: the end pose is the start pose; inside, the walk and then the run play.
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree.has_value());
  auto pose = [&](const Clip& clip, double t) {
    Pose p = rest_pose(*tree);
    apply_clip(clip, static_cast<float>(t), p);
    return p;
  };
  auto same = [](const Pose& a, const Pose& b, float tol) {
    for (std::size_t n = 0; n < a.local.size(); ++n)
      if (!vec_near(a.local[n].translation, b.local[n].translation, tol) ||
          !quat_equal_up_to_sign(a.local[n].rotation, b.local[n].rotation, tol))
        return false;
    return true;
  };
  EXPECT_TRUE(same(pose(*cycle, cycle->end_s()), pose(*cycle, 0.0), 1e-6f));
  EXPECT_TRUE(same(pose(*cycle, 0.3), pose(*walk, 0.3), 1e-4f));
  EXPECT_TRUE(same(pose(*cycle, walk->duration_s() + 0.5), pose(*run_clip, 0.5), 1e-4f));
  // The three clips of the input pass through.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(doc.json["animations"][i]["name"], fox.json["animations"][i]["name"]);
}

// A joint named "Left" followed by a megabyte of text and its partner "Right" and the same text:
// every pair rule is linear in the name (core/glob's star_spans, whose work tests/core counts), so
// this completes and pairs them; it once copied a substring per candidate length (72 s).
TEST(TrackTools, MirrorPairsJointsWithMegabyteNames) {
  TempDir dir;
  const std::string tail(std::size_t{1} << 20, 'x');
  auto j = fixture_json();
  j["nodes"][1]["name"] = "Left" + tail;
  j["nodes"][1]["translation"] = {0.5, 1, 0};
  j["nodes"][0]["children"] = {1, 2};
  j["nodes"].push_back({{"name", "Right" + tail}, {"translation", {-0.5, 1, 0}}});
  write_file_text(dir / "in.gltf", j.dump());
  const RunResult r = run("track-mirror --left-right -v --name M in.gltf -o out.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err.substr(0, 2000);
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
  const Document out = load_asset(dir / "out.glb");
  const auto& animations = out.json["animations"];
  ASSERT_EQ(animations.size(), 2u);
  ASSERT_EQ(animations[1]["name"], "M");
  // The mirrored clip moves the right joint (node 2) with the left joint's rotation track.
  bool right_rotates = false;
  for (const auto& channel : animations[1]["channels"])
    right_rotates = right_rotates || (channel["target"]["node"] == 2 && channel["target"]["path"] == "rotation");
  EXPECT_TRUE(right_rotates) << r.err.substr(0, 2000);
}

}  // namespace
}  // namespace anim::test
