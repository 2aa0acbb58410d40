// Checks that make-sample-rig reproduces samples/walker.gltf, samples/walker_take.gltf and samples/mocap.bvh byte for
// byte, and the facts about the sample that tools and demos rely on.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "libanim/gltf/uri.h"

namespace anim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kGenerator = ANIM_BIN_DIR "/make-sample-rig";
const char* const kSample = ANIM_SOURCE_DIR "/samples/walker.gltf";

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

json load_json(const fs::path& path) {
  const std::string text = read_bytes(path);
  return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

json load_sample() { return load_json(kSample); }

// Runs make-sample-rig with `options` and compares its output with the committed file, byte for byte.
void expect_generator_reproduces(const std::string& options, const std::string& committed_path) {
  ASSERT_TRUE(fs::exists(kGenerator)) << kGenerator << " is missing: build the make-sample-rig target";
  // The pid keeps parallel ctest runs from sharing one output file.
  const fs::path out = fs::path(::testing::TempDir()) /
                       (fs::path(committed_path).stem().string() + "_" + std::to_string(::getpid()) + ".gltf");
  const std::string command = std::string("\"") + kGenerator + "\" " + options + "\"" + out.string() + "\"";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string produced = read_bytes(out);
  fs::remove(out);
  const std::string committed = read_bytes(committed_path);
  ASSERT_FALSE(committed.empty()) << committed_path;
  if (produced == committed) return;
  std::size_t at = 0;
  while (at < produced.size() && at < committed.size() && produced[at] == committed[at]) ++at;
  FAIL() << "generated file (" << produced.size() << " bytes) differs from " << committed_path << " ("
         << committed.size() << " bytes) at byte " << at << "; if the change is intended, run: make-sample-rig "
         << options << "samples/" << fs::path(committed_path).filename().string();
}

TEST(SampleRig, GeneratorReproducesCommittedFileByteForByte) { expect_generator_reproduces("", kSample); }

// The take (make-sample-rig --take) is shipped too.
TEST(SampleRig, GeneratorReproducesCommittedTakeByteForByte) {
  expect_generator_reproduces("--take ", ANIM_SOURCE_DIR "/samples/walker_take.gltf");
  const json doc = load_json(ANIM_SOURCE_DIR "/samples/walker_take.gltf");
  ASSERT_FALSE(doc.is_discarded());
  ASSERT_EQ(doc["animations"].size(), 1u);
  EXPECT_EQ(doc["animations"][0]["name"], "Take");
  EXPECT_EQ(doc["accessors"][doc["animations"][0]["samplers"][0]["input"].get<int>()]["max"][0], 5.5);
}

// The motion-capture take (make-sample-rig --bvh) is shipped too: anim-import's example and demo.
TEST(SampleRig, GeneratorReproducesCommittedBvhTakeByteForByte) {
  expect_generator_reproduces("--bvh ", ANIM_SOURCE_DIR "/samples/mocap.bvh");
  const std::string text = read_bytes(ANIM_SOURCE_DIR "/samples/mocap.bvh");
  EXPECT_EQ(text.rfind("HIERARCHY\nROOT Hips\n", 0), 0u);
  EXPECT_NE(text.find("\nMOTION\nFrames: 90\nFrame Time: 0.0333333333\n"), std::string::npos);
}

TEST(SampleRig, HasNineteenNamedJointsRootedAtHips) {
  const json doc = load_sample();
  ASSERT_FALSE(doc.is_discarded());
  ASSERT_EQ(doc["skins"].size(), 1u);
  const json& skin = doc["skins"][0];
  ASSERT_EQ(skin["joints"].size(), 19u);

  std::set<std::string> names;
  for (const json& joint : skin["joints"]) names.insert(doc["nodes"][joint.get<int>()]["name"].get<std::string>());
  const std::set<std::string> expected = {"Hips",       "Spine",      "Chest",      "Neck",       "Head",
                                          "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",     "Shoulder_R",
                                          "UpperArm_R", "LowerArm_R", "Hand_R",     "UpperLeg_L", "LowerLeg_L",
                                          "Foot_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(doc["nodes"][skin["skeleton"].get<int>()]["name"].get<std::string>(), "Hips");

  // glTF best practice: the skinned mesh node is a scene root beside the skeleton, not under it.
  const json& roots = doc["scenes"][doc["scene"].get<int>()]["nodes"];
  int skinned_roots = 0;
  for (const json& root : roots)
    if (doc["nodes"][root.get<int>()].contains("skin")) ++skinned_roots;
  EXPECT_EQ(skinned_roots, 1);
}

TEST(SampleRig, HasWalkLoopAndWaveAction) {
  const json doc = load_sample();
  ASSERT_FALSE(doc.is_discarded());
  ASSERT_EQ(doc["animations"].size(), 2u);
  EXPECT_EQ(doc["animations"][0]["name"].get<std::string>(), "Walk");
  EXPECT_EQ(doc["animations"][1]["name"].get<std::string>(), "Wave");

  auto duration_s = [&](const json& animation) {
    double end = 0;
    for (const json& sampler : animation["samplers"])
      end = std::max(end, doc["accessors"][sampler["input"].get<int>()]["max"][0].get<double>());
    return end;
  };
  EXPECT_EQ(duration_s(doc["animations"][0]), 1.0);
  EXPECT_EQ(duration_s(doc["animations"][1]), 1.5);
}

TEST(SampleRig, UsesEveryInterpolation) {
  const json doc = load_sample();
  ASSERT_FALSE(doc.is_discarded());
  std::set<std::string> used;
  for (const json& animation : doc["animations"])
    for (const json& sampler : animation["samplers"]) used.insert(sampler.value("interpolation", "LINEAR"));
  EXPECT_EQ(used, (std::set<std::string>{"CUBICSPLINE", "LINEAR", "STEP"}));
}

// A loop whose last key is not bit-identical to its first pops once per cycle.
TEST(SampleRig, WalkLastKeyEqualsFirstKey) {
  const json doc = load_sample();
  ASSERT_FALSE(doc.is_discarded());
  const auto buffer = decode_data_uri(doc["buffers"][0]["uri"].get<std::string>());
  ASSERT_TRUE(buffer.has_value());
  ASSERT_EQ(buffer->size(), doc["buffers"][0]["byteLength"].get<std::size_t>());

  const json& walk = doc["animations"][0];
  ASSERT_FALSE(walk["samplers"].empty());
  for (const json& sampler : walk["samplers"]) {
    ASSERT_EQ(sampler["interpolation"].get<std::string>(), "LINEAR");
    const json& accessor = doc["accessors"][sampler["output"].get<int>()];
    const json& view = doc["bufferViews"][accessor["bufferView"].get<int>()];
    const std::size_t count = accessor["count"].get<std::size_t>();
    const std::size_t element = view["byteLength"].get<std::size_t>() / count;  // tightly packed floats
    const std::uint8_t* begin = buffer->data() + view["byteOffset"].get<std::size_t>();
    EXPECT_EQ(count, 25u) << accessor["name"];
    EXPECT_EQ(std::memcmp(begin, begin + (count - 1) * element, element), 0) << accessor["name"];
  }
}

}  // namespace
}  // namespace anim
