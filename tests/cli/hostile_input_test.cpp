// Hostile and malformed inputs through the built tools: each gives one error line
// `tool: error: INPUT: /pointer: message`, the documented exit code, no output file, the input untouched.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

using Json = nlohmann::ordered_json;

const std::string kRigged = ANIM_ASSETS_DIR "/RiggedSimple/glTF-Embedded/RiggedSimple.gltf";

struct Case {
  std::string tool_args;  // the command before INPUT, e.g. "anim-retime --scale 2"
  int exit_code;
  std::vector<std::string> parts;  // fragments of the error line after "INPUT: "
};

// Writes `text` as in.gltf, runs each case on it with -o out.glb, and checks the contract.
void expect_refused(const std::string& text, const std::vector<Case>& cases) {
  TempDir dir;
  write_file_text(dir / "in.gltf", text);
  for (const Case& c : cases) {
    const RunResult r = run(c.tool_args + " in.gltf -o out.glb", dir.path());
    const std::string tool = c.tool_args.substr(0, c.tool_args.find(' '));
    EXPECT_EQ(r.exit_code, c.exit_code) << c.tool_args << ": " << r.err;
    std::vector<std::string> parts{"in.gltf: "};
    parts.insert(parts.end(), c.parts.begin(), c.parts.end());
    EXPECT_TRUE(is_error_line(r.err, tool, parts)) << c.tool_args;
    EXPECT_TRUE(r.out.empty()) << c.tool_args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.tool_args;
    EXPECT_EQ(read_file_text(dir / "in.gltf"), text) << c.tool_args;
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
    EXPECT_EQ(files, 1u) << c.tool_args << ": a temporary file was left";
  }
}

// The same refusal from every tool that reads an animated file (they all load through parse_document).
std::vector<Case> every_tool(int exit_code, const std::vector<std::string>& parts) {
  std::vector<Case> cases;
  for (const char* tool :
       {"anim-retime --scale 2", "anim-info", "anim-offset --by 1", "track-copy --from Turn --name T2",
        "anim-mix --duration 1 --layer Turn:cycle", "track-mirror --anim Turn", "bake-skin"})
    cases.push_back({tool, exit_code, parts});
  return cases;
}

Json rigged() {
  std::ifstream in(kRigged);
  return Json::parse(in);
}

TEST(HostileInput, AnimationNameThatIsANumber) {
  Json j = fixture_json();
  j["animations"][0]["name"] = 5;
  expect_refused(j.dump(), every_tool(1, {"/animations/0/name: ", "'name' must be a string, not a number"}));
}

TEST(HostileInput, SamplerInterpolationThatIsANumber) {
  Json j = fixture_json();
  j["animations"][0]["samplers"][0]["interpolation"] = 7;
  expect_refused(j.dump(),
                 every_tool(1, {"/animations/0/samplers/0/interpolation: ", "must be a string, not a number"}));
}

TEST(HostileInput, NodeWeightsHoldingAString) {
  Json j = fixture_json();
  j["nodes"][1]["weights"] = {0.5, "x"};
  expect_refused(j.dump(), every_tool(1, {"/nodes/1/weights/1: ", "must be a number, not a string"}));
}

TEST(HostileInput, BakeSkinWithAMeshAttributeAccessorPastTheEnd) {
  Json j = rigged();
  const std::size_t accessors = j["accessors"].size();
  j["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = accessors + 7;
  expect_refused(
      j.dump(),
      {{"bake-skin",
        1,
        {"/meshes/0/primitives/0/attributes/JOINTS_0: ", "JOINTS_0 names accessor " + std::to_string(accessors + 7) +
                                                             ", but the file has " + std::to_string(accessors)}},
       {"anim-retime --scale 2", 1, {"/meshes/0/primitives/0/attributes/JOINTS_0: "}}});
}

TEST(HostileInput, BakeSkinWithInverseBindMatricesPastTheEnd) {
  Json j = rigged();
  const std::size_t accessors = j["accessors"].size();
  j["skins"][0]["inverseBindMatrices"] = accessors;
  expect_refused(j.dump(), {{"bake-skin",
                             1,
                             {"/skins/0/inverseBindMatrices: ",
                              "'inverseBindMatrices' " + std::to_string(accessors) + " is out of range"}}});
}

TEST(HostileInput, HundredThousandNestedArrays) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string text = R"({"asset":{"version":"2.0"},"extras":)" + deep + "}";
  expect_refused(text, every_tool(1, {"JSON nests deeper than 128 arrays and objects"}));
}

