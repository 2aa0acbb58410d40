// The humanoid bones a retarget maps by (VRM's set), and how a skeleton's joints get them: from their
// names (the schemes of Mixamo, VRM, Unreal's mannequins, Godot's humanoid set, CMU and DAZ motion
// capture, after any prefix such as `mixamorig:`) and, where names say nothing, from the structure of
// the rest pose (the chains from the hips to the head, hands and feet; left and right by side).
// Invariant: a role is held by at most one joint, and a joint holds at most one role.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace anim {

enum class HumanBone : int {
  kHips,
  kSpine,
  kChest,
  kUpperChest,
  kNeck,
  kHead,
  kLeftShoulder,
  kLeftUpperArm,
  kLeftLowerArm,
  kLeftHand,
  kRightShoulder,
  kRightUpperArm,
  kRightLowerArm,
  kRightHand,
  kLeftUpperLeg,
  kLeftLowerLeg,
  kLeftFoot,
  kLeftToes,
  kRightUpperLeg,
  kRightLowerLeg,
  kRightFoot,
  kRightToes,
};
inline constexpr std::size_t kHumanBoneCount = 22;

// VRM's name of the bone: "hips", "leftUpperArm", ...
const char* human_bone_name(HumanBone bone);
// The bone VRM's name names (as VRM and VRMC_vrm humanoid tables spell them); nullopt for others.
std::optional<HumanBone> human_bone_from_vrm_name(std::string_view name);
// The bones every retarget needs: hips, spine, head, and on both sides the upper arm, lower arm,
// hand, upper leg, lower leg and foot.
bool is_core(HumanBone bone);
// The same bone on the other side (itself for the centre line).
HumanBone mirrored(HumanBone bone);

// The name without its prefix: the text after the last ':' or '|' ("mixamorig:Hips" -> "Hips").
std::string_view strip_name_prefix(std::string_view name);

// What a joint's name says: the bone, its side read from Left/Right, L/R, _l/_r, .L/.R or a DAZ-style
// l/r before an upper-case letter ("lShldr"), case and separators ignored. Spine-like names
// ("Spine1", "spine_02", "LowerBack", "Chest", "abdomen") come back as kSpine: where a spine bone
// sits in the chain from the hips to the neck decides whether it is spine, chest or upper chest.
// nullopt for a name no scheme knows (fingers, twist bones, ends).
std::optional<HumanBone> human_bone_from_name(std::string_view name);

// A skeleton as the mapping sees it: its joints, each with a parent among them, a name and its
// position in the rest pose (world; +Y up, as glTF's).
struct RigJoints {
  std::vector<int> parents;  // index into these joints, -1 for a root
  std::vector<std::string> names;
  std::vector<glm::vec3> rest_positions;
};

using HumanRoles = std::array<int, kHumanBoneCount>;  // the joint of each bone, -1 where none
inline constexpr HumanRoles kNoRoles = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
                                        -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};

enum class RoleOrigin { kNone, kGiven, kName, kStructure };

struct HumanRolesFound {
  HumanRoles roles = kNoRoles;
  std::array<RoleOrigin, kHumanBoneCount> origin{};
};

// Every bone's joint: `given` first (a VRM humanoid table; -1 where it says nothing), then names,
// then structure: the hips are the joint nearest a root with three branches of two or more joints;
// the branch that reaches highest is the spine and the two lowest are the legs; the arms are the two
// largest branches off the chain from the hips to the head; on a limb, the upper and lower bone are
// the consecutive pair of segments that is longest together. The joints between the hips and the
// neck (or the head) are the spine, chest and upper chest in that order (the last two only where the
// chain has that many). Left is the side of +X when the feet's toes point to +Z (glTF's facing), or
// the side the toes make left (up x forward) when they point elsewhere.
HumanRolesFound find_human_roles(const RigJoints& rig, const HumanRoles& given = kNoRoles);

}  // namespace anim
