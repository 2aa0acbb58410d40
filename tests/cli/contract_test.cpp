// The command-line contract of every tool: help, version, usage errors, bad input, atomic output, pipes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>

#include "generated/build_lists.h"
#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kAssets = ANIM_ASSETS_DIR;

// Options that make each tool edit the fixture (support/fixtures.h: nodes Root and Arm, animation
// Turn); bake-skin needs a skin, so it runs on RiggedSimple. A bad input must be refused by each of
// them as by the others. Every tool the build makes (kBuiltTools) needs a row: a tool without one
// fails Contract.EveryBuiltToolHasABaselineRun by name. anim-import reads BVH, not glTF: it runs on
// the sample take (samples/mocap.bvh) and is refused bad BVH instead of bad glTF.
enum class Input { kFixture, kSkinned, kBvh, kHumanoid };
struct ToolRun {
  std::string tool;
  std::string args;
  Input input = Input::kFixture;
};
const std::vector<ToolRun> kToolArgs = {
    {"anim-info", ""},
    {"anim-retime", "--scale 2"},
    {"anim-offset", "--by 0.5"},
    {"anim-mix", "--layer Turn --duration 1"},
    {"track-concat", "--then Turn"},
    {"track-mirror", "--close 0.25"},
    {"track-copy", "--from Turn --name Copy"},
    {"fk-rotate", "--joint Arm --angle 30"},
    {"ik-solve", "--effector Arm --target 0,0.7,0.7"},
    {"bake-skin", "--anim 0 --time 0.2", Input::kSkinned},
    {"anim-prune", "--drop-unused"},
    {"anim-compress", "--quantize"},
    {"anim-preview", "--frames 2"},
    {"anim-root", "--extract"},
    {"anim-clip", "--clip A=0:0.5"},
    {"anim-import", "--scale 0.01", Input::kBvh},
    {"anim-retarget", "--from \"" ANIM_SOURCE_DIR "/samples/walker.gltf:Walk\" --name Walk2", Input::kHumanoid},
};

// The rows of kToolArgs for every built tool, in the build's order (a tool without a row is left
// out here and named by the test below).
std::vector<ToolRun> tool_runs() {
  std::vector<ToolRun> runs;
  for (const std::string& tool : kBuiltTools)
    for (const ToolRun& row : kToolArgs)
      if (row.tool == tool) runs.push_back(row);
  return runs;
}
const std::vector<ToolRun> kToolRuns = tool_runs();
// The runs of the tools that read glTF: the bad glTF inputs below are theirs.
std::vector<ToolRun> gltf_runs() {
  std::vector<ToolRun> runs;
  for (const ToolRun& row : kToolRuns)
    if (row.input != Input::kBvh) runs.push_back(row);
  return runs;
}
const std::vector<ToolRun> kGltfToolRuns = gltf_runs();
const char* const kBvhSample = ANIM_SOURCE_DIR "/samples/mocap.bvh";
// The output a run names: a PNG for the tool that draws one (it refuses another extension), a .glb
// for the rest (anim-info writes its report under that name).
std::string output_of(const std::string& tool) { return tool == "anim-preview" ? "out.png" : "out.glb"; }
// Every program of the project: the parts of the contract that need no input hold for all of them.
const std::vector<std::string>& kEveryTool = kBuiltTools;

TEST(Contract, EveryBuiltToolHasABaselineRun) {
  ASSERT_FALSE(kBuiltTools.empty());
  for (const std::string& tool : kBuiltTools) {
    const bool listed =
        std::any_of(kToolArgs.begin(), kToolArgs.end(), [&](const ToolRun& r) { return r.tool == tool; });
    EXPECT_TRUE(listed)
        << tool
        << " has no row in kToolArgs (tests/cli/contract_test.cpp): add the options that make it edit the fixture";
  }
  for (const ToolRun& row : kToolArgs)
    EXPECT_NE(std::find(kBuiltTools.begin(), kBuiltTools.end(), row.tool), kBuiltTools.end())
        << row.tool << " is in kToolArgs but the build makes no such tool";
}

