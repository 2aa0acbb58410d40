// Tests for left/right partner names and the reflection of local transforms: hand-checked cases
// and seeded properties (mirroring twice is the identity; a mirrored chain is the reflected chain).
#include "libanim/track/left_right.h"

#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "support/near.h"

namespace anim {
namespace {

using test::kLooseTolerance;
using test::quat_equal_up_to_sign;
using test::vec_near;

glm::quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

TEST(PairByName, DefaultConventions) {
  const std::vector<std::string> names{"Hips",   "Arm_L",  "Arm_R", "leg.L",    "leg.R",    "LeftHand", "RightHand",
                                       "L_Foot", "R_Foot", "Tail",  "Eye_L_01", "Eye_R_01", "",         "Orphan_L"};
  const auto pair = pair_by_name(names, default_pair_rules());
  EXPECT_EQ(pair[0], 0);
  EXPECT_EQ(pair[1], 2);
  EXPECT_EQ(pair[2], 1);
  EXPECT_EQ(pair[3], 4);
  EXPECT_EQ(pair[5], 6);
  EXPECT_EQ(pair[7], 8);
  EXPECT_EQ(pair[9], 9);
  EXPECT_EQ(pair[10], 11);
  EXPECT_EQ(pair[12], 12);  // unnamed
  EXPECT_EQ(pair[13], 13);  // no partner
  for (std::size_t i = 0; i < pair.size(); ++i) EXPECT_EQ(pair[pair[i]], static_cast<int>(i));
}

TEST(PairByName, TrailingIndexIsIgnoredWhenNoExactPartnerExists) {
  // The Fox's joints are numbered in node order.
  const std::vector<std::string> names{"b_RightUpperArm_06", "b_LeftUpperArm_09", "b_Tail01_012"};
  const auto pair = pair_by_name(names, default_pair_rules());
  EXPECT_EQ(pair[0], 1);
  EXPECT_EQ(pair[1], 0);
  EXPECT_EQ(pair[2], 2);
}

TEST(PairByName, CustomRulesReplaceTheDefaults) {
  const std::vector<std::string> names{"port_wing", "starboard_wing", "Arm_L", "Arm_R"};
  const auto pair = pair_by_name(names, {{"port_*", "starboard_*"}});
  EXPECT_EQ(pair[0], 1);
  EXPECT_EQ(pair[1], 0);
  EXPECT_EQ(pair[2], 2);  // _L/_R is a default, not in force here
}

TEST(JointMirror, IdentityRestIsTheTextbookFormula) {
  // Root 0, children 1 (left) and 2 (right), rest rotations identity.
  const std::vector<int> parents{-1, 0, 0};
  const std::vector<glm::quat> world(3, glm::quat(1, 0, 0, 0));
  const std::vector<int> pair{0, 2, 1};
  const JointMirror m = joint_mirror(parents, world, pair, MirrorPlane::kX, 1);
  Transform partner;
  partner.translation = {0.3f, 0.2f, 0.1f};
  partner.rotation = glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f));
  const Transform t = mirror_local(m, partner);
  EXPECT_TRUE(vec_near(t.translation, {-0.3f, 0.2f, 0.1f}, 1e-6f));
  EXPECT_TRUE(quat_equal_up_to_sign(
      t.rotation, glm::quat(partner.rotation.w, partner.rotation.x, -partner.rotation.y, -partner.rotation.z), 1e-6f));
  const JointMirror my = joint_mirror(parents, world, pair, MirrorPlane::kY, 1);
  EXPECT_TRUE(vec_near(mirror_local(my, partner).translation, {0.3f, -0.2f, 0.1f}, 1e-6f));
}

// A symmetric three-joint chain on each side of a root, with random rest rotations on the left and
// their reflections on the right; a random pose on the left. World matrices by hand.
struct Rig {
  std::vector<int> parents{-1, 0, 1, 2, 0, 4, 5};  // 0 root; 1-3 left chain; 4-6 right chain
  std::vector<int> pair{0, 4, 5, 6, 1, 2, 3};
  std::vector<Transform> rest;
  std::vector<glm::mat4> world(const std::vector<Transform>& local) const {
    std::vector<glm::mat4> w(local.size());
    for (std::size_t i = 0; i < local.size(); ++i)
      w[i] = parents[i] < 0 ? to_matrix(local[i]) : w[parents[i]] * to_matrix(local[i]);
    return w;
  }
};

glm::mat4 reflect_x() { return glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)); }

