// The world-space transfer of a retarget. Both rigs are brought to one frame (facing and up, from the
// hips, head and thighs of each rest pose); each mapped bone's world rotation change from its rest is
// carried over:  G_target(t) = F * G_source(t) * G_source,rest^-1 * F^-1 * S^-1 * G_target,rest,
// with F the rotation from the source's frame to the target's and S the swing that turns the
// source's rest direction of the bone (to its one mapped child) onto the target's (identity with
// `align_rest` off, or for a bone with no single mapped child). The result is written in each target
// bone's local space through its target parent at the same instant. The hips' travel from rest is
// turned by F and scaled; other bones keep the target's rest translation, unless both rigs have the
// same bone lengths, where every mapped bone follows its source's offset from its parent.
// Invariant: with equal rest poses (world, up to F) and equal bone lengths, every mapped joint's world
// position and rotation equal the source's at every instant, whatever the bones' local axes.
#pragma once

#include <optional>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/math/transform.h"

namespace anim {

// A rig's frame: the rotation from glTF's own (left +X, up +Y, forward +Z) to the rig's world.
struct RigFrame {
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  double snap_deg = 0;   // how far the measured frame was from the axis frame it was snapped to
  bool snapped = false;  // false: the measured frame is used as it is (more than kFrameSnap_deg off any axis frame)
};
// A measured frame within this angle of an axis-aligned one is taken as that one: thighs and hips are
// rarely placed exactly (a rig turned 180 degrees measures 179.4).
inline constexpr double kFrameSnap_deg = 20.0;

// The frame of a rest pose: up from the hips to the head, left from the right thigh to the left one
// (made perpendicular to up), forward = left x up; `forward` (a unit vector) replaces the measured
// forward, and left is then up x forward. nullopt when the positions give no frame (the head at the
// hips, the thighs on the up line, a given forward along up).
std::optional<RigFrame> rig_frame(const glm::vec3& hips, const glm::vec3& head, const glm::vec3& left_thigh,
                                  const glm::vec3& right_thigh, const std::optional<glm::vec3>& forward);

// One mapped bone: its node in each rig and its segment's end, the next mapped joint below it (-1
// where there is none, or several: the hips and a chest have no single direction).
struct RetargetBone {
  int target = -1;
  int source = -1;
  int target_end = -1;
  int source_end = -1;
};

// What a transfer needs; node-indexed vectors hold every node of their document.
struct TransferSetup {
  std::vector<int> target_parents;
  std::vector<Transform> target_local;       // the target's node transforms: what unmapped nodes keep
  std::vector<glm::mat4> target_rest_world;  // the chosen rest poses, world matrices per node
  std::vector<glm::mat4> source_rest_world;
  std::vector<RetargetBone> bones;  // mapped bones, any order
  int target_hips = -1;
  int source_hips = -1;
  glm::dquat frame{1.0, 0.0, 0.0, 0.0};  // F: source world to target world
  double hips_scale = 1.0;               // the hips' travel, target over source
  bool align_rest = true;                // swing each source rest direction onto the target's
  bool all_translations = false;         // same bone lengths: every mapped bone's offset follows
};

class Transfer {
 public:
  explicit Transfer(TransferSetup setup);
  // One instant: the target's local transforms (every node; mapped bones' rotations, the hips'
  // translation, and with all_translations the mapped bones' translations set, the rest as
  // target_local) from the source's world matrices (every source node).
  void pose(const std::vector<glm::mat4>& source_world, std::vector<Transform>& local);
  // The target's world matrices of the last pose().
  const std::vector<glm::mat4>& target_world() const { return world_; }
  // The angle (degrees) between bone b's segment in the last pose() and its source's, turned by F;
  // -1 for a bone without a segment end.
  double direction_difference_deg(std::size_t b, const std::vector<glm::mat4>& source_world) const;
  // The swing applied to bone b's source rest (degrees).
  double swing_deg(std::size_t b) const { return swing_deg_[b]; }
  const TransferSetup& setup() const { return setup_; }

 private:
  TransferSetup setup_;
  std::vector<int> order_;          // target nodes, parents first
  std::vector<int> bone_of_;        // per target node: its bone, -1 when unmapped
  std::vector<glm::dquat> offset_;  // per bone: G_source,rest^-1 F^-1 S^-1 G_target,rest
  std::vector<double> swing_deg_;
  std::vector<int> source_parent_of_bone_;  // per bone: the source node of its target parent's bone when that is its
                                            // source's parent, else -1
  std::vector<glm::mat4> world_;
};

// The rotation of a world matrix (its scale taken out).
glm::dquat world_rotation(const glm::mat4& m);
glm::vec3 world_position(const glm::mat4& m);

}  // namespace anim