TEST(HostileInput, ImplicitAccessorMemoryBomb) {
  // Accessors without a bufferView read as zeros: 1.5 kB of JSON that used to allocate gigabytes.
  Json j = fixture_json();
  for (int i = 0; i < 12; ++i)
    j["accessors"].push_back(Json{{"componentType", 5126}, {"count", 100000000}, {"type", "MAT4"}});
  expect_refused(j.dump(), every_tool(4, {"/accessors/3/count: ", "accessors without a bufferView would decode to",
                                          "(kMaxDecodedBytes)"}));
}

TEST(HostileInput, UnsortedSparseIndices) {
  // Sparse indices 2 then 0 on the translation output: applied and written back before.
  Json j = fixture_json();
  std::string bin;
  const std::uint8_t indices[4] = {2, 0, 0, 0};
  const float values[6] = {5, 5, 5, 6, 6, 6};
  bin.append(reinterpret_cast<const char*>(indices), 4);
  bin.append(reinterpret_cast<const char*>(values), sizeof values);
  j["buffers"].push_back(
      Json{{"byteLength", bin.size()},
           {"uri", make_data_uri("application/octet-stream",
                                 std::span(reinterpret_cast<const std::uint8_t*>(bin.data()), bin.size()))}});
  j["bufferViews"].push_back(Json{{"buffer", 1}, {"byteLength", 2}});
  j["bufferViews"].push_back(Json{{"buffer", 1}, {"byteOffset", 4}, {"byteLength", 24}});
  j["accessors"][2]["sparse"] = {
      {"count", 2}, {"indices", {{"bufferView", 3}, {"componentType", 5121}}}, {"values", {{"bufferView", 4}}}};
  expect_refused(j.dump(),
                 every_tool(1, {"/accessors/2/sparse/indices: ", "strictly increasing: index 1 is 0 after 2"}));
}

TEST(HostileInput, CycleInNodeChildren) {
  Json j = fixture_json();
  j["nodes"][1]["children"] = {0};
  j["scenes"][0]["nodes"] = Json::array();
  expect_refused(j.dump(), every_tool(1, {"/nodes/0: ", "the node hierarchy has a cycle through node 0"}));
}

TEST(HostileInput, ALongNodeChainLoads) {
  // 100 000 nodes, each the only child of the one before, under the fixture's Arm: the cycle check
  // is linear now (it walked every chain to its root before). No timing assertion: it must work.
  Json j = fixture_json();
  constexpr std::size_t kChain = 100000;
  j["nodes"][1]["children"] = {2};
  for (std::size_t i = 0; i < kChain; ++i)
    j["nodes"].push_back(i + 1 < kChain ? Json{{"children", {i + 3}}} : Json::object());
  TempDir dir;
  write_file_text(dir / "chain.gltf", j.dump());
  const RunResult info = run("anim-info chain.gltf", dir.path());
  EXPECT_EQ(info.exit_code, 0) << info.err;
  const RunResult retime = run("anim-retime -q --scale 2 chain.gltf -o out.gltf", dir.path());
  EXPECT_EQ(retime.exit_code, 0) << retime.err;
  EXPECT_TRUE(fs::exists(dir / "out.gltf"));
}

}  // namespace
}  // namespace anim::test
