// anim-import of FBX and Collada (through assimp): fixtures made at test time by assimp's exporter from
// the shared CesiumMan, imported back by the tool, compared with the original glTF's world joint
// positions at sampled times; units and axes from the FBX header; the validator; the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kCesiumMan = "CesiumMan/glTF-Binary/CesiumMan.glb";
const std::string kRiggedSimple = "RiggedSimple/glTF-Binary/RiggedSimple.glb";

// assimp's exporter writes key times as if they were seconds (it ignores mTicksPerSecond) and the stack
// name as it is: the times are made seconds and the animation named before writing.
void keys_in_seconds(aiScene& scene) {
  for (unsigned i = 0; i < scene.mNumAnimations; ++i) {
    aiAnimation& a = *scene.mAnimations[i];
    const double tps = a.mTicksPerSecond > 0 ? a.mTicksPerSecond : 1.0;
    a.mName = aiString(i == 0 ? "Walk" : "Take" + std::to_string(i));
    for (unsigned c = 0; c < a.mNumChannels; ++c) {
      aiNodeAnim& ch = *a.mChannels[c];
      for (unsigned k = 0; k < ch.mNumPositionKeys; ++k) ch.mPositionKeys[k].mTime /= tps;
      for (unsigned k = 0; k < ch.mNumRotationKeys; ++k) ch.mRotationKeys[k].mTime /= tps;
      for (unsigned k = 0; k < ch.mNumScalingKeys; ++k) ch.mScalingKeys[k].mTime /= tps;
    }
    a.mDuration /= tps;
    a.mTicksPerSecond = 1.0;
  }
}

// `asset` exported by assimp as `format` ("fbxa", "collada") into `out`; `edit` may rewrite the text.
void export_asset(const std::string& asset_path, const std::string& format, const fs::path& out,
                  const std::function<void(std::string&)>& edit = {}) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(asset(asset_path).string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  auto* writable = const_cast<aiScene*>(scene);
  keys_in_seconds(*writable);
  // The exporter drops the root node's transform (CesiumMan's Z_UP rotation): the root moves under a
  // new identity root.
  if (!scene->mRootNode->mTransformation.IsIdentity()) {
    auto* root = new aiNode("export_root");
    root->mChildren = new aiNode* [1] { writable->mRootNode };
    root->mNumChildren = 1;
    writable->mRootNode->mParent = root;
    writable->mRootNode = root;
  }
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, format, out.string()), AI_SUCCESS) << exporter.GetErrorString();
  if (!edit) return;
  std::string text = read_file_text(out);
  edit(text);
  write_file_text(out, text);
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// Metres, as the FBX header says (assimp writes 1: centimetres, whatever the scene's units).
void in_metres(std::string& text) {
  replace(text, "\"UnitScaleFactor\", \"double\", \"Number\", \"\", 1",
          "\"UnitScaleFactor\", \"double\", \"Number\", \"\", 100");
}

// three.js's text parser reads a property's values only without a space after each comma
// (P: "Lcl Rotation", "Lcl Rotation", "", "A",0,-0,-90), which assimp writes: the same numbers, compacted.
void compact_properties(std::string& text) {
  std::size_t line = 0;
  while (line < text.size()) {
    const std::size_t end = std::min(text.find('\n', line), text.size());
    const std::size_t first = text.find_first_not_of(" \t", line);
    if (first < end && text.compare(first, 3, "P: ") == 0) {
      std::string l = text.substr(line, end - line), out;
      for (std::size_t i = 0; i < l.size(); ++i)
        if (!(l[i] == ' ' && i > 0 && l[i - 1] == ',')) out += l[i];
      text.replace(line, end - line, out);
      line += out.size() + 1;
    } else {
      line = end + 1;
    }
  }
}

// World positions of the named nodes at `t_s` (the document's first animation).
std::map<std::string, glm::dvec3> world_positions(const Document& doc, float t_s) {
  std::map<std::string, glm::dvec3> out;
  const auto tree = read_node_tree(doc);
  const auto clip = read_clip(doc, 0);
  EXPECT_TRUE(tree && clip);
  if (!tree || !clip) return out;
  const ScenePose pose = pose_scene(*tree, &*clip, t_s);
  const auto& nodes = doc.json["nodes"];
  for (std::size_t n = 0; n < nodes.size(); ++n)
    if (nodes[n].contains("name")) out.emplace(nodes[n]["name"].get<std::string>(), glm::dvec3(pose.world[n][3]));
  return out;
}

