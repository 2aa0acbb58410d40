// Human bones from names (every scheme anim-retarget documents) and from structure alone.
#include "libanim/retarget/humanoid.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace anim {
namespace {

TEST(HumanBoneNames, EverySchemeWithAnyPrefix) {
  const std::vector<std::pair<std::string, HumanBone>> cases = {
      // Mixamo, with its prefixes and an armature path.
      {"mixamorig:Hips", HumanBone::kHips},
      {"mixamorig:LeftArm", HumanBone::kLeftUpperArm},
      {"mixamorig1:RightUpLeg", HumanBone::kRightUpperLeg},
      {"Armature|mixamorig:LeftForeArm", HumanBone::kLeftLowerArm},
      {"mixamorig:RightToeBase", HumanBone::kRightToes},
      {"mixamorig:Spine2", HumanBone::kSpine},
      {"mixamorig:LeftShoulder", HumanBone::kLeftShoulder},
      // VRM and Godot's humanoid set.
      {"leftUpperArm", HumanBone::kLeftUpperArm},
      {"RightLowerLeg", HumanBone::kRightLowerLeg},
      {"LeftToes", HumanBone::kLeftToes},
      {"UpperChest", HumanBone::kSpine},
      // Unreal's mannequins.
      {"pelvis", HumanBone::kHips},
      {"spine_03", HumanBone::kSpine},
      {"neck_01", HumanBone::kNeck},
      {"clavicle_l", HumanBone::kLeftShoulder},
      {"upperarm_r", HumanBone::kRightUpperArm},
      {"lowerarm_l", HumanBone::kLeftLowerArm},
      {"calf_r", HumanBone::kRightLowerLeg},
      {"ball_l", HumanBone::kLeftToes},
      // CMU motion capture.
      {"LowerBack", HumanBone::kSpine},
      {"Neck1", HumanBone::kNeck},
      {"LeftUpLeg", HumanBone::kLeftUpperLeg},
      {"RightLeg", HumanBone::kRightLowerLeg},
      // DAZ / Poser.
      {"hip", HumanBone::kHips},
      {"abdomen", HumanBone::kSpine},
      {"lCollar", HumanBone::kLeftShoulder},
      {"lShldr", HumanBone::kLeftUpperArm},
      {"rForeArm", HumanBone::kRightLowerArm},
      {"rThigh", HumanBone::kRightUpperLeg},
      {"lShin", HumanBone::kLeftLowerLeg},
      // Blender and this project's samples.
      {"thigh.L", HumanBone::kLeftUpperLeg},
      {"UpperArm_L", HumanBone::kLeftUpperArm},
      {"Foot_R", HumanBone::kRightFoot},
      {"Head", HumanBone::kHead},
  };
  for (const auto& [name, bone] : cases) {
    const std::optional<HumanBone> found = human_bone_from_name(name);
    ASSERT_TRUE(found.has_value()) << name;
    EXPECT_EQ(*found, bone) << name << " -> " << human_bone_name(*found);
  }
}

TEST(HumanBoneNames, NamesNoSchemeKnowsGiveNothing) {
  for (const std::string name : {"LeftHandIndex1", "HeadTop_End", "LHipJoint", "Armature", "root", "",
                                 "mixamorig:", "leg_joint_L_1", "Skeleton_arm_joint_R", "lowerarm_twist_01_l", "Tail"})
    EXPECT_FALSE(human_bone_from_name(name).has_value()) << name;
}

TEST(HumanBoneNames, VrmNamesRoundTripAndSidesMirror) {
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    const HumanBone bone = static_cast<HumanBone>(b);
    ASSERT_EQ(human_bone_from_vrm_name(human_bone_name(bone)), bone);
    EXPECT_EQ(mirrored(mirrored(bone)), bone);
  }
  EXPECT_EQ(mirrored(HumanBone::kLeftHand), HumanBone::kRightHand);
  EXPECT_EQ(mirrored(HumanBone::kRightToes), HumanBone::kLeftToes);
  EXPECT_EQ(mirrored(HumanBone::kHead), HumanBone::kHead);
  EXPECT_TRUE(is_core(HumanBone::kLeftFoot));
  EXPECT_FALSE(is_core(HumanBone::kLeftToes));
  EXPECT_FALSE(human_bone_from_vrm_name("tail").has_value());
}