Rig symmetric_rig(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  Rig rig;
  rig.rest.resize(7);
  rig.rest[0].rotation = glm::angleAxis(u(rng), glm::vec3(1, 0, 0));  // the root stays symmetric: a turn in the plane
  rig.rest[0].translation = {0, 1, 0};
  std::vector<glm::mat4> left_world(4);
  left_world[0] = to_matrix(rig.rest[0]);
  for (int i = 1; i <= 3; ++i) {
    rig.rest[i].rotation = random_rotation(rng);
    rig.rest[i].translation = {u(rng) + (i == 1 ? 0.8f : 0.0f), u(rng), u(rng)};
  }
  // The right side's world rest is the reflection of the left's, made proper by a reflection in
  // the bone's own frame; its locals follow.
  const auto lw = rig.world(rig.rest);
  std::vector<glm::mat4> rw(7);
  rw[0] = lw[0];
  for (int i = 1; i <= 3; ++i) rw[i + 3] = reflect_x() * lw[i] * glm::scale(glm::mat4(1.0f), glm::vec3(1, 1, -1));
  for (int i = 4; i <= 6; ++i) rig.rest[i] = from_matrix(glm::inverse(rw[rig.parents[i]]) * rw[i]);
  return rig;
}

TEST(JointMirror, MirroredChainIsTheReflectedChain) {
  std::mt19937 rng(31);
  for (int round = 0; round < 20; ++round) {
    const Rig rig = symmetric_rig(rng);
    std::vector<glm::quat> world_rotation;
    for (const auto& m : rig.world(rig.rest)) world_rotation.push_back(glm::normalize(from_matrix(m).rotation));
    // A pose: the left chain turned at random, the right one at rest.
    std::vector<Transform> pose = rig.rest;
    for (int i = 1; i <= 3; ++i) pose[i].rotation = random_rotation(rng) * rig.rest[i].rotation;
    std::vector<Transform> mirrored(7);
    for (int i = 0; i < 7; ++i)
      mirrored[i] =
          mirror_local(joint_mirror(rig.parents, world_rotation, rig.pair, MirrorPlane::kX, i), pose[rig.pair[i]]);
    const auto w = rig.world(pose);
    const auto wm = rig.world(mirrored);
    for (int i = 0; i < 7; ++i) {
      const glm::vec3 expected = glm::vec3(reflect_x() * w[rig.pair[i]][3]);
      EXPECT_TRUE(vec_near(glm::vec3(wm[i][3]), expected, kLooseTolerance)) << "joint " << i;
    }
    // The rest pose mirrors onto itself.
    for (int i = 0; i < 7; ++i) {
      const Transform r =
          mirror_local(joint_mirror(rig.parents, world_rotation, rig.pair, MirrorPlane::kX, i), rig.rest[rig.pair[i]]);
      EXPECT_TRUE(vec_near(r.translation, rig.rest[i].translation, kLooseTolerance));
      EXPECT_TRUE(quat_equal_up_to_sign(r.rotation, rig.rest[i].rotation, kLooseTolerance));
    }
  }
}

TEST(JointMirror, TwiceIsTheIdentityForAnyRest) {
  std::mt19937 rng(32);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const std::vector<int> parents{-1, 0, 1, 0, 3};
  const std::vector<int> pair{0, 3, 4, 1, 2};
  for (const auto plane : {MirrorPlane::kX, MirrorPlane::kY, MirrorPlane::kZ}) {
    std::vector<glm::quat> world_rotation;
    for (int i = 0; i < 5; ++i) world_rotation.push_back(random_rotation(rng));  // not symmetric at all
    std::vector<Transform> pose(5);
    for (auto& t : pose) {
      t.rotation = random_rotation(rng);
      t.translation = {u(rng), u(rng), u(rng)};
    }
    for (int i = 0; i < 5; ++i) {
      const Transform once = mirror_local(joint_mirror(parents, world_rotation, pair, plane, pair[i]), pose[i]);
      const Transform twice = mirror_local(joint_mirror(parents, world_rotation, pair, plane, i), once);
      EXPECT_TRUE(vec_near(twice.translation, pose[i].translation, 1e-5f));
      EXPECT_TRUE(quat_equal_up_to_sign(twice.rotation, pose[i].rotation, 1e-5f));
    }
  }
}

