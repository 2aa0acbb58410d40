// Every tool's output, on every shared asset and in every format, passes the Khronos glTF-Validator
// with zero errors (tests/validator/validate.js, run once over all outputs of a test) and holds no
// buffer byte that nothing references (support/dead_bytes.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "generated/build_lists.h"
#include "support/dead_bytes.h"
#include "support/run.h"

namespace anim::test {
namespace {

std::vector<fs::path> shared_assets() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(ANIM_ASSETS_DIR)) {
    const auto ext = e.path().extension();
    if (ext == ".gltf" || ext == ".glb") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string flat_name(const fs::path& asset) {
  std::string s = fs::relative(asset, ANIM_ASSETS_DIR).string();
  std::replace(s.begin(), s.end(), '/', '_');
  return s;
}

using Steps = std::vector<std::pair<std::string, std::string>>;  // {label, tool and options}

// Whether a tool may refuse an asset it cannot edit (no animation, no skin): exit 1, 2 or 4 and no
// output, never a crash.
enum class Refusals { kNone, kAllowed };

struct Outputs {
  std::vector<fs::path> files;
  std::map<std::string, int> per_tool;  // outputs written by each tool
};

// Runs each command on each asset into its own subfolder, in both formats; returns the outputs.
Outputs make_outputs(const TempDir& dir, const std::function<Steps(const fs::path&)>& steps_of, Refusals refusals) {
  Outputs outputs;
  for (const fs::path& asset : shared_assets()) {
    for (const auto& [name, args] : steps_of(asset)) {
      for (const std::string ext : {".glb", ".gltf"}) {
        const fs::path sub = dir / (flat_name(asset) + "." + name + ext.substr(1));
        fs::create_directories(sub);
        const fs::path out = sub / ("out" + ext);
        const RunResult r = run(args + " -q \"" + asset.string() + "\" -o \"" + out.string() + "\"", dir.path());
        if (r.exit_code == 0) {
          outputs.files.push_back(out);
          ++outputs.per_tool[args.substr(0, args.find(' '))];
          continue;
        }
        if (refusals == Refusals::kNone)
          ADD_FAILURE() << args << " " << asset << ": " << r.err;
        else
          EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2 || r.exit_code == 4)
              << args << " " << asset << ": " << r.err;
        EXPECT_FALSE(fs::exists(out)) << args << " " << asset;
      }
    }
  }
  return outputs;
}

Outputs make_outputs(const TempDir& dir, const Steps& steps) {
  return make_outputs(
      dir, [&](const fs::path&) { return steps; }, Refusals::kNone);
}

TEST(Validator, PassThroughOutputsOfEveryAssetHaveZeroErrors) {
  if (!fs::exists(ANIM_SOURCE_DIR "/tests/validator/node_modules/gltf-validator"))
    GTEST_FAIL() << "the validator is not installed: run make deps (npm ci in tests/validator)";
  TempDir dir;
  const auto outputs = make_outputs(dir, {{"retime1", "anim-retime --scale 1"},
                                          {"offset0", "anim-offset --by 0"},
                                          {"embedded", "anim-retime --format embedded"},
                                          {"nodraco", "anim-retime --no-draco"}});
  ASSERT_GT(outputs.files.size(), 100u);
  EXPECT_TRUE(validates(dir.path(), outputs.files));
  EXPECT_TRUE(no_dead_bytes(dir.path(), outputs.files));
}

// "ROOT TIP" of an asset, as tests/golden/outputs.sh picks them (tests/golden/pick_nodes.py).
std::pair<std::string, std::string> root_and_tip(const TempDir& dir, const fs::path& asset) {
  const RunResult r =
      run("python3 " ANIM_SOURCE_DIR "/tests/golden/pick_nodes.py \"" + asset.string() + "\"", dir.path());
  std::istringstream words(r.out);
  std::string root = "0", tip = "0";
  words >> root >> tip;
  return {root, tip};
}

// A row of tests/golden/runs.txt: LABEL TOOL OPTIONS.
struct GoldenRun {
  std::string label, tool, options;
};

std::vector<GoldenRun> golden_runs() {
  std::vector<GoldenRun> runs;
  std::istringstream lines(read_file_text(ANIM_SOURCE_DIR "/tests/golden/runs.txt"));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    GoldenRun r;
    words >> r.label >> r.tool;
    std::getline(words >> std::ws, r.options);
    runs.push_back(r);
  }
  return runs;
}

