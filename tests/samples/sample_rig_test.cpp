// Checks that make-sample-rig reproduces samples/walker.gltf, samples/walker_take.gltf, samples/mannequin.gltf and
// samples/mocap.bvh byte for byte, make-sample-scene samples/vehicle.gltf, and the facts about the samples that tools,
// demos and anim-retarget rely on.
#include <algorithm>
#include <cmath>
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
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/uri.h"
#include "support/assets.h"
#include "support/near.h"
#include "support/run.h"

namespace anim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kGenerator = ANIM_BIN_DIR "/make-sample-rig";
const char* const kSample = ANIM_SOURCE_DIR "/samples/walker.gltf";
const char* const kMannequin = ANIM_SOURCE_DIR "/samples/mannequin.gltf";

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

json load_json(const fs::path& path) {
  const std::string text = read_bytes(path);
  return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

json load_sample() { return load_json(kSample); }

// Runs the generator (make-sample-rig) with `options` and compares its output with the committed file,
// byte for byte.
void expect_generator_reproduces(const std::string& options, const std::string& committed_path,
                                 const char* generator = kGenerator) {
  ASSERT_TRUE(fs::exists(generator)) << generator << " is missing: build the target of that name";
  // The pid keeps parallel ctest runs from sharing one output file.
  const fs::path out = fs::path(::testing::TempDir()) /
                       (fs::path(committed_path).stem().string() + "_" + std::to_string(::getpid()) + ".gltf");
  const std::string command = std::string("\"") + generator + "\" " + options + "\"" + out.string() + "\"";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string produced = read_bytes(out);
  fs::remove(out);
  const std::string committed = read_bytes(committed_path);
  ASSERT_FALSE(committed.empty()) << committed_path;
  if (produced == committed) return;
  std::size_t at = 0;
  while (at < produced.size() && at < committed.size() && produced[at] == committed[at]) ++at;
  FAIL() << "generated file (" << produced.size() << " bytes) differs from " << committed_path << " ("
         << committed.size() << " bytes) at byte " << at
         << "; if the change is intended, run: " << fs::path(generator).filename().string() << " " << options
         << "samples/" << fs::path(committed_path).filename().string();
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

// ---- The mannequin (make-sample-rig --mannequin): anim-retarget's second character.

TEST(SampleRig, GeneratorReproducesCommittedMannequinByteForByte) {
  expect_generator_reproduces("--mannequin ", kMannequin);
}

// What the mannequin tests read, computed here from the JSON and the buffer rather than by the generator
// or libanim: every node's world matrix (glTF's T * R * S, down from the scene's roots, in double) and
// the skin's inverse bind matrices.
struct Figure {
  json doc;
  std::vector<glm::dmat4> world;
  std::vector<glm::dmat4> inverse_binds;
  std::vector<float> positions;  // the skinned mesh's POSITION, xyz
};

glm::dmat4 local_matrix(const json& node) {
  glm::dvec3 t(0), s(1);
  const json rotation = node.value("rotation", json::array({0.0, 0.0, 0.0, 1.0}));
  glm::dquat r;  // by member: the order of glm::quat's constructor arguments changed between GLM versions
  r.x = rotation[0];
  r.y = rotation[1];
  r.z = rotation[2];
  r.w = rotation[3];
  if (node.contains("translation")) t = {node["translation"][0], node["translation"][1], node["translation"][2]};
  if (node.contains("scale")) s = {node["scale"][0], node["scale"][1], node["scale"][2]};
  return glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r) * glm::scale(glm::dmat4(1.0), s);
}

void place(const json& doc, int node, const glm::dmat4& parent, std::vector<glm::dmat4>& world) {
  world[node] = parent * local_matrix(doc["nodes"][node]);
  for (const json& kid : doc["nodes"][node].value("children", json::array())) place(doc, kid, world[node], world);
}

// The floats of a tightly packed FLOAT accessor.
std::vector<float> floats(const json& doc, const std::vector<std::uint8_t>& buffer, int accessor) {
  const json& a = doc["accessors"][accessor];
  const json& view = doc["bufferViews"][a["bufferView"].get<int>()];
  std::vector<float> out(view["byteLength"].get<std::size_t>() / sizeof(float));
  std::memcpy(out.data(), buffer.data() + view["byteOffset"].get<std::size_t>(), out.size() * sizeof(float));
  return out;
}

Figure load_figure(const char* path) {
  Figure rig;
  rig.doc = load_json(path);
  EXPECT_FALSE(rig.doc.is_discarded()) << path;
  if (rig.doc.is_discarded()) return rig;
  const json& doc = rig.doc;
  rig.world.assign(doc["nodes"].size(), glm::dmat4(1.0));
  for (const json& root : doc["scenes"][doc["scene"].get<int>()]["nodes"]) place(doc, root, glm::dmat4(1.0), rig.world);
  const auto buffer = decode_data_uri(doc["buffers"][0]["uri"].get<std::string>());
  EXPECT_TRUE(buffer.has_value());
  if (!buffer) return rig;
  const std::vector<float> m = floats(doc, *buffer, doc["skins"][0]["inverseBindMatrices"].get<int>());
  for (std::size_t k = 0; k + 16 <= m.size(); k += 16) {
    glm::dmat4 ibm;
    for (int e = 0; e < 16; ++e) ibm[e / 4][e % 4] = m[k + e];  // column-major, as glTF
    rig.inverse_binds.push_back(ibm);
  }
  rig.positions = floats(doc, *buffer, doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>());
  return rig;
}

int node_named(const json& doc, const std::string& name) {
  for (std::size_t n = 0; n < doc["nodes"].size(); ++n)
    if (doc["nodes"][n].value("name", "") == name) return static_cast<int>(n);
  ADD_FAILURE() << "no node " << name;
  return 0;
}

glm::dvec3 world_position(const Figure& rig, const std::string& name) {
  return glm::dvec3(rig.world[node_named(rig.doc, name)][3]);
}

// The bound mesh to world: the skeleton root's world times its inverse bind matrix (glTF ignores the
// skinned mesh node's own transform).
glm::dmat4 mesh_to_world(const Figure& rig) {
  const json& skin = rig.doc["skins"][0];
  const int root = skin["skeleton"].get<int>();
  std::size_t k = 0;
  while (k < skin["joints"].size() && skin["joints"][k].get<int>() != root) ++k;
  EXPECT_LT(k, rig.inverse_binds.size()) << "the skeleton root is not a joint";
  return k < rig.inverse_binds.size() ? rig.world[root] * rig.inverse_binds[k] : glm::dmat4(1.0);
}

const std::vector<std::string> kMixamoBones = {
    "Hips",         "Spine",     "Spine1",          "Spine2",      "Neck",           "Head",          "HeadTop_End",
    "LeftShoulder", "LeftArm",   "LeftForeArm",     "LeftHand",    "LeftHandIndex1", "RightShoulder", "RightArm",
    "RightForeArm", "RightHand", "RightHandIndex1", "LeftUpLeg",   "LeftLeg",        "LeftFoot",      "LeftToeBase",
    "RightUpLeg",   "RightLeg",  "RightFoot",       "RightToeBase"};

TEST(SampleRig, MannequinHasMixamoNamesAndNoAnimation) {
  const json doc = load_json(kMannequin);
  ASSERT_FALSE(doc.is_discarded());
  ASSERT_EQ(doc["skins"].size(), 1u);
  const json& skin = doc["skins"][0];
  std::set<std::string> names;
  for (const json& joint : skin["joints"]) {
    const std::string name = doc["nodes"][joint.get<int>()]["name"];
    EXPECT_EQ(name.rfind("mixamorig:", 0), 0u) << name;
    names.insert(name);
  }
  std::set<std::string> expected;
  for (const std::string& bone : kMixamoBones) expected.insert("mixamorig:" + bone);
  EXPECT_EQ(names, expected);
  EXPECT_EQ(skin["joints"].size(), kMixamoBones.size());
  EXPECT_EQ(doc["nodes"][skin["skeleton"].get<int>()]["name"], "mixamorig:Hips");
  EXPECT_FALSE(doc.contains("animations"));
  EXPECT_EQ(doc["asset"], load_sample()["asset"]);  // the walker's generator and copyright
}

TEST(SampleRig, MannequinArmatureScalesCentimetresToMetres) {
  const Figure rig = load_figure(kMannequin);
  ASSERT_FALSE(rig.inverse_binds.empty());
  const json& doc = rig.doc;
  const int armature = node_named(doc, "Armature");
  const json& node = doc["nodes"][armature];
  ASSERT_TRUE(node.contains("scale"));
  for (const json& s : node["scale"]) EXPECT_NEAR(s.get<double>(), 0.01, 1e-9);
  EXPECT_FALSE(node.contains("rotation") || node.contains("translation") || node.contains("matrix"));
  EXPECT_EQ(node["children"], json::array({node_named(doc, "mixamorig:Hips")}));
  // The Armature and the skinned mesh node (no transform of its own) are the scene's roots.
  const json& roots = doc["scenes"][doc["scene"].get<int>()]["nodes"];
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_EQ(roots[0], armature);
  const json& mesh_node = doc["nodes"][roots[1].get<int>()];
  EXPECT_TRUE(mesh_node.contains("skin") && mesh_node.contains("mesh"));
  EXPECT_FALSE(mesh_node.contains("translation") || mesh_node.contains("rotation") || mesh_node.contains("scale"));
  // Joint translations are in centimetres: Hips stands 118.75 cm up in the Armature, 1.1875 m in the world.
  EXPECT_EQ(doc["nodes"][node_named(doc, "mixamorig:Hips")]["translation"][1], 118.75);
  EXPECT_NEAR(world_position(rig, "mixamorig:Hips").y, 1.1875, test::kPositionTolerance_m);
  // The bound mesh (centimetres too) is scaled into metres, with no turn or move.
  const glm::dmat4 m = mesh_to_world(rig);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], c == r ? (c == 3 ? 1.0 : 0.01) : 0.0, 1e-7) << c << "," << r;
}

