// anim-root's operation: move the hips' travel over the ground (and their turning) onto a root node,
// remove it (a treadmill clip), or fold a root's motion back into the hips.
#pragma once

#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/math/ground.h"

namespace anim {

enum class RootMode {
  kExtract,  // the hips' ground travel (and yaw) onto the root; world poses unchanged
  kInPlace,  // the same travel removed from the hips, the first frame's position kept
  kBake,     // the root's motion folded into the hips, the root left at its rest transform
};

struct RootOptions {
  std::string animation;  // name or index; empty: every animation
  RootMode mode = RootMode::kExtract;
  // The root node: an existing node (the hips' parent) or, for kExtract, the name of the node to create
  // as the hips' new parent. Empty: the hips' parent when it is a skin joint, else (kExtract) a new
  // node named "root"; for kBake, the topmost node the animation translates.
  std::string root;
  // The hips: a node name or index. Empty: the node with a translation channel nearest a scene root
  // (for kBake, or a `root` that exists: the root's child with a translation channel).
  std::string hips;
  GroundAxes axes = GroundAxes::kGround;
  GroundYaw yaw = GroundYaw::kNo;
};

struct RootReport {
  int root = -1;  // -1 for kInPlace
  std::string root_name;
  bool created = false;  // the root node was made by this call
  int hips = -1;
  std::string hips_name;
  struct Entry {
    std::string name;
    int index = -1;
    double duration_s = 0;
    std::size_t keys = 0;     // instants the root and hips tracks were sampled at
    double distance = 0;      // path length of the hips' ground travel (file units)
    double displacement = 0;  // straight distance from its first to its last position
    double speed = 0;         // distance / duration (units per second)
    double turn_deg = 0;      // signed turning about the up axis, first to last key
    double turn_rate_deg_per_s = 0;
  };
  std::vector<Entry> animations;
  std::vector<Warning> warnings;
};

// For each selected animation: samples the root's and hips' clip at the union of their tracks' key
// times (ClipSampler), splits the hips' pose in the root's parent frame M into its ground part D
// (math/ground.h) and the rest, and writes LINEAR tracks: kExtract root = D * rest(root) (a motion the
// root had is folded into the hips), hips = root^-1 * M;
// kInPlace hips = root^-1 * D(first) * D^-1 * M; kBake hips = rest(root)^-1 * M and the root's
// channels removed. Rotation tracks are rewritten only where they change (with `yaw`, or a baked root
// rotation), and spaced for players that lerp quaternions (track/rotation_spacing.h).
// Errors (kUsage): an unknown animation; `hips` or `root` naming no node; a root that is not the hips'
// parent; a root with other children (moving it would move them); no hips found; kBake with no root above the hips; a
// new root's name taken by another node. kUnsupported: the hips or root has a matrix. kBadInput for malformed animation
// data.
Result<RootReport> root_motion(Document& doc, const RootOptions& options);

// The report as JSON ({"root", "created", "hips", "animations": [{name, duration_s, distance, ...}]}).
std::string root_report_json(const RootReport& report);
// One -v line per animation: "'Walk': 1.5 over 1 s, 1.5/s, turn 0 deg (0 deg/s)".
std::string root_report_line(const RootReport::Entry& entry);

}  // namespace anim
