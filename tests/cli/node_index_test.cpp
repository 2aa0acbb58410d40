// Models without node names (Khronos' BrainStem has none): every tool option that names a joint or
// node takes a node index too, messages call such a node `node 7`, and an index past the last node
// is a usage error.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "libanim/gltf/animation_io.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";

// The sample rig with every node's name removed (Hand_L is node 8, LowerArm_L node 7).
fs::path unnamed_walker(const TempDir& dir) {
  auto j = nlohmann::ordered_json::parse(read_file_text(kWalker));
  for (auto& node : j["nodes"]) node.erase("name");
  write_file_text(dir / "unnamed.gltf", j.dump());
  return dir / "unnamed.gltf";
}

// Nodes the channels of the file's last animation target.
std::vector<int> last_animation_nodes(const fs::path& file) {
  const Document doc = load_asset(file);
  std::vector<int> nodes;
  for (const auto& c : doc.json["animations"].back()["channels"]) nodes.push_back(c["target"]["node"].get<int>());
  return nodes;
}

TEST(NodeIndex, EveryJointOptionTakesAnIndexOnAModelWithoutNames) {
  TempDir dir;
  unnamed_walker(dir);
  const RunResult ik =
      run("ik-solve --effector 8 --target 0.45,1.2,0.25 --report r.json unnamed.gltf -o ik.glb", dir.path());
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  EXPECT_EQ(ik.err, "");
  const auto report = nlohmann::json::parse(read_file_text(dir / "r.json"));
  EXPECT_EQ(report["reached"], true);
  EXPECT_EQ(report["effector_node"], 8);
  EXPECT_EQ(report["chain_nodes"], nlohmann::json({6, 7}));
  EXPECT_EQ(load_asset(dir / "ik.glb").json["animations"].back()["name"], "IK node 8");

  const RunResult moving =
      run("ik-solve --effector 8 --target-node 12 --anim 0 unnamed.gltf -o moving.glb", dir.path());
  EXPECT_EQ(moving.exit_code, 0) << moving.err;

  const RunResult fk = run("fk-rotate -v --joint 7 --angle 30 unnamed.gltf -o fk.glb", dir.path());
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  EXPECT_NE(fk.err.find("fk-rotate: added 'FK node 7' (#2) from the rest pose: node 7 turns 30 deg"), std::string::npos)
      << fk.err;
  EXPECT_EQ(last_animation_nodes(dir / "fk.glb"), std::vector<int>{7});

  const RunResult copy =
      run("track-copy --from 0 --joints 7 --joints 6 --name Arm unnamed.gltf -o copy.glb", dir.path());
  ASSERT_EQ(copy.exit_code, 0) << copy.err;
  EXPECT_EQ(last_animation_nodes(dir / "copy.glb"), (std::vector<int>{6, 7}));

  const RunResult offset = run("anim-offset --anim 0 --offset 7=0.2 unnamed.gltf -o offset.glb", dir.path());
  ASSERT_EQ(offset.exit_code, 0) << offset.err;
  const Document shifted = load_asset(dir / "offset.glb");
  auto clip = read_clip(shifted, 0);
  ASSERT_TRUE(clip.has_value());
  for (const Channel& c : clip->channels)
    EXPECT_FLOAT_EQ(clip->tracks[c.track].start_s(), c.node == 7 ? 0.2f : 0.0f) << "node " << c.node;

  const RunResult mix =
      run("anim-mix --duration 1 --layer 0:cycle --layer 1:action,joints=10 unnamed.gltf -o mix.glb", dir.path());
  EXPECT_EQ(mix.exit_code, 0) << mix.err;
}

TEST(NodeIndex, WarningsNameAnUnnamedNodeByIndex) {
  TempDir dir;
  unnamed_walker(dir);
  const RunResult r = run("ik-solve --effector 8 --chain 2 --target 3,1.4,0 unnamed.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  for (const char* words :
       {"ik-solve: warning: unnamed.gltf: the effector node 8 stops", "with a chain of 2 bones (node 6 > node 7)"})
    EXPECT_NE(r.err.find(words), std::string::npos) << words << "\n" << r.err;
  EXPECT_EQ(r.err.find("''"), std::string::npos) << r.err;
}

TEST(NodeIndex, AnIndexPastTheLastNodeIsAUsageError) {
  TempDir dir;
  const fs::path in = unnamed_walker(dir);
  const std::string before = read_file_text(in);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"ik-solve --effector 20 --target 0,1,0",
       "/nodes: --effector: no node named '20' (and 20 is not a node index: 20 nodes)"},
      {"ik-solve --effector 8 --target-node 99 --anim 0",
       "--target-node: no node named '99' (and 99 is not a node index: 20 nodes)"},
      {"fk-rotate --joint 20 --angle 10", "/nodes: --joint: no node named '20' (and 20 is not a node index: 20 nodes)"},
      {"track-copy --from 0 --joints 20 --name X",
       "/nodes: --joints: no joint matches '20' (and 20 is not a node index: 20 nodes)"},
      {"anim-offset --offset 20=0.1", "/nodes: --offset: no joint matches '20' (and 20 is not a node index: 20 nodes)"},
      {"anim-mix --duration 1 --layer 0:cycle,joints=20",
       "no joint matches '20' (and 20 is not a node index: 20 nodes)"},
  };
  for (const auto& [args, words] : cases) {
    const RunResult r = run(args + " unnamed.gltf -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(is_error_line(r.err, args.substr(0, args.find(' ')), {"unnamed.gltf: ", words})) << args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << args;
    EXPECT_EQ(read_file_text(in), before) << args;
  }
}

}  // namespace
}  // namespace anim::test