// `text` with every `$name` replaced by `value`.
std::string substituted(std::string text, const std::string& name, const std::string& value) {
  for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + value.size()))
    text.replace(at, name.size(), value);
  return text;
}

// The tools whose output is not glTF (a JSON or text report, PNG images): the validator has nothing to
// check. anim-retime's runs are PassThroughOutputsOfEveryAssetHaveZeroErrors's. Every other tool of the
// build is validated on its golden runs. anim-import reads BVH: its golden run records that it refuses
// the glTF assets (exit 4), and its outputs are validated by tests/cli/anim_import_test.cpp.
const std::set<std::string> kNotValidatedHere = {"anim-info", "anim-preview", "anim-retime", "anim-import"};

TEST(Validator, EveryBuiltToolHasAGoldenRun) {
  const std::vector<GoldenRun> runs = golden_runs();
  ASSERT_FALSE(kBuiltTools.empty());
  for (const std::string& tool : kBuiltTools)
    EXPECT_TRUE(std::any_of(runs.begin(), runs.end(), [&](const GoldenRun& r) { return r.tool == tool; }))
        << tool << " has no row in tests/golden/runs.txt";
  for (const GoldenRun& r : runs)
    EXPECT_NE(std::find(kBuiltTools.begin(), kBuiltTools.end(), r.tool), kBuiltTools.end())
        << r.label << ": the build makes no tool " << r.tool;
}

// The tools validated on their golden runs: every tool of the build but kNotValidatedHere.
std::vector<std::string> validated_tools() {
  std::vector<std::string> tools;
  for (const std::string& tool : kBuiltTools)
    if (!kNotValidatedHere.count(tool)) tools.push_back(tool);
  return tools;
}

// Each tool, with options that make it edit something (its runs of tests/golden/runs.txt), on every
// shared asset in both formats; the validator runs once over all its outputs. A tool may refuse an
// asset it cannot edit (no animation, no skin: exit 1, 2 or 4, and no output), never crash, and
// every tool writes valid glTF for some assets. One test per tool, so that CTest runs them in parallel.
class EveryToolsEditedOutputs : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryToolsEditedOutputs, HaveZeroErrors) {
  const std::string tool = GetParam();
  TempDir dir;
  std::vector<GoldenRun> runs;
  for (const GoldenRun& r : golden_runs())
    if (r.tool == tool) runs.push_back(r);
  ASSERT_FALSE(runs.empty()) << tool << " has no row in tests/golden/runs.txt";
  const auto steps_of = [&](const fs::path& asset) -> Steps {
    const bool picks = std::any_of(runs.begin(), runs.end(), [](const GoldenRun& r) {
      return r.options.find("$root") != std::string::npos || r.options.find("$tip") != std::string::npos;
    });
    const auto [root, tip] = picks ? root_and_tip(dir, asset) : std::pair<std::string, std::string>{"0", "0"};
    Steps steps;
    for (const GoldenRun& r : runs)
      steps.emplace_back(r.label, r.tool + " " +
                                      substituted(substituted(substituted(r.options, "$root", root), "$tip", tip),
                                                  "$in", asset.string()));
    return steps;
  };
  const Outputs outputs = make_outputs(dir, steps_of, Refusals::kAllowed);
  EXPECT_GT(outputs.per_tool.count(tool) ? outputs.per_tool.at(tool) : 0, 10) << tool << " wrote almost no outputs";
  EXPECT_TRUE(validates(dir.path(), outputs.files));
  EXPECT_TRUE(no_dead_bytes(dir.path(), outputs.files));
}

INSTANTIATE_TEST_SUITE_P(Validator, EveryToolsEditedOutputs, ::testing::ValuesIn(validated_tools()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace anim::test
