// Every tool's output, on every shared asset and in every format, passes the Khronos glTF-Validator
// with zero errors (tests/validator/validate.js, run once over all outputs of a test).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <sstream>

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

// One run of the validator over all outputs.
void expect_valid(const TempDir& dir, const std::vector<fs::path>& outputs) {
  std::string command = "node " ANIM_SOURCE_DIR "/tests/validator/validate.js";
  for (const auto& o : outputs) command += " \"" + o.string() + "\"";
  const RunResult r = run(command, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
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
  expect_valid(dir, outputs.files);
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

// Every tool, with options that make it edit something (the runs of tests/golden/outputs.sh), on
// every shared asset in both formats; the validator runs once over all outputs. A tool may refuse
// an asset it cannot edit (no animation, no skin: exit 1, 2 or 4, and no output), never crash, and
// every tool writes valid glTF for some assets.
TEST(Validator, EveryToolsEditedOutputsHaveZeroErrors) {
  TempDir dir;
  const auto steps_of = [&](const fs::path& asset) -> Steps {
    const auto [root, tip] = root_and_tip(dir, asset);
    return {
        {"fk", "fk-rotate --joint " + root + " --angle 50 --axis 0,1,0"},
        {"fk-model", "fk-rotate --joint " + tip + " --angle 120 --space model --anim 0 --at 0.3"},
        {"ik", "ik-solve --effector " + tip + " --target 0.1,0.2,0.3 --target-space model"},
        {"ik-anim",
         "ik-solve --effector " + tip + " --target 0.1,0.5,0.3 --anim 0 --at 0.2 --order tip-first --chain 2"},
        {"concat", "track-concat --then 0 --gap 0.2"},
        {"interleave", "track-concat --then 0 --interleave --name both"},
        {"copy", "track-copy --from 0 --name copy --joints \"*\""},
        {"mirror", "track-mirror --close 0.3 --name m"},
        {"mirror-lr", "track-mirror --left-right --name lr"},
        {"mix", "anim-mix --layer 0 --duration 1.5"},
        {"bake", "bake-skin"},
        {"bake-t", "bake-skin --anim 0 --time 0.4 --method dqs"},
        {"bake-frames", "bake-skin --anim 0 --frames --fps 10"},
        {"prune", "anim-prune --drop-skins --drop-unused"},
        {"prune-rename", "anim-prune --keep-anim 0 --rename-anim 0=first"},
        {"compress", "anim-compress"},
        {"compress-q", "anim-compress --quantize --tolerance 0.01 --distance 0"},
        {"root", "anim-root --extract --yaw"},
        {"root-in-place", "anim-root --in-place --anim 0"},
        {"clip", "anim-clip --anim 0 --clip a=0:0.5 --keep-take"},
    };
  };
  const Outputs outputs = make_outputs(dir, steps_of, Refusals::kAllowed);
  for (const char* tool : {"fk-rotate", "ik-solve", "track-concat", "track-copy", "track-mirror", "anim-mix",
                           "bake-skin", "anim-prune", "anim-compress", "anim-root", "anim-clip"})
    EXPECT_GT(outputs.per_tool.count(tool) ? outputs.per_tool.at(tool) : 0, 10) << tool << " wrote almost no outputs";
  expect_valid(dir, outputs.files);
}

}  // namespace
}  // namespace anim::test