std::vector<std::string> skin_joint_names(const Document& doc) {
  std::vector<std::string> names;
  for (const auto& j : doc.json["skins"][0]["joints"]) names.push_back(doc.json["nodes"][j.get<int>()]["name"]);
  return names;
}

// The largest distance between the skin joints' world positions of `original` and `imported` (after
// `transform`) over `times`, and the original's size (the largest extent of its joints at rest).
struct Agreement {
  double largest = 0, size = 0;
  std::size_t compared = 0;
};
Agreement compare_joints(const Document& original, const Document& imported, const std::vector<float>& times,
                         const std::function<glm::dvec3(glm::dvec3)>& transform) {
  Agreement a;
  const std::vector<std::string> joints = skin_joint_names(original);
  glm::dvec3 lo(1e30), hi(-1e30);
  for (const float t : times) {
    const auto want = world_positions(original, t);
    const auto got = world_positions(imported, t);
    for (const std::string& name : joints) {
      const auto g = got.find(name);
      EXPECT_NE(g, got.end()) << name;
      if (g == got.end()) continue;
      const glm::dvec3 w = want.at(name);
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
      a.largest = std::max(a.largest, glm::length(transform(w) - g->second));
      ++a.compared;
    }
  }
  a.size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  return a;
}

// At CesiumMan's keys (k / 24 s). Between keys the FBX file means something else where the exporter's
// Euler curves wrap (leg_joint_R_2 between keys 19 and 20): FBX interpolates each Euler angle, and assimp
// samples those curves at the union of their key times, so the swing is in the import (0.94 m at
// 0.8125 s) while the glTF original slerps.
// One warning line on stderr holding every one of `parts`.
::testing::AssertionResult is_warning_line(const std::string& err, const std::vector<std::string>& parts) {
  if (line_count(err) != 1 || err.rfind("anim-import: warning: ", 0) != 0)
    return ::testing::AssertionFailure() << "not one warning line: " << err;
  for (const auto& p : parts)
    if (err.find(p) == std::string::npos) return ::testing::AssertionFailure() << "'" << p << "' missing in: " << err;
  return ::testing::AssertionSuccess();
}

const std::vector<float> kTimes = {0.0F, 6.0F / 24, 12.0F / 24, 19.0F / 24, 20.0F / 24, 30.0F / 24, 45.0F / 24};

