// The document-level FK rotation: one joint turned at constant angular speed, written as an action.
#include "libanim/ops/fk_rotate.h"

#include <cmath>
#include <numbers>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/math/transform.h"
#include "libanim/track/frame_grid.h"

namespace anim {

Result<FkRotateReport> fk_rotate(Document& doc, const FkRotateOptions& options) {
  const glm::vec3 axis = options.axis;
  if (!std::isfinite(axis.x) || !std::isfinite(axis.y) || !std::isfinite(axis.z) || glm::length(axis) <= 0)
    return usage_error("--axis must be a non-zero, finite X,Y,Z");
  if (!std::isfinite(options.angle_deg)) return usage_error("--angle must be a finite number of degrees");
  if (!std::isfinite(options.speed_rad_per_s) || options.speed_rad_per_s <= 0) return usage_error("--speed must be > 0 rad/s");
  if (options.duration_s && (!std::isfinite(*options.duration_s) || *options.duration_s <= 0))
    return usage_error("--duration must be > 0 s");
  if (options.keys != 0 && options.keys < 2) return usage_error("--keys must be at least 2");
  auto node = find_node(doc, options.joint, "--joint");
  if (!node) return node.error();
  ANIM_TRY(check_animatable(doc, *node));
  // One key per 90 degrees, estimated in double and checked before any conversion to int (1e308
  // degrees must not reach a cast).
  const double quarter_turns = std::ceil(std::fabs(options.angle_deg) / 90.0 - 1e-9);
  if (options.keys == 0)
    ANIM_TRY(check_key_budget(quarter_turns + 1, quarter_turns + 1,
                              "--angle " + format_quantity(options.angle_deg) + " at one key per 90 degrees", ErrorCode::kUsage));
  else
    ANIM_TRY(check_key_budget(options.keys, options.keys, "--keys " + std::to_string(options.keys), ErrorCode::kUsage));
  const int keys = options.keys ? options.keys : std::max(2, 1 + static_cast<int>(quarter_turns));
  const double angle_rad = options.angle_deg * (std::numbers::pi / 180.0);  // never overflows for finite degrees
  double duration_s = options.duration_s ? *options.duration_s : std::fabs(angle_rad) / options.speed_rad_per_s;
  duration_s = std::max(duration_s, kMinDurationS);
  ANIM_TRY(check_float_time(duration_s,
                            options.duration_s ? "--duration " + format_quantity(duration_s) + " s"
                                               : "--angle " + format_quantity(options.angle_deg) + " at " +
                                                     format_quantity(options.speed_rad_per_s) + " rad/s, a turn of " +
                                                     format_quantity(duration_s) + " s,",
                            ErrorCode::kUsage));
  auto start = start_pose(doc, options.animation, options.at_s);
  if (!start) return start.error();

  const glm::vec3 unit_axis = glm::normalize(axis);
  const JointFrames frames = joint_frames(doc, start->tree, start->pose, *node);
  const glm::quat start_rotation = start->pose.local[*node].rotation;
  std::vector<float> times;
  std::vector<glm::quat> rotations;
  times.reserve(keys);
  rotations.reserve(keys);
  for (int k = 0; k < keys; ++k) {
    const double f = static_cast<double>(k) / (keys - 1);
    times.push_back(static_cast<float>(k == keys - 1 ? duration_s : duration_s * f));
    // Reduced modulo 4 pi (the quaternion's period) in double, so that the float angle stays exact
    // enough and in range for any finite --angle.
    const double turn_rad = std::fmod(angle_rad * f, 4 * std::numbers::pi);
    const glm::quat turn = glm::angleAxis(static_cast<float>(turn_rad), unit_axis);
    rotations.push_back(turn_local(start_rotation, turn, options.space, frames));
    if (k > 0 && !(times[k] > times[k - 1]))
      return usage_error("--keys " + std::to_string(keys) + " over " + format_seconds(duration_s) +
                   ": the key times are too close for float times to keep them increasing");
  }

  Clip clip;
  const std::string joint_name = node_name(doc, *node);
  clip.name = options.name.empty() ? "FK " + (joint_name.empty() ? "node " + std::to_string(*node) : joint_name) : options.name;
  clip.tracks.push_back(rotation_track(times, rotations));
  clip.channels.push_back(Channel{0, *node, TrackPath::kRotation, -1});
  if (start->animation >= 0) add_hold_tracks(start->clip, start->pose, times.back(), {{*node, TrackPath::kRotation}}, clip);

  FkRotateReport report;
  report.node = *node;
  report.label = node_label(doc, *node);
  report.duration_s = times.back();
  report.keys = keys;
  report.animation = append_action(doc, clip, options.play);
  return report;
}

}  // namespace anim
