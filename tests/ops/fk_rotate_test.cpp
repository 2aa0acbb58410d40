// fk_rotate: played from the written file, the joint ends at the requested rotation times its start
// rotation in each space, its descendants swing about it, and nothing outside its subtree moves.
#include "libanim/ops/fk_rotate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "libanim/gltf/joint_limits.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/play_info.h"
#include "ops/kinematics_support.h"
#include "support/fixtures.h"
#include "support/near.h"

namespace anim {
namespace {

constexpr float kPi = 3.14159265358979f;

bool in_subtree(const std::vector<int>& parents, int root, int node) {
  for (int n = node; n >= 0; n = parents[n])
    if (n == root) return true;
  return false;
}

struct Case {
  const char* file;  // empty: the sample rig
  const char* joint;
  const char* animation;  // "" for the rest pose
  float at_s;
  int model_node;  // node whose world frame is the model space (-1: the scene)
};

void check(const Case& c, RotationSpace space) {
  SCOPED_TRACE(std::string(c.joint) + " in " + rotation_space_name(space) + " space, from " +
               (*c.animation ? c.animation : "rest"));
  Document doc = *c.file ? test::load_asset(test::asset(c.file)) : test::walker();
  const int start_anim = *c.animation ? *find_animation(doc, c.animation) : -1;
  const std::vector<glm::mat4> before = test::start_world(doc, start_anim, c.at_s);
  auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree.has_value());
  FkRotateOptions o;
  o.joint = c.joint;
  o.axis = {0.3f, 1.0f, 0.2f};
  o.angle_deg = 75;
  o.space = space;
  o.animation = c.animation;
  if (*c.animation) o.at_s = c.at_s;
  auto report = fk_rotate(doc, o);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  EXPECT_NEAR(report->duration_s, 75 * kPi / 180 / kDefaultSpeedRadPerS, 1e-5);
  const Document out = test::written(std::move(doc));
  auto play = read_play_info(out, report->animation);
  ASSERT_TRUE(play.has_value() && play->has_value());
  EXPECT_EQ((*play)->mode, PlayMode::kAction);
  EXPECT_EQ((*play)->weight, kDefaultActionWeight);
  const std::vector<glm::mat4> after = test::played(out, report->animation, static_cast<float>(report->duration_s));

  const int j = report->node;
  const int parent = tree->parents[j];
  const glm::quat q = glm::angleAxis(75 * kPi / 180, glm::normalize(o.axis));
  const glm::quat qp = parent >= 0 ? rotation_of(before[parent]) : glm::quat(1, 0, 0, 0);
  const glm::quat qm = c.model_node >= 0 ? rotation_of(before[c.model_node]) : glm::quat(1, 0, 0, 0);
  const glm::quat rj_before = rotation_of(before[j]), rj_after = rotation_of(after[j]);
  glm::quat q_world;  // the same turn as a world rotation
  switch (space) {
    case RotationSpace::kWorld:
      EXPECT_TRUE(test::quat_equal_up_to_sign(rj_after, q * rj_before, 1e-4f));
      q_world = q;
      break;
    case RotationSpace::kModel:
      EXPECT_TRUE(test::quat_equal_up_to_sign(glm::inverse(qm) * rj_after, q * (glm::inverse(qm) * rj_before), 1e-4f));
      q_world = qm * q * glm::inverse(qm);
      break;
    case RotationSpace::kParent:
      EXPECT_TRUE(test::quat_equal_up_to_sign(glm::inverse(qp) * rj_after, q * (glm::inverse(qp) * rj_before), 1e-4f));
      q_world = qp * q * glm::inverse(qp);
      break;
    case RotationSpace::kLocal:
      EXPECT_TRUE(test::quat_equal_up_to_sign(rj_after, rj_before * q, 1e-4f));
      q_world = rj_before * q * glm::inverse(rj_before);
      break;
  }
  const glm::vec3 pivot = test::position(before[j]);
  int descendants = 0;
  float scale = 0;
  for (const glm::mat4& m : before) scale = std::max(scale, glm::length(test::position(m) - pivot));
  const float tol = 1e-5f * std::max(1.0f, scale);
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (in_subtree(tree->parents, j, static_cast<int>(i))) {
      descendants += static_cast<int>(i) != j;
      EXPECT_TRUE(
          test::vec_near(test::position(after[i]), pivot + q_world * (test::position(before[i]) - pivot), tol * 10))
          << "node " << i;
    } else {
      EXPECT_TRUE(test::mat_near(after[i], before[i], tol)) << "node " << i << " is outside the subtree and moved";
    }
  }
  EXPECT_GT(descendants, 0);
}