Document imported(const TempDir& dir, const std::string& args) {
  const RunResult r = run("anim-import " + args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  return load_asset(dir / "out.glb");
}

TEST(FbxImport, CesiumManThroughAsciiFbxKeepsItsWorldPose) {
  TempDir dir;
  export_asset(kCesiumMan, "fbxa", dir / "man.fbx", in_metres);
  const RunResult r = run("anim-import man.fbx -o out.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  const Document original = load_asset(asset(kCesiumMan));
  const Document out = load_asset(dir / "out.glb");
  const Agreement a = compare_joints(original, out, kTimes, [](glm::dvec3 p) { return p; });
  EXPECT_EQ(a.compared, 19u * kTimes.size());
  EXPECT_LT(a.largest, 1e-4 * a.size) << "size " << a.size;
  std::printf("CesiumMan via FBX: largest %.3g m over %zu joint positions, size %.3g m\n", a.largest, a.compared,
              a.size);
  // The skinned mesh: one mesh, one skin of the 19 joints, the attributes a character needs.
  const auto& json = out.json;
  ASSERT_EQ(json["meshes"].size(), 1u);
  ASSERT_EQ(json["skins"].size(), 1u);
  EXPECT_EQ(json["skins"][0]["joints"].size(), 19u);
  const auto& attributes = json["meshes"][0]["primitives"][0]["attributes"];
  for (const char* a : {"POSITION", "NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0"})
    EXPECT_TRUE(attributes.contains(a)) << a;
  EXPECT_EQ(json["animations"][0]["name"], "Walk");
  // The texture is a file beside the FBX's source (assimp names it "*0" in the glTF it read): the
  // material keeps its factor; the picture is embedded when the file carries it.
  ASSERT_GE(json["materials"].size(), 1u);
  EXPECT_TRUE(json["materials"][0]["pbrMetallicRoughness"].contains("baseColorFactor"));
}

// The skinned vertices' box at `t_s`: each vertex moved by its 4 joints' world x inverse bind matrices.
std::pair<glm::dvec3, glm::dvec3> skinned_box(const Document& doc, float t_s) {
  const auto tree = read_node_tree(doc);
  const auto clip = read_clip(doc, 0);
  const ScenePose pose = pose_scene(*tree, &*clip, t_s);
  const auto& skin = doc.json["skins"][0];
  const auto ibm = read_accessor_floats(doc, skin["inverseBindMatrices"].get<int>());
  const auto& attributes = doc.json["meshes"][0]["primitives"][0]["attributes"];
  const auto positions = read_accessor_floats(doc, attributes["POSITION"].get<int>());
  const auto joints = read_accessor_uints(doc, attributes["JOINTS_0"].get<int>());
  const auto weights = read_accessor_floats(doc, attributes["WEIGHTS_0"].get<int>());
  glm::dvec3 lo(1e30), hi(-1e30);
  for (std::size_t v = 0; v < positions->size() / 3; ++v) {
    glm::dvec3 sum(0.0);
    for (int k = 0; k < 4; ++k) {
      const std::size_t j = (*joints)[v * 4 + k];
      const int node = skin["joints"][j].get<int>();
      glm::dmat4 m;
      for (int e = 0; e < 16; ++e) m[e / 4][e % 4] = (*ibm)[j * 16 + e];
      const glm::dvec4 p((*positions)[v * 3], (*positions)[v * 3 + 1], (*positions)[v * 3 + 2], 1.0);
      sum += static_cast<double>((*weights)[v * 4 + k]) *
             glm::dvec3(glm::dmat4(pose.world[static_cast<std::size_t>(node)]) * m * p);
    }
    lo = glm::min(lo, sum);
    hi = glm::max(hi, sum);
  }
  return {lo, hi};
}

TEST(FbxImport, SkinnedVerticesAndTextureSurvive) {
  TempDir dir;
  export_asset(kCesiumMan, "fbxa", dir / "man.fbx", in_metres);
  const Document out = imported(dir, "man.fbx -o out.glb");
  const Document original = load_asset(asset(kCesiumMan));
  for (const float t : {0.0F, 0.5F, 1.25F}) {
    const auto [lo, hi] = skinned_box(original, t);
    const auto [got_lo, got_hi] = skinned_box(out, t);
    const double size = glm::length(hi - lo);
    EXPECT_LT(glm::length(got_lo - lo), 1e-4 * size) << t;
    EXPECT_LT(glm::length(got_hi - hi), 1e-4 * size) << t;
  }
  // Every triangle kept; the embedded JPEG is the original's bytes, in the buffer.
  const auto& want = original.json["meshes"][0]["primitives"][0];
  const auto& got = out.json["meshes"][0]["primitives"][0];
  EXPECT_EQ(out.json["accessors"][got["indices"].get<int>()]["count"],
            original.json["accessors"][want["indices"].get<int>()]["count"]);
  ASSERT_EQ(out.json["images"].size(), 1u);
  EXPECT_EQ(out.json["images"][0]["mimeType"], "image/jpeg");
  const auto view = [](const Document& d) {
    const auto b = buffer_view_bytes(d, d.json["images"][0]["bufferView"].get<int>());
    return std::string(b.begin(), b.end());
  };
  EXPECT_EQ(view(out), view(original));
  EXPECT_EQ(out.json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
}

// An external texture is read only inside the FBX's folder, and embedded; anything else is one warning.
TEST(FbxImport, ExternalTexturesOnlyInsideTheAssetsFolder) {
  TempDir dir;
  fs::create_directories(dir / "take");
  const std::string jpeg = "CesiumMan/glTF/CesiumMan_img0.jpg";
  export_asset("CesiumMan/glTF/CesiumMan.gltf", "fbxa", dir / "take/man.fbx", in_metres);
  ASSERT_NE(read_file_text(dir / "take/man.fbx").find("RelativeFilename: \"CesiumMan_img0.jpg\""), std::string::npos);
  std::vector<std::string> outputs;
  const auto images = [&](const std::string& args) {
    outputs.push_back("out" + std::to_string(outputs.size()) + ".glb");
    const RunResult r = run("anim-import " + args + " -o " + outputs.back(), dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const Document out = load_asset(dir / outputs.back());
    return std::make_pair(r.err, out.json.value("images", Json::array()).size());
  };
  const auto [missing_err, missing] = images("take/man.fbx");
  EXPECT_EQ(missing, 0u);
  EXPECT_TRUE(is_warning_line(missing_err, {"take/man.fbx", "CesiumMan_img0.jpg", "left out"})) << missing_err;
  fs::copy_file(asset(jpeg), dir / "take/CesiumMan_img0.jpg");
  const auto [beside_err, beside] = images("take/man.fbx");
  EXPECT_EQ(beside, 1u);
  EXPECT_TRUE(beside_err.empty()) << beside_err;
  // The same picture one folder up, named by "../": outside, left out.
  fs::rename(dir / "take/CesiumMan_img0.jpg", dir / "CesiumMan_img0.jpg");
  std::string text = read_file_text(dir / "take/man.fbx");
  for (std::size_t at = 0; (at = text.find("\"CesiumMan_img0.jpg\"", at)) != std::string::npos; at += 4)
    text.replace(at, 20, "\"../CesiumMan_img0.jpg\"");
  write_file_text(dir / "take/up.fbx", text);
  const auto [outside_err, outside] = images("take/up.fbx");
  EXPECT_EQ(outside, 0u);
  EXPECT_TRUE(is_warning_line(outside_err, {"take/up.fbx", "outside the asset's folder"})) << outside_err;
  EXPECT_TRUE(validates(dir.path(), outputs));
}

// anim-import's output `out` against a reference's bone world positions `nodes` ({"<bone>": [[x, y, z] at
// times[0], ...]}, times `metres_per_unit`) at `times`: bone by bone, our node names through `named`;
// the size is the reference's extent.
Agreement reference_agreement(const Document& out, const std::vector<float>& times, const nlohmann::json& nodes,
                              double metres_per_unit, const std::function<std::string(const std::string&)>& named) {
  Agreement a;
  glm::dvec3 lo(1e30), hi(-1e30);
  for (std::size_t i = 0; i < times.size(); ++i) {
    std::map<std::string, glm::dvec3> ours;
    for (const auto& [name, p] : world_positions(out, times[i])) ours.emplace(named(name), p);
    for (const auto& [name, positions] : nodes.items()) {
      const auto& p = positions[i];
      const glm::dvec3 want = metres_per_unit * glm::dvec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      lo = glm::min(lo, want);
      hi = glm::max(hi, want);
      const auto found = ours.find(name);
      EXPECT_NE(found, ours.end()) << name;
      if (found == ours.end()) continue;
      a.largest = std::max(a.largest, glm::length(found->second - want));
      ++a.compared;
    }
  }
  a.size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  return a;
}

// three.js's FBXLoader (tests/reference/threejs_fbx.mjs) on the same file: world bone positions at
// sampled times. RiggedSimple: on CesiumMan, where the exporter's Euler curves wrap past 180 degrees
// (keys 6 and 20), FBXLoader's inserted rotation keys move a bone by up to 4.3 mm (3.6e-3 of the
// size) at those keys while anim-import stays within 6e-6 m of the original glTF there.
// anim-import's output `out` against three.js's FBXLoader on `file` (in `dir`) at `times`: bone by bone,
// three's positions times `metres_per_unit` (FBXLoader applies no unit scale).
Agreement three_js_agreement(const TempDir& dir, const std::string& file, const Document& out,
                             const std::vector<float>& times, double metres_per_unit = 1.0) {
  std::string command = "node " ANIM_SOURCE_DIR "/tests/reference/threejs_fbx.mjs " + file;
  for (const float t : times) command += " " + std::to_string(t);
  const RunResult r = run(command, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  const auto reference = nlohmann::json::parse(r.out);
  EXPECT_EQ(reference["clip"].get<std::string>(),
            out.json["animations"][0]["name"].get<std::string>());  // the stack's name, kept
  // three.js names a bone as PropertyBinding.sanitizeNodeName does: spaces to '_', "[].:/" dropped.
  const auto sanitized = [](const std::string& name) {
    std::string s;
    for (const char c : name)
      if (std::string_view("[].:/").find(c) == std::string_view::npos) s += c == ' ' ? '_' : c;
    return s;
  };
  return reference_agreement(out, times, reference["nodes"], metres_per_unit, sanitized);
}

const std::vector<float> kRiggedSimpleTimes = {0.0F, 0.5F, 1.0F, 1.7F, 2.5F, 3.3F, 4.0F};

TEST(FbxImport, AgreesWithThreeJsFbxLoader) {
  TempDir dir;
  export_asset(kRiggedSimple, "fbxa", dir / "man.fbx", [](std::string& text) {
    in_metres(text);
    compact_properties(text);
  });
  const Document out = imported(dir, "man.fbx -o out.glb");
  EXPECT_EQ(out.json["animations"][0]["name"], "Walk");
  const Agreement a = three_js_agreement(dir, "man.fbx", out, kRiggedSimpleTimes);
  EXPECT_EQ(a.compared, out.json["skins"][0]["joints"].size() * kRiggedSimpleTimes.size());
  EXPECT_LT(a.largest, 1e-4 * a.size) << "size " << a.size;
  std::printf("three.js FBXLoader: largest %.3g m over %zu bone positions, size %.3g m\n", a.largest, a.compared,
              a.size);
}

// The FBX text of RiggedSimple with `lines` inserted into the properties of each of `models`.
void with_properties(std::string& text, const std::vector<std::pair<std::string, std::string>>& models) {
  in_metres(text);
  const std::string inherit = "\t\t\tP: \"InheritType\", \"enum\", \"\", \"\", 1\n";
  for (const auto& [model, lines] : models) {
    const auto at = text.find(inherit, text.find("\"Model::" + model + "\", \"LimbNode\""));
    ASSERT_NE(at, std::string::npos) << model;
    text.insert(at + inherit.size(), lines);
  }
  compact_properties(text);
}

// FBX pre-rotations (Mixamo's rigs have one on most bones), on the static root bone and on the keyed
// one, are folded into the joints (no $AssimpFbx$ helper node), where three.js's FBXLoader (which
// applies them itself) places the bones.
TEST(FbxImport, PreRotationsAreFoldedIntoTheirJoints) {
  TempDir dir;
  export_asset(kRiggedSimple, "fbxa", dir / "pre.fbx", [](std::string& text) {
    with_properties(text, {{"Bone", "\t\t\tP: \"PreRotation\", \"Vector3D\", \"Vector\", \"\", 20, 0, 10\n"},
                           {"Bone.001", "\t\t\tP: \"PreRotation\", \"Vector3D\", \"Vector\", \"\", -30, 0, 0\n"}});
  });
  const Document out = imported(dir, "pre.fbx -o out.glb");
  for (const auto& node : out.json["nodes"])
    EXPECT_EQ(node.value("name", "").find("$AssimpFbx$"), std::string::npos) << node.value("name", "");
  const Agreement a = three_js_agreement(dir, "pre.fbx", out, kRiggedSimpleTimes);
  EXPECT_EQ(a.compared, 2u * kRiggedSimpleTimes.size());
  EXPECT_LT(a.largest, 1e-4 * a.size) << "size " << a.size;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  std::printf("pre-rotations against three.js: largest %.3g m over %zu bone positions, size %.3g m\n", a.largest,
              a.compared, a.size);
}

// Pivots and offsets on the keyed bone: assimp keeps them as helper nodes above it and keys the
// helpers, which anim-import multiplies into the bone at every key. Checked against the FBX SDK's
// formula evaluated here from the glTF the file was made of (its Lcl keys are the glTF's local TRS):
// the bone's origin is T + Roff + Rp + Rpre * R * (Soff - Rp) in its parent's frame (scale 1). (three.js's
// FBXLoader plays keyed translations and rotations without the pivots and offsets, so it is no
// reference here: it is off by the offsets themselves.)
TEST(FbxImport, PivotsOfAKeyedBoneAreFoldedIntoIt) {
  TempDir dir;
  export_asset(kRiggedSimple, "fbxa", dir / "pivot.fbx", [](std::string& text) {
    with_properties(text, {{"Bone.001",
                            "\t\t\tP: \"PreRotation\", \"Vector3D\", \"Vector\", \"\", -30, 0, 0\n"
                            "\t\t\tP: \"RotationPivot\", \"Vector3D\", \"Vector\", \"\", 0, 0.5, 0.25\n"
                            "\t\t\tP: \"RotationOffset\", \"Vector3D\", \"Vector\", \"\", 0.1, 0, 0\n"
                            "\t\t\tP: \"ScalingPivot\", \"Vector3D\", \"Vector\", \"\", 0, 0.2, 0\n"
                            "\t\t\tP: \"ScalingOffset\", \"Vector3D\", \"Vector\", \"\", 0, 0, 0.05\n"}});
  });
  const Document out = imported(dir, "pivot.fbx -o out.glb");
  for (const auto& node : out.json["nodes"])
    EXPECT_EQ(node.value("name", "").find("$AssimpFbx$"), std::string::npos) << node.value("name", "");
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  const Document original = load_asset(asset(kRiggedSimple));
  const auto index = [](const Document& d, const std::string& name) {
    for (std::size_t n = 0; n < d.json["nodes"].size(); ++n)
      if (d.json["nodes"][n].value("name", "") == name) return n;
    return std::size_t{0};
  };
  const glm::dvec3 rotation_offset(0.1, 0, 0), rotation_pivot(0, 0.5, 0.25), scaling_offset(0, 0, 0.05);
  const glm::dmat3 pre = glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(-30.0), glm::dvec3(1, 0, 0)));
  const auto tree = read_node_tree(original);
  const auto clip = read_clip(original, 0);
  // Inside the take (the FBX's stack ends at 2.0 s, where assimp stops reading keys; the glTF's last
  // two keys are later).
  const std::vector<float> times = {0.0F, 0.25F, 0.5F, 1.0F, 1.25F, 1.7F, 1.9F};
  double largest = 0;
  for (const float t : times) {
    const ScenePose pose = pose_scene(*tree, &*clip, t);
    const glm::dmat4 parent(pose.world[index(original, "Bone")]);
    const glm::dmat4 local = glm::inverse(parent) * glm::dmat4(pose.world[index(original, "Bone.001")]);
    const glm::dvec3 origin = glm::dvec3(local[3]) + rotation_offset + rotation_pivot +
                              pre * glm::dmat3(local) * (scaling_offset - rotation_pivot);
    const glm::dvec3 want = glm::dvec3(parent * glm::dvec4(origin, 1.0));
    largest = std::max(largest, glm::length(want - world_positions(out, t).at("Bone.001")));
  }
  // Between keys the folded chain is interpolated key to key, the formula slerps the glTF's rotation.
  const double size = compare_joints(original, original, times, [](glm::dvec3 p) { return p; }).size;
  EXPECT_LT(largest, 1e-4 * size) << "size " << size;
  std::printf("keyed pivots against the FBX formula: largest %.3g m over %zu times, size %.3g m\n", largest,
              times.size(), size);
}

TEST(FbxImport, UnitsAndAxesOfTheHeaderBecomeMetresAndYUp) {
  TempDir dir;
  const Document original = load_asset(asset(kCesiumMan));
  // UnitScaleFactor 1 (centimetres): a hundredth; --scale 100 multiplies it back.
  export_asset(kCesiumMan, "fbxa", dir / "cm.fbx");
  const Agreement cm =
      compare_joints(original, imported(dir, "cm.fbx -o out.glb"), kTimes, [](glm::dvec3 p) { return p * 0.01; });
  EXPECT_LT(cm.largest, 1e-6 * cm.size);
  const Agreement back =
      compare_joints(original, imported(dir, "--scale 100 cm.fbx -o out.glb"), kTimes, [](glm::dvec3 p) { return p; });
  EXPECT_LT(back.largest, 1e-4 * back.size);
  // Z up, front -Y (3ds Max's axes): glTF's (x, y, z) is the file's (x, z, -y).
  export_asset(kCesiumMan, "fbxa", dir / "zup.fbx", [](std::string& text) {
    in_metres(text);
    replace(text, "\"UpAxis\", \"int\", \"Integer\", \"\", 1", "\"UpAxis\", \"int\", \"Integer\", \"\", 2");
    replace(text, "\"FrontAxis\", \"int\", \"Integer\", \"\", 2", "\"FrontAxis\", \"int\", \"Integer\", \"\", 1");
    replace(text, "\"FrontAxisSign\", \"int\", \"Integer\", \"\", 1",
            "\"FrontAxisSign\", \"int\", \"Integer\", \"\", -1");
  });
  const Agreement zup = compare_joints(original, imported(dir, "zup.fbx -o out.glb"), kTimes,
                                       [](glm::dvec3 p) { return glm::dvec3(p.x, p.z, -p.y); });
  EXPECT_LT(zup.largest, 1e-4 * zup.size);
  std::printf("centimetres %.3g m, --scale 100 %.3g m, Z up %.3g m (size %.3g m)\n", cm.largest, back.largest,
              zup.largest, zup.size);
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
}

TEST(FbxImport, ColladaKeepsItsWorldPose) {
  TempDir dir;
  export_asset(kCesiumMan, "collada", dir / "man.dae");
  const Document out = imported(dir, "man.dae -o out.glb");
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  const Agreement a = compare_joints(load_asset(asset(kCesiumMan)), out, kTimes, [](glm::dvec3 p) { return p; });
  EXPECT_LT(a.largest, 1e-4 * a.size);
  EXPECT_EQ(out.json["skins"].size(), 1u);
  std::printf("CesiumMan via Collada: largest %.3g m over %zu joint positions, size %.3g m\n", a.largest, a.compared,
              a.size);
}

// Blender's FBX importer as the reference (Debian's blender 3.4, headless, tests/reference/blender_fbx.py),
// on a binary FBX from a third-party writer: Blender exports CesiumMan (its units, axes and scale 100
// included) and reads the file back, printing every bone's head world position (a bone's head is its
// joint's origin) at every frame of the take in glTF's axes; anim-import reads the same file. Skipped,
// with the reason, where blender is not on PATH or cannot import glTF (it needs numpy), as on CI.
struct BlenderReference {
  nlohmann::json json;
  std::string skipped;  // why there is none
};

BlenderReference blender_reference(const TempDir& dir, const std::string& asset_path, const std::string& fbx) {
  BlenderReference reference;
  if (run("command -v blender", dir.path()).exit_code != 0) {
    reference.skipped =
        "blender is not on PATH: no check against Blender's FBX importer (Debian: apt-get install "
        "blender python3-numpy)";
    return reference;
  }
  const RunResult r =
      run("blender -b --factory-startup --python " ANIM_SOURCE_DIR "/tests/reference/blender_fbx.py -- " +
              asset(asset_path).string() + " " + fbx + " 48",
          dir.path());
  if (r.exit_code == 4) {  // the script's line says why (no numpy, no glTF add-on)
    const auto at = std::min(r.err.find("blender_fbx: error: "), r.err.size());
    reference.skipped = r.err.substr(at, r.err.find('\n', at) - at) + ": no check against Blender's FBX importer";
    return reference;
  }
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Blender's banner shares stdout with the script's one JSON line.
  const auto at = r.out.rfind("\n{");
  if (r.exit_code == 0 && at != std::string::npos) reference.json = nlohmann::json::parse(r.out.substr(at + 1));
  EXPECT_TRUE(reference.json.is_object()) << r.out;
  return reference;
}

TEST(FbxImport, AgreesWithBlendersFbxImporter) {
  TempDir dir;
  const BlenderReference blender = blender_reference(dir, kCesiumMan, "man.fbx");
  if (!blender.skipped.empty()) GTEST_SKIP() << blender.skipped;
  ASSERT_TRUE(blender.json.is_object());
  const Document out = imported(dir, "man.fbx -o out.glb");
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
  ASSERT_EQ(out.json["skins"].size(), 1u);
  EXPECT_EQ(out.json["skins"][0]["joints"].size(), 19u);
  EXPECT_EQ(out.json["images"].size(), 1u);  // the JPEG Blender embedded
  // Blender's frame F is the FBX's time (F - 1) / fps (its importer's anim_offset), where anim-import
  // keys it.
  std::vector<float> times;
  for (const auto& t : blender.json["times"]) times.push_back(t.get<float>());
  ASSERT_EQ(times.size(), 48u);  // every frame of the take: every key, the Euler wraps too
  const Agreement a =
      reference_agreement(out, times, blender.json["bones"], 1.0, [](const std::string& name) { return name; });
  EXPECT_EQ(a.compared, 19u * times.size());
  EXPECT_LT(a.largest, 1e-4 * a.size) << "size " << a.size;
  // Blender's exporter starts the take at the action's first frame, the glTF's first key (1/24 s): the
  // FBX's time t is the original's t + 1/24 s.
  const Document original = load_asset(asset(kCesiumMan));
  const float first_key =
      original.json["accessors"][original.json["animations"][0]["samplers"][0]["input"].get<int>()]["min"][0];
  double shifted = 0;
  for (const float t : times) {
    const auto want = world_positions(original, t + first_key);
    const auto got = world_positions(out, t);
    for (const std::string& name : skin_joint_names(original))
      if (got.count(name)) shifted = std::max(shifted, glm::length(got.at(name) - want.at(name)));
  }
  EXPECT_LT(shifted, 1e-4 * a.size);
  std::printf(
      "Blender's FBX importer: largest %.3g m over %zu bone heads, size %.3g m; the original %.4g s later: %.3g m\n",
      a.largest, a.compared, a.size, first_key, shifted);
  // The same file through three.js's FBXLoader, which reads Blender's numbers as they are: centimetres
  // (UnitScaleFactor 1), Y up.
  const Agreement three = three_js_agreement(dir, "man.fbx", out, times, 0.01);
  EXPECT_EQ(three.compared, 19u * times.size());
  EXPECT_LT(three.largest, 1e-4 * three.size) << "size " << three.size;
  std::printf("three.js FBXLoader on Blender's FBX: largest %.3g m over %zu bone positions, size %.3g m\n",
              three.largest, three.compared, three.size);
}

TEST(FbxImport, RefusalsNameTheFileAndWriteNothing) {
  TempDir dir;
  write_file_text(dir / "broken.fbx", std::string("Kaydara FBX Binary  \0\x1a\0", 23) + std::string(40, '\x7f'));
  write_file_text(dir / "empty.fbx", "; FBX 7.5.0 project file\nFBXHeaderExtension:  {\n\tFBXVersion: 7500\n}\n");
  // 20 000 nodes: past kMaxImportJoints (16 384).
  {
    aiScene scene;
    scene.mRootNode = new aiNode("root");
    const unsigned n = 20000;
    scene.mRootNode->mChildren = new aiNode*[n];
    scene.mRootNode->mNumChildren = n;
    for (unsigned i = 0; i < n; ++i) {
      scene.mRootNode->mChildren[i] = new aiNode("joint" + std::to_string(i));
      scene.mRootNode->mChildren[i]->mParent = scene.mRootNode;
    }
    scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene.mNumMaterials = 1;
    Assimp::Exporter exporter;
    ASSERT_EQ(exporter.Export(&scene, "fbxa", (dir / "many.fbx").string()), AI_SUCCESS) << exporter.GetErrorString();
  }
  // A chain 200 nodes deep: past kMaxImportDepth (128).
  {
    aiScene scene;
    scene.mRootNode = new aiNode("root");
    aiNode* parent = scene.mRootNode;
    for (int i = 0; i < 200; ++i) {
      auto* child = new aiNode("joint" + std::to_string(i));
      child->mParent = parent;
      parent->mChildren = new aiNode* [1] { child };
      parent->mNumChildren = 1;
      parent = child;
    }
    scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene.mNumMaterials = 1;
    Assimp::Exporter exporter;
    ASSERT_EQ(exporter.Export(&scene, "fbxa", (dir / "deep.fbx").string()), AI_SUCCESS) << exporter.GetErrorString();
  }
  expect_refusals({{"anim-import broken.fbx", 1, {"broken.fbx", "assimp"}},
                   {"anim-import deep.fbx", 4, {"deep.fbx", "deeper than 128"}},
                   {"anim-import empty.fbx", 1, {"empty.fbx"}},
                   {"anim-import many.fbx", 4, {"many.fbx", "16384"}}},
                  "anim-import", dir.path());
}

}  // namespace
}  // namespace anim::test