TEST(MirrorTrackValues, MapsValuesAndTangentsAndKeepsScale) {
  const std::vector<int> parents{-1};
  const std::vector<glm::quat> world{glm::quat(1, 0, 0, 0)};
  const JointMirror m = joint_mirror(parents, world, {0}, MirrorPlane::kX, 0);
  Track t;
  t.interpolation = Interpolation::kCubicSpline;
  t.width = 3;
  t.times = {0.0f};
  t.values = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  mirror_track_values(m, TrackPath::kTranslation, t);
  EXPECT_EQ(t.values, (std::vector<float>{-1, 2, 3, -4, 5, 6, -7, 8, 9}));
  mirror_track_values(m, TrackPath::kScale, t);
  EXPECT_EQ(t.values, (std::vector<float>{-1, 2, 3, -4, 5, 6, -7, 8, 9}));
}

// ---- pairing by structure ----

// A small rig built in code: parents and world rest origins, node names for pair_by_name.
struct PairRig {
  std::vector<int> parents;
  std::vector<glm::vec3> positions;
  std::vector<std::string> names;
  int add(int parent, glm::vec3 position, std::string name = "") {
    parents.push_back(parent);
    positions.push_back(position);
    names.push_back(std::move(name));
    return static_cast<int>(parents.size() - 1);
  }
  PairingInput input(std::vector<std::pair<int, int>> forced = {}) const {
    return {parents, positions, pair_by_name(names, default_pair_rules()), std::move(forced), MirrorPlane::kX};
  }
};

std::string label(int n) { return "node " + std::to_string(n); }

// Hips with a spine and two arms of two bones each, whose names cross-pair forearm and hand the way
// CesiumMan's do (Fore_L's look-alike is Fore_R's... child).
PairRig crossed_names() {
  PairRig r;
  const int hips = r.add(-1, {0, 1, 0}, "Hips");
  r.add(hips, {0, 1.5f, 0}, "Spine");
  const int upper_l = r.add(hips, {0.3f, 1, 0}, "Upper_L");
  const int upper_r = r.add(hips, {-0.3f, 1, 0}, "Upper_R");
  const int fore_l = r.add(upper_l, {0.6f, 1, 0}, "Fore_L");
  const int fore_r = r.add(upper_r, {-0.6f, 1, 0}, "Hand_R");  // named as the hand
  r.add(fore_l, {0.8f, 1, 0}, "Hand_L");
  r.add(fore_r, {-0.8f, 1, 0}, "Fore_R");  // named as the forearm
  return r;
}

TEST(PairJoints, StructureWinsOverNamesAndListsTheNamePairsItReplaced) {
  const PairRig rig = crossed_names();
  const PairingInput in = rig.input();
  ASSERT_EQ(in.by_name[4], 7);  // the names cross-pair forearm and hand
  auto p = pair_joints(in, label);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(p->pair, (std::vector<int>{0, 1, 3, 2, 5, 4, 7, 6}));
  ASSERT_EQ(p->name_overrides.size(), 2u);
  EXPECT_EQ(p->name_overrides[0].node, 4);
  EXPECT_EQ(p->name_overrides[0].by_name, 7);
  EXPECT_EQ(p->name_overrides[1].node, 5);
  EXPECT_EQ(p->name_overrides[1].by_name, 6);
  EXPECT_TRUE(p->name_overrides[0].why.empty());  // the structure found other partners
  EXPECT_NEAR(p->tolerance, kPartnerTolerance * p->size, 1e-7f);
}

TEST(PairJoints, ForcedPairsOverrideEverything) {
  const PairRig rig = crossed_names();
  auto p = pair_joints(rig.input({{4, 7}, {5, 6}}), label);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(p->pair[4], 7);
  EXPECT_EQ(p->pair[5], 6);
  EXPECT_EQ(p->pair[2], 3);
  for (const auto& bad : std::vector<std::vector<std::pair<int, int>>>{{{4, 4}}, {{4, 7}, {7, 5}}, {{4, 99}}}) {
    auto r = pair_joints(rig.input(bad), label);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find("`pair`"), std::string::npos) << r.error().message;
  }
}

// Four unnamed look-alike bones off the plane, none the reflection of another: nothing decides.
PairRig ambiguous() {
  PairRig r;
  const int root = r.add(-1, {0, 0, 0});
  for (const glm::vec3 d :
       {glm::vec3(0.6f, 0.8f, 0), glm::vec3(0.6f, -0.8f, 0), glm::vec3(0.6f, 0, 0.8f), glm::vec3(0.6f, 0, -0.8f)})
    r.add(root, d);
  return r;
}

