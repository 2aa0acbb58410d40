// fk_rotate: played from the written file, the joint ends at the requested rotation times its start
// rotation in each space, its descendants swing about it, and nothing outside its subtree moves.
#include "libanim/ops/fk_rotate.h"

#include <cmath>

#include <gtest/gtest.h>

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
  const char* file;       // empty: the sample rig
  const char* joint;
  const char* animation;  // "" for the rest pose
  float at_s;
  int model_node;         // node whose world frame is the model space (-1: the scene)
};

void check(const Case& c, RotationSpace space) {
  SCOPED_TRACE(std::string(c.joint) + " in " + rotation_space_name(space) + " space, from " + (*c.animation ? c.animation : "rest"));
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
  EXPECT_EQ((*play)->weight, 1.0);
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
      EXPECT_TRUE(test::vec_near(test::position(after[i]), pivot + q_world * (test::position(before[i]) - pivot), tol * 10)) << "node " << i;
    } else {
      EXPECT_TRUE(test::mat_near(after[i], before[i], tol)) << "node " << i << " is outside the subtree and moved";
    }
  }
  EXPECT_GT(descendants, 0);
}

TEST(FkRotate, SampleRigInEverySpaceFromRestAndFromAnAnimation) {
  for (const RotationSpace s : {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent, RotationSpace::kLocal}) {
    check({"", "UpperArm_L", "", 0, -1}, s);
    check({"", "Chest", "Walk", 0.3f, -1}, s);
    check({"", "LowerLeg_R", "Walk", 0.55f, -1}, s);
  }
}

// CesiumMan's skeleton hangs under Z_UP and Armature (matrices), so model space differs from world.
TEST(FkRotate, CesiumManModelSpaceIsTheRootJointsParentFrame) {
  for (const RotationSpace s : {RotationSpace::kWorld, RotationSpace::kModel, RotationSpace::kParent, RotationSpace::kLocal}) {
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
  EXPECT_EQ(report->keys, 4);
  const Document out = test::written(std::move(doc));
  auto clip = read_clip(out, report->animation);
  ASSERT_TRUE(clip.has_value());
  // Halfway in time the head has turned 135 degrees, not the short way round.
  float v[4];
  sample_track(clip->tracks[0], static_cast<float>(report->duration_s / 2), v);
  const glm::quat mid(v[3], v[0], v[1], v[2]);
  EXPECT_TRUE(test::quat_equal_up_to_sign(mid, glm::angleAxis(135 * kPi / 180, glm::vec3(0, 1, 0)), 1e-4f));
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
  o.at_s = 0.5;
  fails(o, ErrorCode::kUsage, "");
  o = ok;
  o.animation = "Run";
  fails(o, ErrorCode::kUsage, "/animations");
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