// Blender and Mixamo's bone axes: a joint's local +Y points along its bone, so its first child sits on
// its +Y, and the limbs' rest rotations are large turns.
TEST(SampleRig, MannequinBonesPointAlongLocalY) {
  const json doc = load_json(kMannequin);
  ASSERT_FALSE(doc.is_discarded());
  int with_children = 0;
  for (const json& joint : doc["skins"][0]["joints"]) {
    const json& node = doc["nodes"][joint.get<int>()];
    if (!node.contains("children")) continue;
    ++with_children;
    const json& t = doc["nodes"][node["children"][0].get<int>()]["translation"];
    EXPECT_GT(t[1].get<double>(), 1.0) << node["name"];  // centimetres
    EXPECT_NEAR(t[0].get<double>(), 0.0, 1e-6) << node["name"];
    EXPECT_NEAR(t[2].get<double>(), 0.0, 1e-6) << node["name"];
  }
  EXPECT_EQ(with_children, 20);  // 25 joints, 5 end bones
  auto rest_angle_deg = [&](const std::string& name) {
    const json& node = doc["nodes"][node_named(doc, name)];
    const double w = node.contains("rotation") ? node["rotation"][3].get<double>() : 1.0;
    return 2.0 * std::acos(std::min(1.0, std::abs(w))) * 180.0 / 3.14159265358979323846;
  };
  for (const char* side : {"Left", "Right"}) {
    EXPECT_NEAR(rest_angle_deg(std::string("mixamorig:") + side + "Shoulder"), 90.0, 1e-3) << side;
    EXPECT_NEAR(rest_angle_deg(std::string("mixamorig:") + side + "UpLeg"), 180.0, 1e-3) << side;
    EXPECT_GT(rest_angle_deg(std::string("mixamorig:") + side + "Foot"), 30.0) << side;
  }
}