TEST(FkRotate, SampleRigInEverySpaceFromRestAndFromAnAnimation) {
  for (const RotationSpace s :
       {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent, RotationSpace::kLocal}) {
    check({"", "UpperArm_L", "", 0, -1}, s);
    check({"", "Chest", "Walk", 0.3f, -1}, s);
    check({"", "LowerLeg_R", "Walk", 0.55f, -1}, s);
  }
}

// CesiumMan's skeleton hangs under Z_UP and Armature (matrices), so model space differs from world.
TEST(FkRotate, CesiumManModelSpaceIsTheRootJointsParentFrame) {
  for (const RotationSpace s :
       {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent, RotationSpace::kLocal}) {
    check({"CesiumMan/glTF/CesiumMan.gltf", "Skeleton_arm_joint_L__4_", "", 0, 1}, s);
    check({"CesiumMan/glTF/CesiumMan.gltf", "leg_joint_R_2", "0", 0.4f, 1}, s);
  }
}

TEST(FkRotate, KeysSplitTurnsLargerThanHalfATurnSoPlayersFollowThem) {
  Document doc = test::walker();
  FkRotateOptions o;
  o.joint = "Head";
  o.axis = {0, 1, 0};
  o.angle_deg = 270;
  o.space = RotationSpace::kParent;
  auto report = fk_rotate(doc, o);
  ASSERT_TRUE(report.has_value());
  // One key per 90 degrees (4), each quarter then cut in 3 (at most kMaxKeyAngle_deg = 34 apart).
  EXPECT_EQ(report->keys, 10);
  const Document out = test::written(std::move(doc));
  auto clip = read_clip(out, report->animation);
  ASSERT_TRUE(clip.has_value());
  // Halfway in time the head has turned 135 degrees, not the short way round.
  float v[4];
  sample_track(clip->tracks[0], static_cast<float>(report->duration_s / 2), v);
  const glm::quat mid(v[3], v[0], v[1], v[2]);
  EXPECT_TRUE(test::quat_equal_up_to_sign(mid, glm::angleAxis(135 * kPi / 180, glm::vec3(0, 1, 0)), 1e-4f));
}

