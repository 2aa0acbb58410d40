// Document-level anim-retarget: the identity, other bone axes and names (CesiumMan with every joint's
// frame turned at random), other rest poses and proportions (the walker onto the mannequin), and the
// refusals.
#include "libanim/ops/retarget.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>

#include <glm/gtc/quaternion.hpp>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/gltf/skinned_primitive.h"
#include "libanim/ik/two_bone.h"
#include "libanim/ops/common.h"
#include "support/assets.h"

namespace anim::test {
namespace {

const char* const kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";
const char* const kMannequin = ANIM_SOURCE_DIR "/samples/mannequin.gltf";

std::vector<float> key_instants(const Clip& clip) {
  std::vector<float> keys;
  for (const Track& t : clip.tracks) keys.insert(keys.end(), t.times.begin(), t.times.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

glm::vec3 position(const ScenePose& pose, int node) { return glm::vec3(pose.world[static_cast<std::size_t>(node)][3]); }

// The largest distance between joint a[j] of `a` playing clip ca and joint b[j] of `b` playing cb.
double joint_difference(const Document& a, const Clip& ca, const std::vector<int>& ja, const Document& b,
                        const Clip& cb, const std::vector<int>& jb, const std::vector<float>& times) {
  const NodeTree ta = *read_node_tree(a), tb = *read_node_tree(b);
  double worst = 0;
  for (const float t : times) {
    const ScenePose pa = pose_scene(ta, &ca, t), pb = pose_scene(tb, &cb, t);
    for (std::size_t j = 0; j < ja.size(); ++j)
      worst = std::max(worst, static_cast<double>(glm::length(position(pa, ja[j]) - position(pb, jb[j]))));
  }
  return worst;
}

// The largest difference between the skinning matrices (joint world matrix times inverse bind) of
// two rigs playing their clips: rotation columns as they are, translations over the model's size.
double skinning_difference(const Document& a, const Clip& ca, const SkinBinding& sa, const Document& b, const Clip& cb,
                           const SkinBinding& sb, const std::vector<float>& times, double size) {
  const NodeTree ta = *read_node_tree(a), tb = *read_node_tree(b);
  double worst = 0;
  for (const float t : times) {
    const ScenePose pa = pose_scene(ta, &ca, t), pb = pose_scene(tb, &cb, t);
    for (std::size_t j = 0; j < sa.joints.size(); ++j) {
      const glm::mat4 ma = pa.world[static_cast<std::size_t>(sa.joints[j])] * sa.inverse_binds[j];
      const glm::mat4 mb = pb.world[static_cast<std::size_t>(sb.joints[j])] * sb.inverse_binds[j];
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, glm::length(glm::vec3(ma[c]) - glm::vec3(mb[c])) / (c == 3 ? size : 1.0));
    }
  }
  return worst;
}

RetargetOptions from(const Document& source, const std::string& animation, const std::string& name = {}) {
  RetargetOptions o;
  o.sources.push_back({&source, "'source'", animation});
  o.name = name;
  return o;
}

// Every key time of the clip and the float time just before each (where a STEP track still holds).
std::vector<float> keys_and_just_before(const Clip& clip) {
  std::vector<float> out = key_instants(clip);
  const std::size_t n = out.size();
  for (std::size_t k = 1; k < n; ++k) out.push_back(std::nextafter(out[k], 0.0f));
  return out;
}

TEST(Retarget, OntoItsOwnSkeletonEveryJointKeepsItsWorldPose) {
  // The walker's Wave has a CUBICSPLINE, a STEP and LINEAR tracks; CesiumMan's clip stretches bones.
  const std::vector<std::pair<std::string, int>> clips = {
      {kWalker, 0}, {kWalker, 1}, {asset("CesiumMan/glTF-Binary/CesiumMan.glb").string(), 0}};
  for (const auto& [path, index] : clips) {
    const Document source = load_asset(path);
    Document doc = load_asset(path);
    auto report = retarget(doc, from(source, std::to_string(index), "again"));
    ASSERT_TRUE(report) << path << ": " << report.error().message;
    ASSERT_EQ(report->animations.size(), 1u);
    EXPECT_TRUE(report->sources[0].all_translations) << path;
    const SkinBinding skin = *read_skin_binding(doc, 0);
    const Clip original = *read_clip(source, index), copy = *read_clip(doc, report->animations[0].index);
    const double size = model_size(doc, *read_node_tree(doc));
    const std::vector<float> times = keys_and_just_before(original);
    EXPECT_LE(joint_difference(source, original, skin.joints, doc, copy, skin.joints, times), 1e-6 * size) << path;
    EXPECT_LE(skinning_difference(source, original, skin, doc, copy, skin, times, size), 1e-5) << path << " " << index;
    EXPECT_EQ(copy.name, "again");
  }
}

// CesiumMan with every joint's rest frame turned by a random rotation (children's translations,
// inverse bind matrices and the clip compensated, so mesh and world pose are unchanged), its joints
// renamed to names no scheme knows and its animation removed.
Document turned_cesium_man(std::mt19937& rng, std::vector<glm::quat>& turns) {
  Document doc = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  const NodeTree tree = *read_node_tree(doc);
  const SkinBinding skin = *read_skin_binding(doc, 0);
  std::normal_distribution<float> n(0.0f, 1.0f);
  turns.assign(tree.parents.size(), glm::quat(1, 0, 0, 0));
  for (const int j : skin.joints)
    turns[static_cast<std::size_t>(j)] = glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
  for (std::size_t k = 0; k < tree.parents.size(); ++k) {
    const int p = tree.parents[k];
    const glm::quat parent = p >= 0 ? turns[static_cast<std::size_t>(p)] : glm::quat(1, 0, 0, 0);
    const Transform& t = tree.local[k];
    const glm::quat r = glm::normalize(glm::inverse(parent) * t.rotation * turns[k]);
    const glm::vec3 v = glm::inverse(parent) * t.translation;
    Json& node = doc.json["nodes"][k];
    node.erase("matrix");
    node["rotation"] = {r.x, r.y, r.z, r.w};
    node["translation"] = {v.x, v.y, v.z};
    if (node.contains("scale")) node["scale"] = {t.scale.x, t.scale.y, t.scale.z};
  }
  std::vector<float> ibm;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    const glm::mat4 m =
        glm::mat4_cast(glm::inverse(turns[static_cast<std::size_t>(skin.joints[j])])) * skin.inverse_binds[j];
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm.push_back(m[c][r]);
  }
  doc.json["skins"][0]["inverseBindMatrices"] = add_float_accessor(doc, ibm, "MAT4", false);
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    doc.json["nodes"][skin.joints[j]]["name"] = "bone" + std::to_string((j * 7) % skin.joints.size());
  doc.json.erase("animations");
  return doc;
}

TEST(Retarget, OtherBoneAxesAndNamesGiveTheSameWorldJointPositions) {
  std::mt19937 rng(2024);
  std::vector<glm::quat> turns;
  const Document source = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  Document doc = turned_cesium_man(rng, turns);
  auto report = retarget(doc, from(source, ""));
  ASSERT_TRUE(report) << report.error().message;
  for (const RetargetReport::Pair& p : report->sources[0].map) EXPECT_EQ(p.target, p.source) << p.target_name;
  const SkinBinding turned = *read_skin_binding(doc, 0), plain = *read_skin_binding(source, 0);
  const Clip original = *read_clip(source, 0), moved = *read_clip(doc, report->animations[0].index);
  const double size = model_size(doc, *read_node_tree(doc));
  EXPECT_LE(joint_difference(source, original, plain.joints, doc, moved, turned.joints, key_instants(original)),
            1e-5 * size);
  EXPECT_LE(skinning_difference(source, original, plain, doc, moved, turned, key_instants(original), size), 1e-5);
  // The test can fail: the source's local rotations copied onto the turned rig move the joints as
  // before but turn their frames, so the mesh is skinned wrong (by up to 180 degrees).
  Clip local_copy = original;
  EXPECT_GT(skinning_difference(source, original, plain, doc, local_copy, turned, key_instants(original), size), 0.1);
}

// The angle between the segment from node a to node b in two poses (degrees).
double segment_angle_deg(const ScenePose& x, int xa, int xb, const ScenePose& y, int ya, int yb) {
  const glm::vec3 dx = glm::normalize(position(x, xb) - position(x, xa)),
                  dy = glm::normalize(position(y, yb) - position(y, ya));
  return std::acos(std::clamp(static_cast<double>(glm::dot(dx, dy)), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

int node_named(const Document& doc, const std::string& name) {
  for (std::size_t n = 0; n < count_of(doc.json, "nodes"); ++n)
    if (doc.json["nodes"][n].value("name", std::string()) == name) return static_cast<int>(n);
  return -1;
}

TEST(Retarget, ArmsDownMotionOnATPoseCharacterPointsWhereTheSourcePoints) {
  const Document walker = load_asset(kWalker);
  const std::vector<std::pair<std::string, std::string>> segments = {
      {"UpperArm_L", "LowerArm_L"}, {"LowerArm_L", "Hand_L"}, {"UpperArm_R", "LowerArm_R"},
      {"UpperLeg_L", "LowerLeg_L"}, {"LowerLeg_R", "Foot_R"}, {"Neck", "Head"}};
  const std::map<std::string, std::string> names = {{"UpperArm_L", "mixamorig:LeftArm"},
                                                    {"LowerArm_L", "mixamorig:LeftForeArm"},
                                                    {"Hand_L", "mixamorig:LeftHand"},
                                                    {"UpperArm_R", "mixamorig:RightArm"},
                                                    {"LowerArm_R", "mixamorig:RightForeArm"},
                                                    {"UpperLeg_L", "mixamorig:LeftUpLeg"},
                                                    {"LowerLeg_L", "mixamorig:LeftLeg"},
                                                    {"LowerLeg_R", "mixamorig:RightLeg"},
                                                    {"Foot_R", "mixamorig:RightFoot"},
                                                    {"Neck", "mixamorig:Neck"},
                                                    {"Head", "mixamorig:Head"}};
  for (const RestAlign align : {RestAlign::kSwing, RestAlign::kNone}) {
    Document doc = load_asset(kMannequin);
    RetargetOptions o = from(walker, "Wave");
    o.align_rest = align;
    auto report = retarget(doc, o);
    ASSERT_TRUE(report) << report.error().message;
    const Clip source = *read_clip(walker, 1), out = *read_clip(doc, report->animations[0].index);
    const NodeTree ts = *read_node_tree(walker), tt = *read_node_tree(doc);
    double worst = 0;
    // Between the keys too (120 Hz): Wave has a CUBICSPLINE and a STEP track, which the LINEAR keys
    // follow (the 30 fps grid, a key just before each step).
    for (int frame = 0; frame <= 180; ++frame) {
      const float t = static_cast<float>(frame) / 120.0f;
      const ScenePose ps = pose_scene(ts, &source, t), pt = pose_scene(tt, &out, t);
      for (const auto& [a, b] : segments) {
        worst = std::max(worst, segment_angle_deg(ps, node_named(walker, a), node_named(walker, b), pt,
                                                  node_named(doc, names.at(a)), node_named(doc, names.at(b))));
      }
    }
    if (align == RestAlign::kSwing) {
      EXPECT_LE(worst, 1.0);
      EXPECT_LE(report->animations[0].max_direction_deg, 1.0);
    } else {
      EXPECT_GT(worst, 45.0);  // the T-pose's arms stay out where the source's hang down
    }
  }
}

TEST(Retarget, BothWaysAcrossProportionsTheDirectionsFollowTheSource) {
  // Walker -> mannequin -> walker: the mannequin's motion (T-pose rest, longer legs, Mixamo names)
  // back on the walker points where the mannequin's bones point, at every key.
  const Document walker = load_asset(kWalker);
  Document mannequin = load_asset(kMannequin);
  ASSERT_TRUE(retarget(mannequin, from(walker, "Wave")));
  Document back = load_asset(kWalker);
  auto report = retarget(back, from(mannequin, "Wave", "WaveBack"));
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_LE(report->animations[0].max_direction_deg, 1.0);
  EXPECT_NEAR(report->sources[0].hips_scale, 0.90625 / 1.0875, 1e-5);
  const Clip src = *read_clip(mannequin, 0), out = *read_clip(back, report->animations[0].index);
  const NodeTree ts = *read_node_tree(mannequin), tt = *read_node_tree(back);
  double worst = 0;
  for (const float t : key_instants(src)) {
    const ScenePose ps = pose_scene(ts, &src, t), pt = pose_scene(tt, &out, t);
    worst = std::max(worst, segment_angle_deg(ps, node_named(mannequin, "mixamorig:RightArm"),
                                              node_named(mannequin, "mixamorig:RightForeArm"), pt,
                                              node_named(back, "UpperArm_R"), node_named(back, "LowerArm_R")));
    worst = std::max(worst, segment_angle_deg(ps, node_named(mannequin, "mixamorig:RightForeArm"),
                                              node_named(mannequin, "mixamorig:RightHand"), pt,
                                              node_named(back, "LowerArm_R"), node_named(back, "Hand_R")));
  }
  EXPECT_LE(worst, 1.0);
}

TEST(Retarget, TheHipsTravelScalesWithTheHipHeight) {
  const Document walker = load_asset(kWalker);
  Document doc = load_asset(kMannequin);
  auto report = retarget(doc, from(walker, "Walk"));
  ASSERT_TRUE(report) << report.error().message;
  const RetargetReport::Source& s = report->sources[0];
  EXPECT_FALSE(s.all_translations);
  EXPECT_NEAR(s.hips_scale, s.target_hip_height / s.source_hip_height, 1e-12);
  EXPECT_NEAR(s.source_hip_height, 0.90625, 1e-6);
  EXPECT_NEAR(s.target_hip_height, 1.0875, 1e-5);
  // Hip height above the feet's rest level, at every key, in the target's proportion within 1%.
  const Clip source = *read_clip(walker, 0), out = *read_clip(doc, report->animations[0].index);
  const NodeTree ts = *read_node_tree(walker), tt = *read_node_tree(doc);
  const int sh = node_named(walker, "Hips"), th = node_named(doc, "mixamorig:Hips");
  const double s_floor = position(pose_scene(ts, nullptr, 0), sh).y - s.source_hip_height;
  const double t_floor = position(pose_scene(tt, nullptr, 0), th).y - s.target_hip_height;
  for (const float t : key_instants(source)) {
    const double hs = position(pose_scene(ts, &source, t), sh).y - s_floor;
    const double ht = position(pose_scene(tt, &out, t), th).y - t_floor;
    EXPECT_NEAR(ht / hs, s.hips_scale, 0.01 * s.hips_scale) << t;
  }
  // Unmapped joints are named in a warning; only mapped joints get tracks.
  ASSERT_FALSE(report->warnings.empty());
  EXPECT_NE(report->warnings[0].message.find("'mixamorig:LeftHandIndex1'"), std::string::npos);
  for (const Channel& c : out.channels)
    EXPECT_NE(doc.json["nodes"][c.node].value("name", std::string()), "mixamorig:Spine2");
}

TEST(Retarget, OneSkeletonUnderTwoSetsOfNamesMapsByStructure) {
  // CesiumMan and RiggedFigure: the same A-pose skeleton, names of no scheme (Skeleton_arm_joint_L__4_).
  const Document source = load_asset(asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  Document doc = load_asset(asset("RiggedFigure/glTF-Binary/RiggedFigure.glb"));
  auto report = retarget(doc, from(source, "0", "cesium"));
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->sources[0].map.size(), 19u);
  EXPECT_TRUE(report->sources[0].unmapped.empty());
  const Clip src = *read_clip(source, 0), out = *read_clip(doc, report->animations[0].index);
  const NodeTree ts = *read_node_tree(source), tt = *read_node_tree(doc);
  // Every mapped segment (a pair mapped to a pair, its parent with no other child: the hips and the
  // chest have no single direction) points where the source's does, at every key.
  const auto& map = report->sources[0].map;
  std::map<int, int> children;
  for (const RetargetReport::Pair& p : map) ++children[tt.parents[static_cast<std::size_t>(p.target)]];
  double worst = 0;
  std::size_t segments = 0;
  for (const float t : key_instants(src)) {
    const ScenePose ps = pose_scene(ts, &src, t), pt = pose_scene(tt, &out, t);
    for (const RetargetReport::Pair& child : map) {
      const int parent_t = tt.parents[static_cast<std::size_t>(child.target)];
      for (const RetargetReport::Pair& parent : map)
        if (parent.target == parent_t && children[parent_t] == 1 &&
            ts.parents[static_cast<std::size_t>(child.source)] == parent.source) {
          worst = std::max(worst, segment_angle_deg(ps, parent.source, child.source, pt, parent.target, child.target));
          ++segments;
        }
    }
  }
  EXPECT_GE(segments, 10 * key_instants(src).size());  // arms, legs and neck at every key
  EXPECT_LE(worst, 1.0);
  EXPECT_NEAR(report->sources[0].hips_scale,
              report->sources[0].target_hip_height / report->sources[0].source_hip_height, 1e-12);
}

TEST(Retarget, AVrmHumanoidTableDecidesTheBones) {
  // The walker with a VRMC_vrm table that swaps the names' meaning of the arms: the table wins.
  const Document source = load_asset(kWalker);
  Document doc = load_asset(kWalker);
  Json bones = Json::object();
  const std::vector<std::pair<std::string, std::string>> table = {{"hips", "Hips"},
                                                                  {"spine", "Spine"},
                                                                  {"chest", "Chest"},
                                                                  {"neck", "Neck"},
                                                                  {"head", "Head"},
                                                                  {"leftUpperArm", "UpperArm_R"},
                                                                  {"leftLowerArm", "LowerArm_R"},
                                                                  {"leftHand", "Hand_R"},
                                                                  {"rightUpperArm", "UpperArm_L"},
                                                                  {"rightLowerArm", "LowerArm_L"},
                                                                  {"rightHand", "Hand_L"},
                                                                  {"leftUpperLeg", "UpperLeg_L"},
                                                                  {"leftLowerLeg", "LowerLeg_L"},
                                                                  {"leftFoot", "Foot_L"},
                                                                  {"rightUpperLeg", "UpperLeg_R"},
                                                                  {"rightLowerLeg", "LowerLeg_R"},
                                                                  {"rightFoot", "Foot_R"}};
  for (const auto& [bone, node] : table) bones[bone] = Json::object({{"node", node_named(doc, node)}});
  doc.json["extensions"]["VRMC_vrm"] = Json::object({{"humanoid", Json::object({{"humanBones", bones}})}});
  // Names that match no scheme, so that equal names do not decide first.
  for (const auto& [bone, node] : table) doc.json["nodes"][node_named(doc, node)]["name"] = "vrm_" + bone;
  auto report = retarget(doc, from(source, "Wave", "W"));
  ASSERT_TRUE(report) << report.error().message;
  bool found = false;
  for (const RetargetReport::Pair& p : report->sources[0].map)
    if (p.target_name == "vrm_leftHand") {
      EXPECT_EQ(p.source_name, "Hand_L");  // the source's left hand drives the table's left hand
      EXPECT_EQ(p.how, "VRM");
      found = true;
    }
  EXPECT_TRUE(found);
  // A table entry that is not a node index is refused with its pointer.
  doc.json["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"]["hips"]["node"] = "Hips";
  auto bad = retarget(doc, from(source, "Wave", "W2"));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().pointer, "/extensions/VRMC_vrm/humanoid/humanBones/hips/node");
}

// The walker swaying over planted feet: its hips move forward, back and down, and each leg turns
// (two-bone IK) so that its ankle stays where it stands. Appended as animation "Sway".
int add_sway(Document& walker) {
  const NodeTree tree = *read_node_tree(walker);
  const std::vector<glm::mat4> world = world_matrices(tree);
  Clip clip;
  clip.name = "Sway";
  std::vector<float> times;
  std::vector<glm::vec3> hips;
  std::map<int, std::vector<glm::quat>> rotations;
  const int h = node_named(walker, "Hips");
  for (int k = 0; k <= 24; ++k) {
    const float t = static_cast<float>(k) / 24.0f;
    const double a = 2.0 * 3.14159265358979323846 * t;
    const glm::dvec3 d(0.0, -0.06 * (1.0 - std::cos(a)), 0.12 * std::sin(a));
    times.push_back(t);
    hips.push_back(tree.local[static_cast<std::size_t>(h)].translation + glm::vec3(d));
    for (const std::string side : {"_L", "_R"}) {
      const int up = node_named(walker, "UpperLeg" + side), low = node_named(walker, "LowerLeg" + side),
                foot = node_named(walker, "Foot" + side);
      const glm::dvec3 ankle(world[static_cast<std::size_t>(foot)][3]);
      const TwoBoneSolution ik =
          solve_two_bone(glm::dvec3(world[static_cast<std::size_t>(up)][3]) + d,
                         glm::dvec3(world[static_cast<std::size_t>(low)][3]) + d, ankle + d, ankle, {0, 0, -1});
      rotations[up].push_back(glm::quat(ik.upper));
      rotations[low].push_back(glm::quat(ik.lower));
      rotations[foot].push_back(glm::quat(glm::inverse(ik.upper * ik.lower)));
    }
  }
  clip.tracks.push_back(translation_track(times, hips));
  clip.channels.push_back({0, h, TrackPath::kTranslation, -1});
  for (const auto& [node, keys] : rotations) {
    clip.tracks.push_back(rotation_track(times, keys));
    clip.channels.push_back({static_cast<int>(clip.tracks.size() - 1), node, TrackPath::kRotation, -1});
  }
  return append_clip(walker, clip);
}

TEST(Retarget, FixFeetPlantsTheFeetWhereOtherProportionsSlide) {
  Document walker = load_asset(kWalker);
  const int sway = add_sway(walker);
  double unfixed = 0;
  for (const bool fix : {false, true}) {
    Document doc = load_asset(kMannequin);
    RetargetOptions o = from(walker, "Sway");
    o.hips_scale = 1.0;  // the walker's travel on 1.2x longer legs: the feet slide unless planted
    o.fix_feet = fix;
    auto report = retarget(doc, o);
    ASSERT_TRUE(report) << report.error().message;
    const RetargetReport::Animation& a = report->animations[0];
    ASSERT_EQ(a.feet.size(), 2u);
    const Clip out = *read_clip(doc, a.index), source = *read_clip(walker, sway);
    const NodeTree tt = *read_node_tree(doc);
    for (const RetargetReport::Foot& f : a.feet) {
      EXPECT_EQ(f.contact_keys, 25u) << f.name;  // planted all along
      EXPECT_LT(f.source_slide, 1e-4) << f.name;
      EXPECT_GT(f.target_slide, 0.01) << f.name;
      if (fix) {
        EXPECT_LE(f.fixed_slide, 0.005) << f.name;
      } else {
        EXPECT_EQ(f.fixed_slide, f.target_slide);
      }
    }
    // Measured here too: each ankle's largest distance from where it stood at the first key.
    const double leg = 1.0125;
    double worst = 0;
    for (const std::string foot : {"mixamorig:LeftFoot", "mixamorig:RightFoot"}) {
      const int node = node_named(doc, foot);
      const glm::vec3 first = position(pose_scene(tt, &out, 0), node);
      for (const float t : key_instants(source))
        worst = std::max(worst, static_cast<double>(glm::length(position(pose_scene(tt, &out, t), node) - first)));
    }
    if (fix) {
      EXPECT_LE(worst, 0.005 * leg);
      EXPECT_LT(worst, 0.25 * unfixed);
      EXPECT_TRUE(report->warnings.size() == 1) << report->warnings.back().message;  // the unmapped joints only
    } else {
      unfixed = worst;
      EXPECT_GT(worst, 0.01 * leg);
      EXPECT_NE(report->warnings.back().message.find("`fix_feet` plants it"), std::string::npos)
          << report->warnings.back().message;
    }
  }
}

TEST(Retarget, RefusalsNameTheProblem) {
  const Document walker = load_asset(kWalker);
  const Document box = load_asset(asset("BoxAnimated/glTF-Binary/BoxAnimated.glb"));
  struct Case {
    std::function<Result<RetargetReport>(Document&)> run;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[&](Document& d) { return retarget(d, RetargetOptions{}); }, "no motion to retarget"},
      {[&](Document& d) { return retarget(d, from(walker, "Run")); }, "no animation 'Run'"},
      {[&](Document& d) { return retarget(d, from(walker, "", "X")); }, "`name` names one clip"},
      {[&](Document& d) { return retarget(d, from(walker, "Walk")); }, "has an animation named 'Walk' already"},
      {[&](Document& d) {
         RetargetOptions o = from(walker, "Walk", "W");
         o.map = {{{"Hips", "Tail"}}};
         return retarget(d, o);
       },
       "`map` names Tail, which is no node of 'source'"},
      {[&](Document& d) {
         RetargetOptions o = from(walker, "Walk", "W");
         o.map = {{{"Hips", "Hips"}}};
         return retarget(d, o);
       },
       "core bones cannot be mapped: spine ('Spine': not mapped)"},
      {[&](Document& d) {
         RetargetOptions o = from(walker, "Walk", "W");
         o.target_forward = glm::vec3(0, 1, 0);
         return retarget(d, o);
       },
       "no common frame"},
      {[&](Document& d) {
         RetargetOptions o = from(walker, "Walk", "W");
         o.target_rest = RestChoice{RestKind::kClip, "Wave", -1};
         return retarget(d, o);
       },
       "the instant must be a time of at least 0 s"},
      {[&](Document& d) {
         RetargetOptions o = from(walker, "Walk", "W");
         o.fps = 0;
         return retarget(d, o);
       },
       "`fps` must be a positive number"},
  };
  for (const Case& c : cases) {
    Document doc = load_asset(kWalker);
    const auto r = c.run(doc);
    ASSERT_FALSE(r) << c.message;
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
  }
  Document doc = load_asset(kWalker);
  auto core = retarget(doc, from(box, "0", "B"));
  ASSERT_FALSE(core);
  EXPECT_NE(core.error().message.find("has no skin"), std::string::npos) << core.error().message;
  RetargetOptions nodes = from(box, "0", "B");
  nodes.source_rest = RestChoice{RestKind::kNodes, {}, 0};
  core = retarget(doc, nodes);
  ASSERT_FALSE(core);
  EXPECT_NE(core.error().message.find("core bones cannot be mapped"), std::string::npos) << core.error().message;
  // With replace, the name is taken over and the play info carried.
  Document cycle = load_asset(kWalker);
  write_play_info(cycle, 0, PlayInfo{PlayMode::kCycle, default_weight(PlayMode::kCycle)});
  RetargetOptions replace = from(cycle, "Walk");
  replace.replace = true;
  auto replaced = retarget(doc, replace);
  ASSERT_TRUE(replaced) << replaced.error().message;
  EXPECT_EQ(replaced->animations[0].index, 0);
  EXPECT_EQ(count_of(doc.json, "animations"), 2u);
  EXPECT_EQ(doc.json["animations"][0]["extras"]["anim_tools"]["mode"], "cycle");
}

}  // namespace
}  // namespace anim::test
