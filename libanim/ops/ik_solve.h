// ik-solve's operation: an action that moves a joint chain from the start pose until the effector
// reaches a target (the paper's CCD variant), or that bakes IK toward a moving target frame by frame.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/progress.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/ik/ccd.h"
#include "libanim/ops/common.h"

namespace anim {

enum class TargetSpace { kWorld, kModel };

// A moving target: positions at increasing times (seconds), linearly interpolated between keys.
struct TargetTrack {
  std::vector<float> times;
  std::vector<glm::vec3> positions;
};

// Parses a --target-track file: { "times": [t0, t1, ...], "positions": [[x, y, z], ...] } with as many
// positions as times, times finite, >= 0 and strictly increasing, positions finite. Errors (kUsage)
// name the file and the JSON pointer inside it.
Result<TargetTrack> parse_target_track(std::string_view text, const std::string& file_name);

struct IkSolveOptions {
  std::string effector;  // node name, or index when no node has that name (node_names.h)
  // Exactly one of: a fixed target, a target track, a target node (animated by `animation`).
  std::optional<glm::vec3> target;
  std::optional<TargetTrack> target_track;
  std::string target_node;
  TargetSpace target_space = TargetSpace::kWorld;  // of target and target_track

  CcdOrder order = CcdOrder::kOldestFirst;
  double clamp_deg = 15;   // > 0 (the paper found 10-20 good)
  int chain = 0;           // bones above the effector that turn; 0: the paper's estimate
  int max_iterations = 0;  // 1..kMaxIterations; 0: the paper's estimate, extended while the effector gets nearer
  std::optional<double> tolerance;         // > 0, world units; default kDefaultToleranceFraction of the model's size
  std::optional<std::string> limits_text;  // a --limits file's contents, overriding node extras
  std::string limits_file;                 // its name, for error messages

  // Start pose (and, for a moving target, the pose of every frame); empty: the rest pose, or the
  // file's only animation when at_s or target_node needs one.
  std::string animation;
  std::optional<double> at_s;  // time of the start pose (not with a moving target)
  double speed_rad_per_s = kDefaultSpeedRadPerS;
  std::optional<double> duration_s;
  // 2..kMaxKeysPerTrack: keys of a fixed-target animation, exactly; 0: two, then slerp samples so
  // that neighbours are at most kMaxKeyAngle_deg apart (track/rotation_spacing.h)
  int keys = 0;
  double fps = 30;   // > 0: frames of a moving-target bake (at most kMaxKeysPerTrack)
  std::string name;  // empty: "IK <effector>"
  PlayInfo play;
  ProgressFn progress;  // frames solved of a moving target (once per chain length tried)
};

// Fraction of the model's size (the diagonal of the box around every node's origin in the start pose)
// that the default tolerance is.
inline constexpr double kDefaultToleranceFraction = 1e-3;
// Largest --max-iter: a fixed budget of iterations per solve (the automatic budget stops at
// kIterationCap).
inline constexpr int kMaxIterations = 100000;

struct IkFrame {
  double time_s = 0;
  IkResult result;
};

struct IkSolveReport {
  std::string effector;  // its node name ("" when it has none)
  int effector_node = -1;
  std::string effector_label;      // node_label: 'Hand' or node 7
  std::vector<std::string> chain;  // node names ("" when unnamed), oldest first
  std::vector<int> chain_nodes;    // their node indices
  bool chain_estimated = false;
  int chain_estimate = 0;  // the paper's estimate, before --chain auto lengthened it
  CcdOrder order = CcdOrder::kOldestFirst;
  double clamp_deg = 0;
  int max_iterations = 0;  // the budget per solve (per key or frame)
  bool iterations_estimated = false;
  double tolerance = 0;
  glm::vec3 target{0.0f};       // world; for a moving target, the last frame's
  bool reached = false;         // every frame (or the final key) within tolerance
  double distance = 0;          // the final key's, or the largest over the frames
  int iterations = 0;           // of the final solve, or the largest over the frames
  std::vector<IkFrame> frames;  // one per key (fixed target) or per frame (moving target)
  int animation = -1;
  int start_animation = -1;  // the start pose's animation (-1: the rest pose)
  double duration_s = 0;
  std::vector<Warning> warnings;
  std::string miss;  // when not reached: how far, with which chain (a warning, or the --strict error)
};

// Appends the animation. For a fixed target its keys are IK solutions for the target moved along the
// straight line from the effector's start position (key k of K at fraction k/(K-1)), each solved from
// the previous one, so the last key is the solution; the duration is the largest angle a joint turns
// at the speed (or duration_s). For a moving target, every frame (fps, plus the exact end) is solved
// from the previous frame's solution and baked; with `animation` the frame's other joints take that
// animation's pose, and its other channels are copied into the new one. Without `keys` (and always
// for a moving target) the chain's tracks get slerp samples wherever neighbouring keys are more than
// kMaxKeyAngle_deg apart, for players that lerp quaternion components (docs/players.md).
// The chain: --chain N bones, or (auto) the paper's estimate from the first target; when that chain
// does not reach, it grows one bone at a time up to the root joint of the skin holding the effector
// (the root of the hierarchy when none does, or when the effector is that root) before giving up.
// An unreachable target is not an error (reached = false, and `miss` says how far, with which chain).
// Bounds (kUsage, with the estimate): keys and moving-target frames at most kMaxKeysPerTrack, a
// duration within float range. Errors (kUsage): unknown effector, target
// node or animation; a chain longer than the path to the root; clamp, tolerance, speed, duration,
// keys, fps or iterations out of range; a non-finite target; not exactly one target; malformed limits
// file. kBadInput: malformed limits in node extras, malformed glTF. kUnsupported: a chain node with a
// matrix.
Result<IkSolveReport> ik_solve(Document& doc, const IkSolveOptions& options);

// The report as JSON text (the --report file).
std::string ik_report_json(const IkSolveReport& report);
// One line for -v.
std::string ik_report_line(const IkSolveReport& report);

}  // namespace anim
