// Every tool output, on every shared asset and in every format, passes the Khronos glTF-Validator
// with zero errors (tests/validator/validate.js, run once over all outputs).
#include <gtest/gtest.h>

#include <algorithm>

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

// Runs each command on each asset into its own subfolder; returns the outputs.
std::vector<fs::path> make_outputs(const TempDir& dir, const std::vector<std::pair<std::string, std::string>>& steps) {
  std::vector<fs::path> outputs;
  for (const fs::path& asset : shared_assets()) {
    for (const auto& [name, args] : steps) {
      for (const std::string ext : {".glb", ".gltf"}) {
        const fs::path sub = dir / (flat_name(asset) + "." + name + ext.substr(1));
        fs::create_directories(sub);
        const fs::path out = sub / ("out" + ext);
        const RunResult r = run(args + " -q \"" + asset.string() + "\" -o \"" + out.string() + "\"", dir.path());
        EXPECT_EQ(r.exit_code, 0) << args << " " << asset << ": " << r.err;
        if (r.exit_code == 0) outputs.push_back(out);
      }
    }
  }
  return outputs;
}

TEST(Validator, PassThroughOutputsOfEveryAssetHaveZeroErrors) {
  if (!fs::exists(ANIM_SOURCE_DIR "/tests/validator/node_modules/gltf-validator"))
    GTEST_FAIL() << "the validator is not installed: run make deps (npm ci in tests/validator)";
  TempDir dir;
  const auto outputs = make_outputs(dir, {{"retime1", "anim-retime --scale 1"},
                                          {"offset0", "anim-offset --by 0"},
                                          {"embedded", "anim-retime --format embedded"},
                                          {"nodraco", "anim-retime --no-draco"}});
  ASSERT_GT(outputs.size(), 100u);
  std::string command = "node " ANIM_SOURCE_DIR "/tests/validator/validate.js";
  for (const auto& o : outputs) command += " \"" + o.string() + "\"";
  const RunResult r = run(command, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(Validator, EditedOutputsHaveZeroErrors) {
  TempDir dir;
  const auto outputs = make_outputs(dir, {{"scale2", "anim-retime --scale 2"},
                                          {"fps30", "anim-retime --fps 30"},
                                          {"trim", "anim-retime --trim 0.5:1"},
                                          {"shift", "anim-offset --by 0.5 --offset \"*=0.25\""}});
  ASSERT_GT(outputs.size(), 100u);
  std::string command = "node " ANIM_SOURCE_DIR "/tests/validator/validate.js";
  for (const auto& o : outputs) command += " \"" + o.string() + "\"";
  const RunResult r = run(command, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

}  // namespace
}  // namespace anim::test