TEST(Contract, HelpGoesToStdoutWithExitCodesAndExample) {
  TempDir dir;
  for (const auto& tool : kEveryTool) {
    const RunResult r = run(tool + " --help", dir.path());
    EXPECT_EQ(r.exit_code, 0) << tool;
    EXPECT_TRUE(r.err.empty()) << tool << ": " << r.err;
    EXPECT_NE(r.out.find("Exit codes"), std::string::npos) << tool;
    EXPECT_NE(r.out.find("Example:"), std::string::npos) << tool;
    EXPECT_NE(r.out.find("-o,--output"), std::string::npos) << tool;
  }
}

TEST(Contract, VersionNamesToolAndProject) {
  TempDir dir;
  for (const auto& tool : kEveryTool) {
    const RunResult r = run(tool + " --version", dir.path());
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.out, tool + " (anim-tools) " ANIM_VERSION "\n");
  }
}

TEST(Contract, UnknownOptionIsUsageError) {
  TempDir dir;
  for (const auto& tool : kEveryTool) {
    const RunResult r = run(tool + " --no-such-option x.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << tool;
    // Tools with required options name the unknown one all the same.
    EXPECT_TRUE(is_error_line(r.err, tool, {"unknown option --no-such-option", "(see " + tool + " --help)"}));
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(Contract, AMistypedOptionSuggestsTheNearestOne) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const RunResult r = run("anim-retime --scael 2 in.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "anim-retime: error: unknown option --scael (did you mean --scale?)\n");
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  const RunResult required = run("fk-rotate --joit Arm --angle 30 in.gltf -o out.glb", dir.path());
  EXPECT_EQ(required.exit_code, 2);
  EXPECT_EQ(required.err, "fk-rotate: error: unknown option --joit (did you mean --joint?)\n");
  EXPECT_EQ(run("anim-retime --scale 2 in.gltf -o out.glb", dir.path()).exit_code, 0);
}

struct BadValue {
  std::string args;
  std::string mentions;
};

TEST(Contract, InvalidOptionValuesAreUsageErrorsWithNoOutput) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const std::vector<BadValue> retime_cases = {
      {"--scale -1", "--scale"},      {"--scale abc", "--scale"}, {"--scale 0", "--scale"},
      {"--duration 0", "--duration"}, {"--fps 0", "--fps"},       {"--trim 2:1", "--trim"},
      {"--trim x", "--trim"},         {"--trim 0:nan", "--trim"}, {"--scale 2 --duration 1", "--duration"},
      {"--format obj", "--format"},   {"--anim Nope", "Nope"},    {"--anim 7", "7"}};
  for (const auto& c : retime_cases) {
    const RunResult r = run("anim-retime " + c.args + " in.gltf -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-retime", {c.mentions})) << c.args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
  }
  const std::vector<BadValue> offset_cases = {{"--by x", "--by"},          {"--offset Arm", "JOINT=SECONDS"},
                                              {"--offset Arm=abc", "Arm"}, {"--offset Leg=0.5", "Leg"},
                                              {"--by -1", "negative"},     {"--anim Nope", "Nope"}};
  for (const auto& c : offset_cases) {
    const RunResult r = run("anim-offset " + c.args + " in.gltf -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-offset", {c.mentions})) << c.args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
  }
}

struct BadInput {
  std::string name;
  std::string bytes;
  int exit_code;
  std::string pointer;  // expected in the error line ("" for errors before the JSON)
  std::string mentions;
};

