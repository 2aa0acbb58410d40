// fk-rotate's operation: an action in which one joint turns by a rotation and its children follow.
// Also the pieces it shares with ik_solve: the start pose, hold tracks, writing an action.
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

namespace anim {

inline constexpr double kDefaultSpeedRadPerS = 3.0;  // the paper's angular speed
// Shortest animation written, so that key times stay strictly increasing when nothing turns.
inline constexpr double kMinDurationS = 1.0 / 30.0;

struct FkRotateOptions {
  std::string joint;               // node name, or index when no node has that name (node_names.h)
  glm::vec3 axis{0.0f, 0.0f, 1.0f};  // any non-zero length, in `space`
  double angle_deg = 0;
  RotationSpace space = RotationSpace::kWorld;
  std::string animation;           // start pose: this animation at at_s; empty: the rest pose
  std::optional<double> at_s;
  double speed_rad_per_s = kDefaultSpeedRadPerS;  // > 0; duration = |angle| / speed
  std::optional<double> duration_s;               // > 0, instead of the speed
  int keys = 0;                                    // 2..kMaxKeysPerTrack; 0: one key per 90 degrees or less, at least 2
  std::string name;                                // of the new animation; empty: "FK <joint's name>" ("FK node 7")
  PlayInfo play;                                   // written into the new animation's extras (an action of weight 4)
};

struct FkRotateReport {
  int animation = -1;  // index of the new animation
  int node = -1;       // the joint's node
  std::string label;   // how messages name it (node_label)
  double duration_s = 0;
  int keys = 0;
};

// Appends an animation: the joint's rotation track from its start rotation to the requested rotation
// times it (in `space`), at constant angular speed. With --anim the other channels of that animation
// are held at their start values, so the new action alone shows the start pose around the turn.
// Errors (kUsage): an unknown joint or animation, a zero/non-finite axis, a non-finite angle, a speed,
// duration or key count out of range, --at without --anim; an angle whose default key count (one per
// 90 degrees) passes kMaxKeysPerTrack, or a duration beyond float range (both with the estimate). kUnsupported: the joint has a matrix
// (glTF forbids animating it). kBadInput: malformed nodes or animation data.
Result<FkRotateReport> fk_rotate(Document& doc, const FkRotateOptions& options);

// ---- shared with ik_solve ----

// The start pose: the rest pose, or animation `animation` sampled at at_s (default 0 s; kUsage when
// negative, non-finite or beyond float range).
struct StartPose {
  NodeTree tree;
  Pose pose;
  int animation = -1;  // -1: the rest pose
  Clip clip;           // that animation, when there is one
};
Result<StartPose> start_pose(const Document& doc, const std::string& animation, std::optional<double> at_s);

// The world frames of `node`'s parent and of the model frame (the parent of the root joint of the
// first skin that holds the node; the scene itself when no skin does), for the given pose.
JointFrames joint_frames(const Document& doc, const NodeTree& tree, const Pose& pose, int node);
// World matrix of the model frame as above.
glm::mat4 model_frame(const Document& doc, const NodeTree& tree, const Pose& pose, int node);
// The topmost joint of the first skin holding `node` on its path to the root (`node` itself when it
// is that joint); -1 when no skin holds it.
int skin_root_above(const Document& doc, const NodeTree& tree, int node);


// kUnsupported when the node has a "matrix" (an animated node must use TRS).
Result<void> check_animatable(const Document& doc, int node);

// The channels of `source` (translation, rotation, scale) held constant at the pose's values over
// [0, end_s], except the (node, path) pairs in `skip`; appended to `out`.
void add_hold_tracks(const Clip& source, const Pose& pose, float end_s,
                     const std::set<std::pair<int, TrackPath>>& skip, Clip& out);

// A LINEAR rotation track over the given times and unit quaternions (consecutive keys made to lie in
// one hemisphere, so glTF's shortest-path slerp follows them).
Track rotation_track(const std::vector<float>& times, const std::vector<glm::quat>& rotations);

// Appends the clip as a new animation with the play info in its extras; returns its index.
int append_action(Document& doc, const Clip& clip, const PlayInfo& play);

}  // namespace anim