// IBM = inverse of the joint's world bind matrix: anchored by the skeleton root, each joint's
// world rest position is mesh_to_world * IBM^-1.
TEST(SampleRig, MannequinInverseBindsMatchRestPose) {
  const Figure rig = load_figure(kMannequin);
  const json& joints = rig.doc["skins"][0]["joints"];
  ASSERT_EQ(rig.inverse_binds.size(), joints.size());
  const glm::dmat4 mesh = mesh_to_world(rig);
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const glm::dmat4 bound = mesh * glm::inverse(rig.inverse_binds[k]);
    const glm::dvec3 from_ibm(bound[3]);
    const glm::dvec3 from_trs(rig.world[joints[k].get<int>()][3]);
    EXPECT_LT(glm::length(from_ibm - from_trs), test::kPositionTolerance_m)
        << rig.doc["nodes"][joints[k].get<int>()]["name"];
    // The joints' axes agree too (the bound mesh does not turn at rest).
    for (int c = 0; c < 3; ++c)
      EXPECT_LT(glm::length(glm::dvec3(bound[c]) - glm::dvec3(rig.world[joints[k].get<int>()][c])), 1e-7)
          << rig.doc["nodes"][joints[k].get<int>()]["name"] << " axis " << c;
  }
}

TEST(SampleRig, MannequinStandsOnTheGroundFacingZ) {
  const Figure rig = load_figure(kMannequin);
  ASSERT_FALSE(rig.positions.empty());
  const glm::dmat4 mesh = mesh_to_world(rig);
  double lowest = 1e9, highest = -1e9;
  for (std::size_t i = 0; i + 3 <= rig.positions.size(); i += 3) {
    const glm::dvec4 p = mesh * glm::dvec4(rig.positions[i], rig.positions[i + 1], rig.positions[i + 2], 1.0);
    lowest = std::min(lowest, p.y);
    highest = std::max(highest, p.y);
  }
  EXPECT_NEAR(lowest, 0.0, test::kPositionTolerance_m);
  EXPECT_GT(highest - lowest, 1.5);
  EXPECT_LT(highest - lowest, 2.1);
  for (const char* side : {"Left", "Right"}) {
    const std::string s = std::string("mixamorig:") + side;
    const glm::dvec3 ankle = world_position(rig, s + "Foot"), toes = world_position(rig, s + "ToeBase");
    EXPECT_GT(ankle.y, 0.0);
    EXPECT_LT(ankle.y, 0.15);
    EXPECT_GE(toes.y, 0.0);
    EXPECT_LT(toes.y, ankle.y);
    EXPECT_GT(toes.z, ankle.z + 0.05) << side;  // the feet point forward, +Z
    EXPECT_GT(world_position(rig, s + "UpLeg").y, 0.9);
  }
  EXPECT_GT(world_position(rig, "mixamorig:LeftUpLeg").x, 0.05);  // its left is +X
  EXPECT_LT(world_position(rig, "mixamorig:RightUpLeg").x, -0.05);
  EXPECT_GT(world_position(rig, "mixamorig:HeadTop_End").y, 1.5);
}