TEST(PairJoints, AmbiguousStructureWithoutNamesIsRefusedAskingForPair) {
  auto r = pair_joints(ambiguous().input(), label);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().pointer, "/nodes/1");
  EXPECT_NE(r.error().message.find("cannot tell the left/right partner of node 1"), std::string::npos)
      << r.error().message;
  EXPECT_NE(r.error().message.find("node 2, node 3, node 4"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("`pair` A=B"), std::string::npos) << r.error().message;
  // Naming two of them settles the other two (the only look-alikes left).
  auto p = pair_joints(ambiguous().input({{1, 2}}), label);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(p->pair, (std::vector<int>{0, 2, 1, 4, 3}));
}

TEST(PairJoints, MirrorImageOffsetsDecideBetweenLookAlikes) {
  // Five fingers per hand of one length: their mirrored offsets tell which is which.
  PairRig r;
  const int root = r.add(-1, {0, 0, 0});
  const int hand_l = r.add(root, {1, 0, 0});
  const int hand_r = r.add(root, {-1, 0, 0});
  for (int f = 0; f < 5; ++f) {
    const float z = 0.02f * static_cast<float>(f) - 0.04f;
    r.add(hand_l, glm::vec3(1, 0, 0) + glm::normalize(glm::vec3(1, 0, z)) * 0.1f);
  }
  for (int f = 4; f >= 0; --f) {
    const float z = 0.02f * static_cast<float>(f) - 0.04f;
    r.add(hand_r, glm::vec3(-1, 0, 0) + glm::normalize(glm::vec3(-1, 0, z)) * 0.1f);
  }
  auto p = pair_joints(r.input(), label);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  for (int f = 0; f < 5; ++f) EXPECT_EQ(p->pair[3 + f], 12 - f) << "finger " << f;
}

TEST(PairJoints, NamesThatStructureLeavesWithoutAnyPartnerSayWhy) {
  // Arms of different lengths: the names pair them, the bones cannot be partners.
  PairRig r;
  const int root = r.add(-1, {0, 0, 0}, "Root");
  r.add(root, {1, 0, 0}, "Arm_L");
  r.add(root, {-1.5f, 0, 0}, "Arm_R");
  auto p = pair_joints(r.input(), label);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(p->pair, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(p->name_overrides.size(), 1u);
  EXPECT_NE(p->name_overrides[0].why.find("differ in length (1 and 1.5"), std::string::npos)
      << p->name_overrides[0].why;
  EXPECT_NE(p->name_overrides[0].why.find("1% of the rig's size"), std::string::npos) << p->name_overrides[0].why;
  // Mirrored across z, where both lie in the plane.
  PairingInput z = r.input();
  z.plane = MirrorPlane::kZ;
  auto q = pair_joints(z, label);
  ASSERT_TRUE(q.has_value());
  r.positions[2] = {-1, 0, 0};
  z = r.input();
  z.plane = MirrorPlane::kZ;
  q = pair_joints(z, label);
  ASSERT_TRUE(q.has_value());
  ASSERT_EQ(q->name_overrides.size(), 1u);
  EXPECT_NE(q->name_overrides[0].why.find("not mirror images across the z plane"), std::string::npos)
      << q->name_overrides[0].why;
}

TEST(PairJoints, TooManyLookAlikesAreRefusedBeforeTheWorkIsDone) {
  PairRig r;
  const int root = r.add(-1, {0, 0, 0});
  for (int i = 0; i < 5000; ++i) r.add(root, {1, 0, 0});  // 5000^2 comparisons > kMaxPairComparisons
  auto p = pair_joints(r.input(), label);
  ASSERT_FALSE(p.has_value());
  EXPECT_EQ(p.error().code, ErrorCode::kUsage);
  EXPECT_NE(p.error().message.find("too many look-alike joints"), std::string::npos) << p.error().message;
}

TEST(RestAsymmetry, FindsThePlaneAndTheLargestOffset) {
  const std::vector<glm::vec3> positions{{0.5f, 0, 0}, {1.5f, 0, 0}, {-0.5f, 0.1f, 0}};
  const RestAsymmetry a = rest_asymmetry(positions, {0, 2, 1}, MirrorPlane::kX, {0, 1, 2});
  EXPECT_NEAR(a.plane_offset, 0.5f, 1e-6f);
  EXPECT_NEAR(a.largest, 0.1f, 1e-6f);
  EXPECT_TRUE(a.node == 1 || a.node == 2);
}

}  // namespace
}  // namespace anim
