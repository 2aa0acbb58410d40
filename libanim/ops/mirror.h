// track-mirror's operation: make a cycle by mirroring an animation in time or by closing it, or
// mirror its poses left/right across the skeleton's symmetry plane.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/track/left_right.h"

namespace anim {

enum class MirrorMode {
  kTime,       // append the keys reflected about the end: forward, then back (see mirror_time)
  kClose,      // add closing keys back to the first ones over close_s (see close_cycle)
  kLeftRight,  // reflect every pose across a plane, swapping left and right joints
};

struct MirrorOptions {
  std::string animation;  // name or index; empty: the file's only animation
  MirrorMode mode = MirrorMode::kTime;
  double close_s = 0.0;             // kClose: seconds, > 0
  std::vector<std::string> joints;  // globs on node names; empty: every track
  MirrorPlane plane = MirrorPlane::kX;
  std::vector<PairRule> pairs;   // kLeftRight: rules with '*' replace default_pair_rules();
                                 // plain A=B pairs two nodes (names, or indices) outright
  std::string name;              // empty: edit the animation in place; else write a new one
  std::optional<PlayInfo> play;  // nullopt: kTime/kClose make a cycle of weight 1; kLeftRight
                                 // keeps the source's (a new animation copies it, else action)
};

struct MirrorReport {
  int animation = -1;
  double duration_s = 0.0;
  int tracks = 0;  // tracks edited or written
  int pairs = 0;   // kLeftRight: animated joints that have a partner
  std::vector<Warning> warnings;
};

// kTime and kClose edit every track (or the tracks of the joints --joints matches; a sampler shared
// with other joints is split) about D = the animation's end, so that all tracks share one cycle.
// Tracks not selected keep their keys and hold their last value while the others play back.
// kClose: a LINEAR rotation whose closing interval turns more than kMaxKeyAngle_deg gets slerp
// samples in it (track/rotation_spacing.h), for players that lerp quaternion components; kTime and
// kLeftRight make no interval the input did not have (reflected in time, or mirrored: same angles).
// kLeftRight: partners by structure, then names (see pair_joints; warnings name the name pairs
// the structure replaced, the largest rest asymmetry, a symmetry plane off the world origin);
// joint i gets the mirror of its partner's track (see JointMirror); a joint whose
// partner has no track on a path gets its partner's mirrored rest value as a one-key track.
// --joints limits which joints are written. The plane is in world (scene) space.
// Channels without a node (KHR_animation_pointer) are edited in time in place; a new animation
// (--name) leaves them out, with a warning.
// Errors (kUsage): close_s not > 0 or not finite; a glob that matches no node; an unknown animation;
// no track on the --joints; partners nothing decides, or a --pair naming no node or one twice. kBadInput: kTime on an
// animation with a single key time (zero duration: nothing to mirror); malformed data.
Result<MirrorReport> mirror(Document& doc, const MirrorOptions& options);

}  // namespace anim