// The walker's arms hang down, so the mannequin is bound in the other classic pose: a T-pose, arms
// straight out along +X (left) and -X (right).
TEST(SampleRig, MannequinIsInTPoseWhereWalkerArmsHangDown) {
  const Figure walker = load_figure(kSample);
  ASSERT_FALSE(walker.world.empty());
  EXPECT_LT(world_position(walker, "Hand_L").y, world_position(walker, "UpperArm_L").y - 0.4);
  EXPECT_LT(world_position(walker, "Hand_R").y, world_position(walker, "UpperArm_R").y - 0.4);

  const Figure rig = load_figure(kMannequin);
  ASSERT_FALSE(rig.world.empty());
  for (const char* side : {"Left", "Right"}) {
    const double outward = std::string(side) == "Left" ? 1.0 : -1.0;
    const std::string s = std::string("mixamorig:") + side;
    const glm::dvec3 shoulder = world_position(rig, s + "Arm");
    EXPECT_GT(shoulder.y, 1.3);
    double reach = outward * shoulder.x;
    EXPECT_GT(reach, 0.05) << side;
    for (const char* bone : {"ForeArm", "Hand", "HandIndex1"}) {
      const glm::dvec3 p = world_position(rig, s + bone);
      EXPECT_NEAR(p.y, shoulder.y, test::kPositionTolerance_m) << side << bone;
      EXPECT_NEAR(p.z, shoulder.z, test::kPositionTolerance_m) << side << bone;
      EXPECT_GT(outward * p.x, reach + 0.05) << side << bone;
      reach = outward * p.x;
    }
  }
}

// Legs about 1.2 times the walker's, arms about 0.85 times (hip to ankle, shoulder to wrist), and
// another height.
TEST(SampleRig, MannequinProportionsDifferFromWalker) {
  const Figure walker = load_figure(kSample);
  const Figure rig = load_figure(kMannequin);
  ASSERT_FALSE(walker.world.empty() || rig.world.empty());
  auto span = [](const Figure& r, const std::string& from, const std::string& to) {
    return glm::length(world_position(r, to) - world_position(r, from));
  };
  for (const char* side : {"Left", "Right"}) {
    const std::string s = std::string("mixamorig:") + side;
    const std::string w = std::string("_") + side[0];
    const double legs = span(rig, s + "UpLeg", s + "Foot") / span(walker, "UpperLeg" + w, "Foot" + w);
    const double arms = span(rig, s + "Arm", s + "Hand") / span(walker, "UpperArm" + w, "Hand" + w);
    EXPECT_NEAR(legs, 1.2, 0.05) << side;
    EXPECT_NEAR(arms, 0.85, 0.05) << side;
  }
  const json& walker_max =
      walker.doc["accessors"][walker.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()]["max"];
  double highest = 0;
  for (std::size_t i = 1; i < rig.positions.size(); i += 3)
    highest = std::max(highest, (mesh_to_world(rig) * glm::dvec4(0, rig.positions[i], 0, 1)).y);
  EXPECT_GT(std::abs(highest - walker_max[1].get<double>()), 0.05);
}