std::vector<BadInput> bad_inputs() {
  std::vector<BadInput> cases;
  cases.push_back({"empty", "", 1, "", "empty file"});
  const std::string glb = read_file_text(kAssets + "/RiggedSimple/glTF-Binary/RiggedSimple.glb");
  cases.push_back({"truncated-glb", glb.substr(0, glb.size() / 2), 1, "", "truncated GLB"});
  cases.push_back({"invalid-json", "{\"asset\": {\"version\": \"2.0\"", 1, "", "invalid JSON"});
  cases.push_back({"not-gltf-version", R"({"asset":{"version":"1.0"}})", 4, "/asset/version", "2"});
  {
    auto j = fixture_json();
    j["buffers"][0]["uri"] = "missing.bin";
    cases.push_back({"missing-bin", j.dump(), 3, "/buffers/0/uri", "missing.bin"});
  }
  {
    auto j = fixture_json();
    j["accessors"][1]["count"] = 40;
    cases.push_back({"accessor-outside-buffer", j.dump(), 1, "/accessors/1", "bufferView"});
  }
  {
    FixtureKeys keys;
    keys.times = {0.0f, 0.5f, 0.5f};
    cases.push_back({"times-not-increasing", fixture_text(keys), 1, "/accessors/0", "not greater"});
  }
  {
    FixtureKeys keys;
    keys.rotations[5] = std::numeric_limits<float>::quiet_NaN();
    cases.push_back({"nan-in-key", fixture_text(keys), 1, "/accessors/1", "element 1 component 1 is NaN"});
  }
  {
    auto j = fixture_json();
    j["animations"][0]["channels"][0]["target"]["node"] = 9;
    cases.push_back({"channel-node-out-of-range", j.dump(), 1, "/animations/0/channels/0/target/node", "node"});
  }
  return cases;
}

TEST(Contract, EveryToolsBaselineOptionsSucceed) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const std::string skinned = kAssets + "/RiggedSimple/glTF-Binary/RiggedSimple.glb";
  for (const ToolRun& t : kToolRuns) {
    const std::string input = t.input == Input::kSkinned    ? "\"" + skinned + "\""
                              : t.input == Input::kBvh      ? std::string("\"") + kBvhSample + "\""
                              : t.input == Input::kHumanoid ? std::string("\"" ANIM_SOURCE_DIR "/samples/walker.gltf\"")
                                                            : "in.gltf";
    const RunResult r = run(t.tool + " " + t.args + " " + input + " -o " + output_of(t.tool), dir.path());
    EXPECT_EQ(r.exit_code, 0) << t.tool << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir / output_of(t.tool))) << t.tool;
    fs::remove(dir / output_of(t.tool));
  }
}

// A batch's worker runs one input after another in one process: with -j 1 every input after the
// first runs where others ran before, and must still write what a run of its own writes (outputs
// and -v lines). Besides every tool's baseline run, the options whose values a run function turns
// into lists (where a second run could add to the first's) are given here.
TEST(Contract, ABatchWorkerWritesForEachInputWhatASingleRunWrites) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const std::string skinned = kAssets + "/RiggedSimple/glTF-Binary/RiggedSimple.glb";
  std::vector<ToolRun> runs = kToolRuns;
  runs.push_back({"anim-offset", "--offset Arm=0.1"});
  runs.push_back({"anim-prune", "--rename-anim Turn=T --rename-node Arm=A"});
  runs.push_back({"anim-preview", "--times 0,0.5"});
  runs.push_back({"track-mirror", "--left-right --pair Arm=Root"});
  runs.push_back({"anim-clip", "--clip A=0:0.5 --clip B=0.5:1"});
  for (const ToolRun& t : runs) {
    SCOPED_TRACE(t.tool + " " + t.args);
    const fs::path source = t.input == Input::kSkinned    ? fs::path(skinned)
                            : t.input == Input::kBvh      ? fs::path(kBvhSample)
                            : t.input == Input::kHumanoid ? fs::path(ANIM_SOURCE_DIR "/samples/walker.gltf")
                                                          : dir / "in.gltf";
    fs::remove_all(dir / "batch");
    fs::create_directory(dir / "batch");
    std::string inputs, single_err;
    for (const char* name : {"a", "b", "c"}) {
      const std::string file = name + source.extension().string();
      fs::copy_file(source, dir / file, fs::copy_options::overwrite_existing);
      inputs += " " + file;
      fs::remove_all(dir / name);
      fs::create_directory(dir / name);
      const RunResult single = run(t.tool + " " + t.args + " -v " + file + " -o " + name + "/", dir.path());
      ASSERT_EQ(single.exit_code, 0) << single.err;
      single_err += single.err;
    }
    const RunResult batch = run(t.tool + " " + t.args + " -v -j 1" + inputs + " -o batch/", dir.path());
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    EXPECT_EQ(batch.err, single_err);
    for (const char* name : {"a", "b", "c"})
      for (const auto& entry : fs::directory_iterator(dir / name)) {
        const fs::path written = dir / "batch" / entry.path().filename();
        EXPECT_EQ(read_file_text(written), read_file_text(entry.path())) << written;
      }
  }
}