// The paper's bend limits hold for FK (section 5.1.5): a turn past them stops at the limit, and the
// cut is a warning (the error with `strict`); a turn inside them is written exactly as asked.
TEST(FkRotate, JointLimitsStopTheTurnAndSayHowMuchWasCut) {
  const auto last_rotation = [](const Document& out, int animation) {
    auto clip = read_clip(out, animation);
    EXPECT_TRUE(clip.has_value());
    const Track& track = clip->tracks[0];
    const float* v = &track.values[track.values.size() - 4];
    return glm::quat(v[3], v[0], v[1], v[2]);
  };
  FkRotateOptions o;
  o.joint = "Head";
  o.axis = {1, 0, 0};
  o.angle_deg = 90;
  o.space = RotationSpace::kLocal;

  Document free_doc = test::walker();
  const int head = *find_node(free_doc, "Head", "test");
  const glm::quat rest = read_node_tree(free_doc)->local[head].rotation;
  auto free_turn = fk_rotate(free_doc, o);
  ASSERT_TRUE(free_turn.has_value()) << free_turn.error().message;
  EXPECT_TRUE(free_turn->warnings.empty());
  EXPECT_EQ(free_turn->limit_cut_deg, 0);

  // Limited to +-30 degrees about X in the node's extras: the head ends 30 degrees turned, 60 cut.
  Document limited = test::walker();
  write_joint_limit(limited, head, {-30, 0, 0}, {30, 0, 0});
  auto cut = fk_rotate(limited, o);
  ASSERT_TRUE(cut.has_value()) << cut.error().message;
  EXPECT_NEAR(cut->limit_cut_deg, 60, 1e-2);
  ASSERT_EQ(cut->warnings.size(), 1u);
  EXPECT_NE(cut->warnings[0].message.find("joint 'Head' reaches its limits at"), std::string::npos)
      << cut->warnings[0].message;
  EXPECT_NE(cut->warnings[0].message.find("cut by up to 60 deg"), std::string::npos) << cut->warnings[0].message;
  const Document out = test::written(std::move(limited));
  EXPECT_TRUE(test::quat_equal_up_to_sign(last_rotation(out, cut->animation),
                                          rest * glm::angleAxis(30 * kPi / 180, glm::vec3(1, 0, 0)), 1e-4f));

  // A limits file overrides the extras, and names itself in the warning.
  Document from_file = test::walker();
  o.limits_text = R"({"joints": {"Head": {"min_deg": [-45, 0, 0], "max_deg": [45, 0, 0]}}})";
  o.limits_file = "limits.json";
  auto filed = fk_rotate(from_file, o);
  ASSERT_TRUE(filed.has_value()) << filed.error().message;
  EXPECT_NEAR(filed->limit_cut_deg, 45, 1e-2);
  ASSERT_EQ(filed->warnings.size(), 1u);
  EXPECT_NE(filed->warnings[0].message.find("(limits.json)"), std::string::npos);

  // `strict` refuses instead, and adds no animation.
  Document strict_doc = test::walker();
  const std::size_t animations = strict_doc.json["animations"].size();
  o.strict = true;
  auto refused = fk_rotate(strict_doc, o);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().code, ErrorCode::kBadInput);
  EXPECT_NE(refused.error().message.find("cut by up to 45 deg (`strict`)"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(strict_doc.json["animations"].size(), animations);

  // A turn inside the limits passes untouched even with `strict`.
  Document inside = test::walker();
  o.angle_deg = 20;
  auto within = fk_rotate(inside, o);
  ASSERT_TRUE(within.has_value()) << within.error().message;
  EXPECT_TRUE(within->warnings.empty());
}

TEST(FkRotate, DurationAndNameAndMode) {
  Document doc = test::walker();
  FkRotateOptions o;
  o.joint = "Head";
  o.angle_deg = 30;
  o.duration_s = 2.5;
  o.keys = 5;
  o.name = "Nod";
  o.play = {PlayMode::kCycle, 0.5};
  auto report = fk_rotate(doc, o);
  ASSERT_TRUE(report.has_value());
  auto clip = read_clip(doc, report->animation);
  ASSERT_TRUE(clip.has_value());
  EXPECT_EQ(clip->name, "Nod");
  EXPECT_EQ(clip->tracks[0].key_count(), 5u);
  EXPECT_FLOAT_EQ(clip->end_s(), 2.5f);
  auto play = read_play_info(doc, report->animation);
  EXPECT_EQ((*play)->mode, PlayMode::kCycle);
  EXPECT_EQ((*play)->weight, 0.5);
}

TEST(FkRotate, Rejections) {
  auto fails = [](FkRotateOptions o, ErrorCode code, const char* pointer) {
    Document doc = test::walker();
    const std::size_t animations = doc.json["animations"].size();
    auto r = fk_rotate(doc, o);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, code) << r.error().message;
    EXPECT_EQ(r.error().pointer, pointer) << r.error().message;
    EXPECT_EQ(doc.json["animations"].size(), animations);
  };
  FkRotateOptions ok;
  ok.joint = "Head";
  ok.angle_deg = 10;
  FkRotateOptions o = ok;
  o.joint = "Tail";
  fails(o, ErrorCode::kUsage, "/nodes");
  o = ok;
  o.axis = {0, 0, 0};
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.axis = {NAN, 0, 1};
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.angle_deg = INFINITY;
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.speed_rad_per_s = 0;
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.duration_s = -1;
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.keys = 1;
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.at_s = 0.5;  // a time needs an animation, and the walker has two
  fails(o, ErrorCode::kUsage, "/animations");
  o = ok;
  o.animation = "Run";
  fails(o, ErrorCode::kUsage, "/animations");
}