// The Khronos validator finds no error, and libanim's loader (every tool's input check) takes it.
TEST(SampleRig, MannequinValidates) {
  const test::TempDir dir;
  EXPECT_TRUE(test::validates(dir.path(), {fs::path(kMannequin)}));
  const Document doc = test::load_asset(kMannequin);
  EXPECT_FALSE(doc.json.is_null());
}

// ---- The vehicle scene (make-sample-scene): anim-preview's scene sample (docs/preview.md).

const char* const kSceneGenerator = ANIM_BIN_DIR "/make-sample-scene";
const char* const kVehicle = ANIM_SOURCE_DIR "/samples/vehicle.gltf";

TEST(SampleScene, GeneratorReproducesCommittedVehicleByteForByte) {
  expect_generator_reproduces("", kVehicle, kSceneGenerator);
}

// What the picture relies on: a sky box around everything, a light and a camera far off, wheels
// that turn by distance / radius while the truck drives 4 m, a texture on the wheels; valid glTF.
TEST(SampleScene, TheTruckDrivesItsWheelsRollAndTheSkyEnclosesIt) {
  EXPECT_TRUE(test::validates(fs::path(kVehicle).parent_path(), {"vehicle.gltf"}));
  const json doc = load_json(kVehicle);
  ASSERT_TRUE(doc.is_object());
  std::set<std::string> names;
  for (const auto& node : doc["nodes"]) names.insert(node.value("name", ""));
  for (const char* name :
       {"Truck", "Body", "Cab", "Wheel_FL", "Wheel_FR", "Wheel_RL", "Wheel_RR", "Sky", "Sun", "Camera"})
    EXPECT_TRUE(names.count(name)) << name;
  ASSERT_EQ(doc["animations"].size(), 1u);
  const json& drive = doc["animations"][0];
  EXPECT_EQ(drive["name"], "Drive");
  EXPECT_EQ(drive["channels"].size(), 5u);  // the truck's translation, four wheel rotations
  EXPECT_EQ(doc["textures"].size(), 1u);
  EXPECT_EQ(doc["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
  // The sky's 60 m cube holds the 4 m drive; the camera and the light stand outside the truck's reach.
  const json& sky_positions = doc["accessors"][doc["meshes"][4]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(sky_positions["min"], json::array({-30.0, -30.0, -30.0}));
  EXPECT_EQ(sky_positions["max"], json::array({30.0, 30.0, 30.0}));
  // Rolling without slip: the wheel turns by the distance over its radius (0.4 m), about -Z.
  const auto clip = read_clip(test::load_asset(kVehicle), 0);
  ASSERT_TRUE(clip.has_value());
  const Track& move = clip->tracks[0];
  const Track& roll = clip->tracks[1];
  ASSERT_EQ(move.key_count(), roll.key_count());
  for (std::size_t k = 1; k < roll.key_count(); ++k) {
    const float* q = roll.key_value(k);
    const float* p = roll.key_value(k - 1);
    const double step = 2.0 * std::acos(std::min(1.0, std::abs(double{q[0]} * p[0] + double{q[1]} * p[1] +
                                                               double{q[2]} * p[2] + double{q[3]} * p[3])));
    const double distance = move.key_value(k)[0] - move.key_value(k - 1)[0];
    EXPECT_NEAR(step, distance / 0.4, 1e-5) << k;
    // About -Z (rolling towards +X): the turn from key k - 1 to k, conj(p) q, has z and w of opposite sign.
    const double turn_z = double{p[3]} * q[2] - double{q[3]} * p[2] - (double{p[0]} * q[1] - double{p[1]} * q[0]);
    const double turn_w = double{q[0]} * p[0] + double{q[1]} * p[1] + double{q[2]} * p[2] + double{q[3]} * p[3];
    EXPECT_LT(turn_z * turn_w, 0.0) << k;
  }
}

}  // namespace
}  // namespace anim