TEST(Contract, BadInputGivesOneErrorLineNamingInputAndPointerAndNoOutput) {
  TempDir dir;
  for (const BadInput& c : bad_inputs()) {
    const std::string file = c.name + ".gltf";
    write_file_text(dir / file, c.bytes);
    for (const ToolRun& t : kGltfToolRuns) {
      const std::string& tool = t.tool;
      const RunResult r = run(tool + " " + t.args + " " + file + " -o " + output_of(tool), dir.path());
      EXPECT_EQ(r.exit_code, c.exit_code) << tool << " " << c.name << ": " << r.err;
      std::vector<std::string> parts{file + ": ", c.mentions};
      if (!c.pointer.empty()) parts.push_back(": " + c.pointer + ": ");
      EXPECT_TRUE(is_error_line(r.err, tool, parts)) << tool << " " << c.name;
      EXPECT_FALSE(fs::exists(dir / output_of(tool))) << tool << " " << c.name;
      EXPECT_TRUE(r.out.empty());
      // The same through stdin: the error names <stdin>.
      const RunResult piped = run(tool + " " + t.args + " -q", dir.path(), c.bytes);
      EXPECT_EQ(piped.exit_code, c.exit_code) << tool << " " << c.name;
      // An empty stdin is what a failed earlier stage leaves: it says so.
      const std::string piped_mentions =
          c.name == std::string("empty") ? "no input on stdin (did the previous stage fail?)" : c.mentions;
      EXPECT_TRUE(is_error_line(piped.err, tool, {"<stdin>: ", piped_mentions})) << tool << " " << c.name;
      EXPECT_TRUE(piped.out.empty());
    }
  }
}

// The same contract for a tool whose input is BVH: one error line naming the input and the line,
// the exit code of the table, no output; through stdin too; hostile bytes escaped.
TEST(Contract, BvhInputToolsRefuseBadInputWithOneLineNamingTheLine) {
  TempDir dir;
  const std::string head = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\n";
  const std::vector<BadInput> cases = {
      {"empty", "", 1, "", "empty file"},
      {"truncated", head + "Frames: 3\nFrame Time: 0.1\n1.000 2.000\n3.000 4.000\n", 1, "line 12", "ends after 2"},
      {"values", head + "Frames: 1\nFrame Time: 0.1\n1 2 3\n", 1, "line 10", "frame 0 has 3 values"},
      {"nan", head + "Frames: 1\nFrame Time: 0.1\n1 nan\n", 1, "line 10", "not a finite number"},
      {"gltf", fixture_text(), 4, "", "not a BVH, FBX or Collada file"},
      {"hostile", std::string("HIERARCHY\n\x82\xff\x1b[2J\x07 x\n"), 1, "line 2", "\\x82"},
  };
  for (const ToolRun& t : kToolRuns) {
    if (t.input != Input::kBvh) continue;
    for (const BadInput& c : cases) {
      const std::string file = c.name + ".bvh";
      write_file_text(dir / file, c.bytes);
      const RunResult r = run(t.tool + " " + t.args + " " + file + " -o out.glb", dir.path());
      EXPECT_EQ(r.exit_code, c.exit_code) << t.tool << " " << c.name << ": " << r.err;
      std::vector<std::string> parts{file + ": ", c.mentions};
      if (!c.pointer.empty()) parts.push_back(": " + c.pointer + ": ");
      EXPECT_TRUE(is_error_line(r.err, t.tool, parts)) << t.tool << " " << c.name << ": " << r.err;
      for (std::size_t i = 0; i + 1 < r.err.size(); ++i)
        EXPECT_TRUE(r.err[i] >= 0x20 && r.err[i] < 0x7F) << t.tool << " " << c.name << ": byte " << i;
      EXPECT_FALSE(fs::exists(dir / "out.glb")) << t.tool << " " << c.name;
      EXPECT_TRUE(r.out.empty());
      const RunResult piped = run(t.tool + " " + t.args + " -q", dir.path(), c.bytes);
      EXPECT_EQ(piped.exit_code, c.exit_code) << t.tool << " " << c.name;
      const std::string piped_mentions =
          c.name == std::string("empty") ? "no input on stdin (did the previous stage fail?)" : c.mentions;
      EXPECT_TRUE(is_error_line(piped.err, t.tool, {"<stdin>: ", piped_mentions})) << t.tool << " " << c.name;
      EXPECT_TRUE(piped.out.empty());
    }
  }
}

