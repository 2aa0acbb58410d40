// fk-rotate's operation: an action in which one joint turns by a rotation and its children follow.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/result.h"
#include "libanim/fk/fk.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"

namespace anim {

struct FkRotateOptions {
  std::string joint;                 // node name, or index when no node has that name (node_names.h)
  glm::vec3 axis{0.0f, 0.0f, 1.0f};  // any non-zero length, in `space`
  double angle_deg = 0;
  RotationSpace space = RotationSpace::kWorld;
  std::string animation;  // start pose: this animation at at_s; empty: the rest pose (with at_s: the only one)
  std::optional<double> at_s;
  double speed_rad_per_s = kDefaultSpeedRadPerS;  // > 0; duration = |angle| / speed
  std::optional<double> duration_s;               // > 0, instead of the speed
  // 2..kMaxKeysPerTrack, exactly; 0: one key per 90 degrees or less, at least 2, then slerp samples
  // so that neighbours are at most kMaxKeyAngle_deg apart (track/rotation_spacing.h)
  int keys = 0;
  std::string name;  // of the new animation; empty: "FK <joint's name>" ("FK node 7")
  PlayInfo play;     // written into the new animation's extras (an action of weight 4)
  // Joint limits (the paper's bend limits, section 5.1.5, as ik-solve reads them): node extras, then
  // a limits file's contents overriding them (gltf/joint_limits.h).
  std::optional<std::string> limits_text;
  std::string limits_file;  // its name, for messages
  // A turn the limits cut is a warning; with `strict`, the error instead (kBadInput, no animation).
  bool strict = false;
};

struct FkRotateReport {
  int animation = -1;        // index of the new animation
  int node = -1;             // the joint's node
  int start_animation = -1;  // the start pose's animation (-1: the rest pose)
  std::string label;         // how messages name it (node_label)
  double duration_s = 0;
  int keys = 0;                   // keys of the joint's track
  double limit_cut_deg = 0;       // the most any key was turned back to stay inside the joint's limits
  std::vector<Warning> warnings;  // a turn the limits cut: by how much, and at which time
};

// Appends an animation: the joint's rotation track from its start rotation to the requested rotation
// times it (in `space`), at constant angular speed; without `keys`, neighbouring keys at most
// kMaxKeyAngle_deg apart, so that players that lerp quaternion components (Blender's importer) show
// the turn within kPlayerAgreement_deg of glTF's slerp (docs/players.md). A joint with limits has every key projected
// into them (ik/limits.h project_to_limit): the turn stops at the limit, the key times stay those of the requested
// turn, and the report's warning says how many degrees were cut (the error, with `strict`). With --anim the other
// channels of that animation are held at their start values, so the new action alone shows the start pose around the
// turn. Errors (kUsage): an unknown joint or animation, a zero/non-finite axis, a non-finite angle, a speed, duration
// or key count out of range, --at without --anim; an angle whose default key count (one per kMaxKeyAngle_deg or less)
// passes kMaxKeysPerTrack, or a duration beyond float range (both with the estimate). kUnsupported: the joint has a
// matrix (glTF forbids animating it). kBadInput: malformed nodes or animation data, malformed limits in node extras, a
// turn cut by the limits with `strict`; kUsage: a malformed limits file.
Result<FkRotateReport> fk_rotate(Document& doc, const FkRotateOptions& options);

}  // namespace anim