// Khronos' NegativeScaleTest shape: a joint under a parent with scale (-1, 1, 1). A world turn by
// angle about axis must turn the bone (joint -> child origin) by that angle about that axis in
// world space, as the node matrices compute it; the rotation part of the mirrored parent alone
// turns it the opposite way.
TEST(FkRotate, WorldAndModelTurnsUnderAMirroredParentGoTheWayAsked) {
  const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
  const float angle = 75 * kPi / 180;
  const glm::mat3 q = glm::mat3_cast(glm::angleAxis(angle, axis));
  for (const RotationSpace space : {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent}) {
    SCOPED_TRACE(rotation_space_name(space));
    Document doc = test::walker();
    doc.json["nodes"][5]["scale"] = {-1.0, 1.0, 1.0};  // Shoulder_L mirrors UpperArm_L and below
    // The model frame is the skin root's parent: give Hips one, mirrored and turned.
    doc.json["nodes"].push_back({{"name", "Mirror"},
                                 {"children", {0}},
                                 {"scale", {1.0, -1.0, 1.0}},
                                 {"rotation", {0.0, 0.0, 0.38268343, 0.92387953}}});
    doc.json["scenes"][0]["nodes"] = {20, 19};
    auto tree = read_node_tree(doc);
    ASSERT_TRUE(tree.has_value());
    const std::vector<glm::mat4> before = world_matrices(*tree);
    FkRotateOptions o;
    o.joint = "UpperArm_L";
    o.axis = axis;
    o.angle_deg = 75;
    o.space = space;
    auto report = fk_rotate(doc, o);
    ASSERT_TRUE(report.has_value()) << report.error().message;
    const Document out = test::written(std::move(doc));
    const auto after = test::played(out, report->animation, static_cast<float>(report->duration_s));
    // The turn as a world-space linear map: Q, or Q conjugated by the frame's full matrix.
    const glm::mat3 frame =
        space == RotationSpace::kWorld ? glm::mat3(1) : glm::mat3(before[space == RotationSpace::kModel ? 20 : 5]);
    const glm::mat3 world_turn = frame * q * glm::inverse(frame);
    const glm::vec3 pivot = test::position(before[6]);
    for (const int child : {7, 8}) {
      const glm::vec3 bone_before = test::position(before[child]) - pivot;
      const glm::vec3 bone_after = test::position(after[child]) - pivot;
      EXPECT_TRUE(test::vec_near(bone_after, world_turn * bone_before, 1e-4f)) << "node " << child;
      if (space == RotationSpace::kWorld) {
        // Turned by +75 degrees about the axis: the component across the axis rotates positively.
        const glm::vec3 a = bone_before - glm::dot(bone_before, axis) * axis,
                        b = bone_after - glm::dot(bone_after, axis) * axis;
        EXPECT_NEAR(std::atan2(glm::dot(glm::cross(a, b), axis), glm::dot(a, b)), angle, 1e-3f) << "node " << child;
      }
    }
    for (int c = 0; c < 3; ++c)
      EXPECT_TRUE(test::vec_near(glm::mat3(after[6])[c], (world_turn * glm::mat3(before[6]))[c], 1e-4f));
  }
}

TEST(FkRotate, AnUnnamedJointIsNamedByItsIndex) {
  Document doc = test::walker();
  for (auto& node : doc.json["nodes"]) node.erase("name");
  FkRotateOptions o;
  o.joint = "6";
  o.angle_deg = 30;
  auto report = fk_rotate(doc, o);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  EXPECT_EQ(report->node, 6);
  EXPECT_EQ(report->label, "node 6");
  EXPECT_EQ(doc.json["animations"][report->animation]["name"], "FK node 6");
  o.joint = "20";
  auto out_of_range = fk_rotate(doc, o);
  ASSERT_FALSE(out_of_range.has_value());
  EXPECT_EQ(out_of_range.error().code, ErrorCode::kUsage);
  EXPECT_EQ(out_of_range.error().message, "`joint`: no node named '20' (and 20 is not a node index: 20 nodes)");
}

TEST(FkRotate, AbsurdAnglesAreRefusedWithTheEstimateAndHugeOnesNeedNoCast) {
  Document doc = test::walker();
  auto refused = [&doc](const FkRotateOptions& o, const std::string& words) {
    auto r = fk_rotate(doc, o);
    ASSERT_FALSE(r.has_value()) << words;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json["animations"].size(), 2u);
  };
  FkRotateOptions o;
  o.joint = "Head";
  o.angle_deg = 1e10;
  refused(o, "`angle_deg` 1e10 at one key per 34 degrees or less would write 3.33e8 keys per track; at most 4194304");
  // 1e308 degrees: no key count or time can hold it at the default speed ...
  o.angle_deg = 1e308;
  o.keys = 2;
  refused(o, "beyond the range of glTF key times");
  o.angle_deg = 10;
  o.keys = 5000000;
  refused(o, "`keys` 5000000 would write");
  o.keys = 0;
  o.duration_s = 1e39;
  refused(o, "`duration_s` 1e39 s is beyond");
  o.duration_s.reset();
  o.animation = "Walk";
  o.at_s = 1e39;
  refused(o, "`at_s` 1e39 s");
  // ... but with --keys and --duration it is a finite (if meaningless) turn, reduced before any cast.
  o = {};
  o.joint = "Head";
  o.angle_deg = 1e308;
  o.keys = 2;
  o.duration_s = 1;
  auto r = fk_rotate(doc, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  auto clip = read_clip(doc, r->animation);
  ASSERT_TRUE(clip.has_value());
  for (const float v : clip->tracks[0].values) EXPECT_TRUE(std::isfinite(v));
}

TEST(FkRotate, ANodeWithAMatrixCannotBeAnimated) {
  Document doc = test::load_asset(test::asset("CesiumMan/glTF/CesiumMan.gltf"));
  FkRotateOptions o;
  o.joint = "Armature";
  o.angle_deg = 10;
  auto r = fk_rotate(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(r.error().pointer, "/nodes/1");
}

}  // namespace
}  // namespace anim