TEST(Contract, MissingInputFileIsIoError) {
  TempDir dir;
  const RunResult r = run("anim-retime --scale 2 nothing-here.glb -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_TRUE(is_error_line(r.err, "anim-retime", {"nothing-here.glb"}));
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(Contract, InputLargerThanAGlbCanDeclareIsRefusedBeforeItIsRead) {
  TempDir dir;
  {
    // A sparse file: its size is what is refused, so nothing of it is read or allocated.
    std::ofstream big(dir / "big.glb", std::ios::binary);
    big.seekp(static_cast<std::streamoff>(std::uint64_t{4} << 30));
    big.put('x');
  }
  const RunResult r = run("anim-info big.glb -o out.json", dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(
      is_error_line(r.err, "anim-info", {"big.glb", "holds 4294967297 bytes, more than 4294967296 (kMaxInputBytes"}));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(Contract, FailedRunLeavesInputUntouchedEvenWhenOutputNamesIt) {
  FixtureKeys keys;
  keys.times = {0.0f, 0.5f, 0.5f};
  const std::string broken_gltf = fixture_text(keys);
  const std::string broken_bvh =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1 2\n";
  for (const ToolRun& t : kToolRuns) {
    TempDir dir;
    const bool bvh = t.input == Input::kBvh;
    const std::string file = bvh ? "in.bvh" : "in.gltf";
    const std::string& broken = bvh ? broken_bvh : broken_gltf;
    write_file_text(dir / file, broken);
    const RunResult r =
        run(t.tool + " " + t.args + " " + file + " -o " + file + (bvh ? " --format glb" : ""), dir.path());
    // An image is never written under a glTF name: refused before the input is read.
    const bool image = output_of(t.tool) == "out.png";
    EXPECT_EQ(r.exit_code, image ? 2 : 1) << t.tool << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, t.tool,
                              image ? std::vector<std::string>{"'in.gltf' names another format"}
                              : bvh ? std::vector<std::string>{"in.bvh: ", ": line 10: ", "frame 0 has 2 values"}
                                    : std::vector<std::string>{"in.gltf: ", ": /accessors/0: ", "not greater"}))
        << t.tool << ": " << r.err;
    EXPECT_EQ(read_file_text(dir / file), broken) << t.tool;
    // Nothing but the input is left in the folder (no temporary files).
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) files += e.path().filename().string()[0] != '.';
    EXPECT_EQ(files, 1) << t.tool;
  }
}

TEST(Contract, OutputMayReplaceItsInput) {
  TempDir dir;
  write_file_text(dir / "in.glb", read_file_text(kAssets + "/RiggedSimple/glTF-Binary/RiggedSimple.glb"));
  ASSERT_EQ(run("anim-retime --scale 2 in.glb -o in.glb", dir.path()).exit_code, 0);
  const RunResult info = run("anim-info in.glb", dir.path());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto summary = nlohmann::json::parse(info.out);
  EXPECT_NEAR(summary["animations"][0]["end_s"].get<double>(), 2 * 2.0833333, 1e-4);
}

TEST(Contract, SameInputAndArgumentsGiveIdenticalBytes) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF/CesiumMan.gltf";
  for (const std::string args : {"anim-retime --scale 1.5", "anim-retime --fps 24", "anim-offset --by 0.25"}) {
    ASSERT_EQ(run(args + " " + in + " -o a.glb", dir.path()).exit_code, 0);
    ASSERT_EQ(run(args + " " + in + " -o b.gltf", dir.path()).exit_code, 0);
    ASSERT_EQ(
        run("cat " + in + " | " + args + " --base-dir " + kAssets + "/CesiumMan/glTF > c.glb", dir.path()).exit_code,
        0);
    const std::string a = read_file_text(dir / "a.glb");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, read_file_text(dir / "c.glb")) << args;
    ASSERT_EQ(run(args + " " + in + " -o a2.glb", dir.path()).exit_code, 0);
    ASSERT_EQ(run(args + " " + in + " -o b2.gltf", dir.path()).exit_code, 0);
    EXPECT_EQ(a, read_file_text(dir / "a2.glb")) << args;
    // The .gltf text names its own .bin, so b and b2 differ only in that name.
    std::string b2 = read_file_text(dir / "b2.gltf");
    const auto at = b2.find("b2.bin");
    ASSERT_NE(at, std::string::npos);
    b2.replace(at, 6, "b.bin");
    EXPECT_EQ(read_file_text(dir / "b.gltf"), b2) << args;
    EXPECT_EQ(read_file_text(dir / "b.bin"), read_file_text(dir / "b2.bin")) << args;
  }
}