// A humanoid with names that say nothing, facing `forward` (+Z or -Z): 0 hips; 1-3 spine, chest,
// upper chest; 4 neck, 5 head, 6 head end; arms 7-10 (+X side) and 11-14; legs with a short hip
// bone first (CMU style) 15-19 (+X side) and 20-24, toes ahead of the feet.
RigJoints anonymous_rig(float forward) {
  RigJoints rig;
  auto add = [&](int parent, glm::vec3 p) {
    rig.parents.push_back(parent);
    rig.names.push_back("j" + std::to_string(rig.parents.size() - 1));
    rig.rest_positions.push_back(p);
    return static_cast<int>(rig.parents.size() - 1);
  };
  const int hips = add(-1, {0, 1, 0});
  int spine = add(hips, {0, 1.1f, 0});
  spine = add(spine, {0, 1.2f, 0});
  const int upper = add(spine, {0, 1.3f, 0});
  const int neck = add(upper, {0, 1.45f, 0});
  add(add(neck, {0, 1.55f, 0}), {0, 1.75f, 0});
  for (const float side : {1.0f, -1.0f}) {
    int j = add(upper, {side * 0.1f, 1.4f, 0});  // shoulder
    j = add(j, {side * 0.2f, 1.4f, 0});          // upper arm
    j = add(j, {side * 0.2f, 1.1f, 0});          // lower arm
    add(j, {side * 0.2f, 0.85f, 0});             // hand
  }
  for (const float side : {1.0f, -1.0f}) {
    int j = add(hips, {side * 0.05f, 0.95f, 0});   // hip joint
    j = add(j, {side * 0.1f, 0.9f, 0});            // thigh
    j = add(j, {side * 0.1f, 0.5f, 0});            // knee
    j = add(j, {side * 0.1f, 0.08f, 0});           // ankle
    add(j, {side * 0.1f, 0.0f, forward * 0.15f});  // toes
  }
  return rig;
}

TEST(HumanRoles, StructureFindsEveryBoneOfAnAnonymousRig) {
  const HumanRolesFound found = find_human_roles(anonymous_rig(1.0f));
  const std::vector<std::pair<HumanBone, int>> expected = {
      {HumanBone::kHips, 0},           {HumanBone::kSpine, 1},          {HumanBone::kChest, 2},
      {HumanBone::kUpperChest, 3},     {HumanBone::kNeck, 4},           {HumanBone::kHead, 5},
      {HumanBone::kLeftShoulder, 7},   {HumanBone::kLeftUpperArm, 8},   {HumanBone::kLeftLowerArm, 9},
      {HumanBone::kLeftHand, 10},      {HumanBone::kRightShoulder, 11}, {HumanBone::kRightUpperArm, 12},
      {HumanBone::kRightLowerArm, 13}, {HumanBone::kRightHand, 14},     {HumanBone::kLeftUpperLeg, 16},
      {HumanBone::kLeftLowerLeg, 17},  {HumanBone::kLeftFoot, 18},      {HumanBone::kLeftToes, 19},
      {HumanBone::kRightUpperLeg, 21}, {HumanBone::kRightLowerLeg, 22}, {HumanBone::kRightFoot, 23},
      {HumanBone::kRightToes, 24}};
  for (const auto& [bone, joint] : expected) {
    EXPECT_EQ(found.roles[static_cast<std::size_t>(bone)], joint) << human_bone_name(bone);
    EXPECT_EQ(found.origin[static_cast<std::size_t>(bone)], RoleOrigin::kStructure) << human_bone_name(bone);
  }
}

TEST(HumanRoles, SidesComeFromWhereTheToesPointNotFromPlusX) {
  // Facing -Z, the character's left is -X: the +X limbs are its right ones.
  const HumanRolesFound found = find_human_roles(anonymous_rig(-1.0f));
  EXPECT_EQ(found.roles[static_cast<std::size_t>(HumanBone::kRightUpperLeg)], 16);
  EXPECT_EQ(found.roles[static_cast<std::size_t>(HumanBone::kLeftUpperLeg)], 21);
  EXPECT_EQ(found.roles[static_cast<std::size_t>(HumanBone::kRightHand)], 10);
  EXPECT_EQ(found.roles[static_cast<std::size_t>(HumanBone::kLeftHand)], 14);
}

TEST(HumanRoles, NamesComeBeforeStructureAndGivenRolesBeforeNames) {
  RigJoints rig = anonymous_rig(1.0f);
  rig.names[15] = "LeftUpLeg";  // a name that disagrees with the structure (the hip joint)
  rig.names[10] = "mixamorig:LeftHand";
  HumanRolesFound found = find_human_roles(rig);
  EXPECT_EQ(found.roles[static_cast<std::size_t>(HumanBone::kLeftUpperLeg)], 15);
  EXPECT_EQ(found.origin[static_cast<std::size_t>(HumanBone::kLeftUpperLeg)], RoleOrigin::kName);
  EXPECT_EQ(found.origin[static_cast<std::size_t>(HumanBone::kLeftHand)], RoleOrigin::kName);
  HumanRoles given = kNoRoles;
  given[static_cast<std::size_t>(HumanBone::kLeftUpperLeg)] = 16;
  found = find_human_roles(rig, given);
  EXPECT_EQ(found.roles[static_cast<std::size_t>(HumanBone::kLeftUpperLeg)], 16);
  EXPECT_EQ(found.origin[static_cast<std::size_t>(HumanBone::kLeftUpperLeg)], RoleOrigin::kGiven);
  // One joint holds one role.
  for (std::size_t a = 0; a < kHumanBoneCount; ++a)
    for (std::size_t b = a + 1; b < kHumanBoneCount; ++b)
      if (found.roles[a] >= 0) {
        EXPECT_NE(found.roles[a], found.roles[b]) << a << " " << b;
      }
}

TEST(HumanRoles, ARigWithoutBranchesHasNoHips) {
  RigJoints chain{{-1, 0, 1}, {"a", "b", "c"}, {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}}};
  const HumanRolesFound found = find_human_roles(chain);
  for (const int joint : found.roles) EXPECT_EQ(joint, -1);
}

}  // namespace
}  // namespace anim
