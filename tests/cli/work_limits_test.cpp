// The stated work limits through the built tools: an option or an input that asks for absurd work
// (keys past kMaxKeysPerTrack, times beyond float32, a megabyte name against a many-star glob) gives
// one error line with the estimate, the documented exit code, no output or temp file, the input
// untouched; and bounded work that is not absurd still succeeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "libanim/core/limits.h"
#include "support/hostile_clips.h"
#include "support/run.h"

namespace anim::test {
namespace {

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `command` in a folder holding only `input.gltf` (the given JSON) and checks the refusal:
// exit code, one error line holding every part, nothing written beside the input, input unchanged.
void expect_refused(const std::string& command, const nlohmann::ordered_json& input, int exit_code,
                    const std::string& tool, const std::vector<std::string>& parts) {
  TempDir dir;
  const std::string text = input.dump();
  write_file_text(dir / "input.gltf", text);
  const RunResult r = run(command + " input.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, exit_code) << command << "\n" << r.err;
  EXPECT_TRUE(is_error_line(r.err, tool, parts)) << command;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"input.gltf"}) << command;
  EXPECT_EQ(read_file_text(dir / "input.gltf"), text);
}

const nlohmann::ordered_json& one_second_clip() {
  static const nlohmann::ordered_json j = clip_with_times({0.0f, 0.5f, 1.0f});
  return j;
}

TEST(WorkLimits, RetimeRefusesAnAbsurdFps) {
  expect_refused("anim-retime --fps 1e9", one_second_clip(), 2, "anim-retime",
                 {"input.gltf: /animations/0: ",
                  "--fps 1e9 over 1 s would write 1e9 keys per track; at most 4194304 (kMaxKeysPerTrack)"});
}

TEST(WorkLimits, RetimeRefusesAScaleBeyondFloatTimes) {
  expect_refused("anim-retime --scale 1e39", one_second_clip(), 2, "anim-retime",
                 {"--scale 1e39 takes the last key (at 1 s) to 1e39 s", "beyond the range of glTF key times"});
}

TEST(WorkLimits, RetimeRefusesKeyTimesSpanning3e38Seconds) {
  expect_refused("anim-retime --fps 30", huge_span_clip(), 4, "anim-retime",
                 {"input.gltf: /animations/0: ", "--fps 30 over 3e38 s would write 9e39 keys per track"});
}

TEST(WorkLimits, MixRefusesAnAbsurdDuration) {
  expect_refused("anim-mix --layer Turn --duration 1e9", one_second_clip(), 2, "anim-mix",
                 {"--duration 1e9 s at --fps 30 would write 3e10 keys per track; at most 4194304 (kMaxKeysPerTrack)"});
}

TEST(WorkLimits, MixRefusesAClipThatLoopsWithoutBound) {
  expect_refused("anim-mix --layer Turn --duration 2", tiny_period_clip(), 4, "anim-mix",
                 {"input.gltf: /animations/0: ", "loops of 2e-30 s) would write 1e31 keys per track"});
}

TEST(WorkLimits, MixBakesOnlyTheRequestedRangeOfA3e38SecondClip) {
  TempDir dir;
  write_file_text(dir / "input.gltf", huge_span_clip().dump());
  const RunResult r = run("anim-mix -v --layer Turn --duration 2 input.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("61 keys per track"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
}

TEST(WorkLimits, ConcatRefusesKeyTimesThatOverflowFloat) {
  expect_refused("track-concat --then 0", huge_span_clip(), 4, "track-concat",
                 {"input.gltf: /animations/0: ", "the end of part 2 ('Turn') at 6e38 s is beyond the range"});
}

TEST(WorkLimits, ConcatRefusesAGapBeyondFloatTimes) {
  expect_refused("track-concat --then 0 --gap 1e39", one_second_clip(), 2, "track-concat",
                 {"(with --gap 1e39 s) is beyond the range of glTF key times"});
}

// A node named by a megabyte of 'a' against a glob of 64 stars: a backtracking matcher does not end.
nlohmann::ordered_json megabyte_name_clip() {
  nlohmann::ordered_json j = one_second_clip();
  j["nodes"][1]["name"] = std::string(1 << 20, 'a');
  return j;
}

std::string many_stars(const std::string& last) {
  std::string glob;
  for (int i = 0; i < 64; ++i) glob += "*a";
  return glob + last;
}

TEST(WorkLimits, GlobOnAMegabyteNameEnds) {
  expect_refused("anim-mix --layer \"Turn,joints=" + many_stars("*b") + "\" --duration 1", megabyte_name_clip(), 2,
                 "anim-mix", {"no ", many_stars("*b")});
  TempDir dir;
  write_file_text(dir / "input.gltf", megabyte_name_clip().dump());
  const RunResult r =
      run("anim-mix --layer \"Turn,joints=" + many_stars("*") + "\" --duration 1 input.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err.substr(0, 400);
}

TEST(WorkLimits, HelpStatesTheLimitsThatAreEnforced) {
  TempDir dir;
  for (const std::string tool : {"anim-retime", "anim-mix", "track-concat"}) {
    const RunResult r = run(tool + " --help", dir.path());
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find(std::to_string(kMaxKeysPerTrack)), std::string::npos) << tool;
    EXPECT_NE(r.out.find(std::to_string(kMaxTotalKeys)), std::string::npos) << tool;
  }
}

}  // namespace
}  // namespace anim::test