TEST(Contract, PipeGivesTheSameResultAsFiles) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  const RunResult piped = run("cat " + in + " | anim-retime --scale 2 | anim-offset --by 0.5 | anim-info", dir.path());
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  ASSERT_EQ(run("anim-retime --scale 2 " + in + " -o a.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-offset --by 0.5 a.glb -o b.glb", dir.path()).exit_code, 0);
  // Read from stdin too, so that the reports name the same input ("<stdin>") and compare byte for byte.
  const RunResult files = run("anim-info < b.glb", dir.path());
  ASSERT_EQ(files.exit_code, 0) << files.err;
  EXPECT_EQ(piped.out, files.out);
  const auto summary = nlohmann::json::parse(piped.out);
  EXPECT_NEAR(summary["animations"][0]["start_s"].get<double>(), 2 * 0.041666668 + 0.5, 1e-5);
  EXPECT_NEAR(summary["animations"][0]["end_s"].get<double>(), 2 * 2.0 + 0.5, 1e-5);
}

TEST(Contract, ClosedDownstreamPipeEndsQuietlyWithNonZeroCode) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  write_file_text(dir / "pipe.sh",
                  "anim-retime --scale 2 " + in + " | head -c 16 > /dev/null\necho \"${PIPESTATUS[0]}\"\n");
  const RunResult r = run("bash pipe.sh", dir.path());
  EXPECT_EQ(r.out, "3\n");
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Contract, WritesGlbIntoAPipe) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const RunResult r = run("anim-retime --scale 2 in.gltf | head -c 4", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "glTF");
}

TEST(Contract, FormatFollowsExtensionAndOption) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  ASSERT_EQ(run("anim-retime --scale 2 in.gltf -o a.glb", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "a.glb").substr(0, 4), "glTF");
  ASSERT_EQ(run("anim-retime --scale 2 in.gltf -o b.gltf", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "b.gltf").front(), '{');
  EXPECT_TRUE(fs::exists(dir / "b.bin"));
  ASSERT_EQ(run("anim-retime --scale 2 in.gltf --format embedded -o c.gltf", dir.path()).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "c.bin"));
  EXPECT_NE(read_file_text(dir / "c.gltf").find("data:application/octet-stream;base64,"), std::string::npos);
  const RunResult stdout_gltf = run("anim-retime --format gltf in.gltf", dir.path());
  EXPECT_EQ(stdout_gltf.exit_code, 2);
  EXPECT_TRUE(is_error_line(stdout_gltf.err, "anim-retime", {"--format embedded"}));
  const RunResult embedded = run("anim-retime --format embedded in.gltf", dir.path());
  EXPECT_EQ(embedded.exit_code, 0);
  EXPECT_EQ(embedded.out.front(), '{');
}

// Every byte of an error line is printable UTF-8: nlohmann's "last read: '\x82'" and the names in
// a hostile file are escaped, so a log or terminal never receives raw bytes or control sequences.
TEST(Contract, ErrorLinesOnRandomBytesAreEscaped) {
  TempDir dir;
  std::string noise = "\x82\xff\x1b[2J\x00\x01\x80\xfe";
  noise += std::string("\x9b\x07\x0b\x7f\xc3(", 6);
  write_file_text(dir / "noise.glb", noise);
  for (const ToolRun& t : kGltfToolRuns) {
    const std::string& tool = t.tool;
    const RunResult r = run(tool + " " + t.args + " noise.glb -o " + output_of(tool), dir.path());
    EXPECT_EQ(r.exit_code, 1) << tool << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, tool, {"noise.glb: ", "invalid JSON", "\\x82"})) << r.err;
    for (std::size_t i = 0; i + 1 < r.err.size(); ++i) {
      const auto c = static_cast<unsigned char>(r.err[i]);
      EXPECT_TRUE(c >= 0x20 && c < 0x7F) << tool << ": byte " << static_cast<int>(c) << " at " << i << " in " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / output_of(tool)));
    EXPECT_EQ(read_file_text(dir / "noise.glb"), noise);
  }
  // A name with a terminal escape in a warning or error is escaped the same way.
  auto j = fixture_json();
  j["animations"][0]["name"] = "Turn\x1b]0;pwned\x07";
  write_file_text(dir / "named.gltf", j.dump());
  const RunResult named = run("anim-retime --anim Nope named.gltf -o out.glb", dir.path());
  EXPECT_EQ(named.exit_code, 2);
  EXPECT_EQ(named.err.find('\x1b'), std::string::npos) << named.err;
  EXPECT_EQ(named.err.find('\x07'), std::string::npos) << named.err;
}

// Numbers are decimal and present, for every numeric option of every tool: CLI11 alone takes '' as
// the default, 0x10 as 16 and 010 as 8.
TEST(Contract, NumericOptionsTakeOnlyDecimalNumbers) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  struct Case {
    std::string tool, args, option;
  };
  const std::vector<Case> cases = {
      {"fk-rotate", "--joint Arm --angle \"\"", "--angle"},
      {"fk-rotate", "--joint Arm --angle 0x10", "--angle"},
      {"fk-rotate", "--joint Arm --angle inf", "--angle"},
      {"fk-rotate", "--joint Arm --angle nan", "--angle"},
      {"fk-rotate", "--joint Arm --angle \" 5\"", "--angle"},
      {"fk-rotate", "--joint Arm --angle 5 --keys 0x4", "--keys"},
      {"fk-rotate", "--joint Arm --angle 5 --axis 0x1,0,0", "--axis"},
      {"anim-retime", "--scale \"\"", "--scale"},
      {"anim-retime", "--scale 0x2", "--scale"},
      {"anim-retime", "--fps 1e999", "--fps"},
      {"anim-retime", "--trim 0x0:1", "--trim"},
      {"anim-offset", "--by \"\"", "--by"},
      {"anim-offset", "--offset Arm=0x1", "--offset"},
      {"anim-mix", "--layer Turn --duration 0x1", "--duration"},
      {"ik-solve", "--effector Arm --target 1,2,3 --clamp \"\"", "--clamp"},
      {"ik-solve", "--effector Arm --target \" 1,2,3\"", "--target"},
      {"bake-skin", "--threads 0x2", "--threads"},
      {"bake-skin", "--draco-speed 1.5", "--draco-speed"},
      {"track-concat", "--then Turn --gap \"\"", "--gap"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.tool + " " + c.args + " in.gltf -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.tool << " " << c.args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, c.tool, {c.option})) << c.tool << " " << c.args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.tool << " " << c.args;
  }
  // Decimal numbers still work, leading zeros included.
  const RunResult ok = run("fk-rotate --joint Arm --angle 045.0 --keys 03 in.gltf -o out.glb", dir.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(Contract, WarningsCanBeSilenced) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const RunResult loud = run("anim-retime in.gltf -o a.glb", dir.path());
  EXPECT_EQ(loud.exit_code, 0);
  EXPECT_NE(loud.err.find("anim-retime: warning: in.gltf: "), std::string::npos) << loud.err;
  const RunResult quiet = run("anim-retime -q in.gltf -o b.glb", dir.path());
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

}  // namespace
}  // namespace anim::test
