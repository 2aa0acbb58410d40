// The document-level FK rotation: one joint turned at constant angular speed, written as an action.
#include "libanim/ops/fk_rotate.h"

#include <cmath>
#include <numbers>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/joint_limits.h"
#include "libanim/gltf/node_names.h"
#include "libanim/math/quat.h"
#include "libanim/math/transform.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/rotation_spacing.h"

namespace anim {
namespace {

// Keys turned further than this past a limit count as cut (the slack within_limit allows).
constexpr double kLimitSlack_rad = 1e-4;

// The joint's limit, from its node extras or the limits file; nullopt when it has none.
Result<std::optional<JointLimit>> joint_limit(const Document& doc, const NodeTree& tree, int node,
                                              const FkRotateOptions& options) {
  ANIM_TRY_ASSIGN(std::vector<std::optional<JointLimit>> limits, read_joint_limits(doc, tree));
  if (options.limits_text) ANIM_TRY(apply_limits_file(doc, tree, *options.limits_text, options.limits_file, limits));
  return limits[static_cast<std::size_t>(node)];
}

// Projects every key into the limit; the report gets the largest cut and, when there is one, the
// warning (or the error, with `strict`) naming the joint, the degrees and the first time cut.
Result<void> clamp_to_limit(const JointLimit& limit, const std::vector<float>& times, std::vector<glm::quat>& rotations,
                            const FkRotateOptions& options, FkRotateReport& report, const std::string& pointer) {
  double cut_rad = 0;
  float first_cut_s = -1;
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    const glm::quat inside = project_to_limit(limit, rotations[k]);
    const double cut = quat_angle_rad(rotations[k], inside);
    if (cut > kLimitSlack_rad && first_cut_s < 0) first_cut_s = times[k];
    cut_rad = std::max(cut_rad, cut);
    rotations[k] = inside;
  }
  if (!(cut_rad > kLimitSlack_rad)) return {};
  report.limit_cut_deg = cut_rad * 180.0 / std::numbers::pi;
  const std::string message = "joint " + report.label + " reaches its limits" +
                              (options.limits_text ? " (" + options.limits_file + ")" : std::string()) + " at " +
                              format_seconds(first_cut_s) + ": the turn is cut by up to " +
                              format_quantity(report.limit_cut_deg, 4) + " deg";
  if (options.strict) return bad_input_error(message + " (`strict`)", pointer);
  report.warnings.push_back(Warning{message, pointer, {}});
  return {};
}

Result<void> check_options(const FkRotateOptions& options) {
  const glm::vec3 axis = options.axis;
  if (!std::isfinite(axis.x) || !std::isfinite(axis.y) || !std::isfinite(axis.z) || glm::length(axis) <= 0)
    return usage_error("`axis` must be a non-zero, finite X,Y,Z");
  if (!std::isfinite(options.angle_deg)) return usage_error("`angle_deg` must be a finite number of degrees");
  if (!std::isfinite(options.speed_rad_per_s) || options.speed_rad_per_s <= 0)
    return usage_error("`speed_rad_per_s` must be > 0 rad/s");
  if (options.duration_s && (!std::isfinite(*options.duration_s) || *options.duration_s <= 0))
    return usage_error("`duration_s` must be > 0 s");
  if (options.keys != 0 && options.keys < 2) return usage_error("`keys` must be at least 2");
  return {};
}

}  // namespace

namespace {

// The key count and duration of a turn, within the key budget and float time.
struct TurnPlan {
  int keys = 0;
  double duration_s = 0;
};

Result<TurnPlan> plan_turn(const FkRotateOptions& options) {
  // One key per 90 degrees (slerp's shortest path follows them), then each quarter spaced for players
  // that lerp components (at most ceil(90 / kMaxKeyAngle_deg) parts); estimated in double and checked
  // before any conversion to int (1e308 degrees must not reach a cast).
  const double quarter_turns = std::ceil(std::fabs(options.angle_deg) / 90.0 - 1e-9);
  const double spaced_keys = quarter_turns * std::ceil(90.0 / kMaxKeyAngle_deg) + 1;
  if (options.keys == 0)
    ANIM_TRY(check_key_budget(spaced_keys, spaced_keys,
                              "`angle_deg` " + format_quantity(options.angle_deg) + " at one key per " +
                                  format_quantity(kMaxKeyAngle_deg) + " degrees or less",
                              ErrorCode::kUsage));
  else
    ANIM_TRY(check_key_budget(options.keys, options.keys, "`keys` " + std::to_string(options.keys), ErrorCode::kUsage));
  TurnPlan plan;
  plan.keys = options.keys ? options.keys : std::max(2, 1 + static_cast<int>(quarter_turns));
  const double angle_rad = options.angle_deg * (std::numbers::pi / 180.0);  // never overflows for finite degrees
  double duration_s = options.duration_s ? *options.duration_s : std::fabs(angle_rad) / options.speed_rad_per_s;
  duration_s = std::max(duration_s, kMinDurationS);
  plan.duration_s = duration_s;
  ANIM_TRY(check_float_time(duration_s,
                            options.duration_s ? "`duration_s` " + format_quantity(duration_s) + " s"
                                               : "`angle_deg` " + format_quantity(options.angle_deg) + " at " +
                                                     format_quantity(options.speed_rad_per_s) + " rad/s, a turn of " +
                                                     format_quantity(duration_s) + " s,",
                            ErrorCode::kUsage));
  return plan;
}

}  // namespace

Result<FkRotateReport> fk_rotate(Document& doc, const FkRotateOptions& options) {
  ANIM_TRY(check_options(options));
  auto node = find_node(doc, options.joint, "`joint`");
  if (!node) return node.error();
  ANIM_TRY(check_animatable(doc, *node));
  ANIM_TRY_ASSIGN(const TurnPlan plan, plan_turn(options));
  const int keys = plan.keys;
  const double duration_s = plan.duration_s;
  const double angle_rad = options.angle_deg * (std::numbers::pi / 180.0);
  auto start = start_pose(doc, options.animation, options.at_s);
  if (!start) return start.error();

  const glm::vec3 unit_axis = glm::normalize(options.axis);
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
      return usage_error("`keys` " + std::to_string(keys) + " over " + format_seconds(duration_s) +
                         ": the key times are too close for float times to keep them increasing");
  }

  FkRotateReport report;
  report.node = *node;
  report.start_animation = start->animation;
  report.label = node_label(doc, *node);
  ANIM_TRY_ASSIGN(const std::optional<JointLimit> limit, joint_limit(doc, start->tree, *node, options));
  if (limit) ANIM_TRY(clamp_to_limit(*limit, times, rotations, options, report, pointer_to("nodes", *node)));

  Clip clip;
  const std::string joint_name = node_name(doc, *node);
  clip.name =
      options.name.empty() ? "FK " + (joint_name.empty() ? "node " + std::to_string(*node) : joint_name) : options.name;
  clip.tracks.push_back(rotation_track(times, rotations));
  // Without --keys, slerp samples in every interval wider than kMaxKeyAngle_deg, so that players that
  // lerp quaternion components play the turn within kPlayerAgreement_deg of slerp.
  if (options.keys == 0)
    ANIM_TRY(space_rotation_keys(clip.tracks.back(), "`angle_deg` " + format_quantity(options.angle_deg)));
  clip.channels.push_back(Channel{0, *node, TrackPath::kRotation, -1});
  if (start->animation >= 0)
    add_hold_tracks(start->clip, start->pose, times.back(), {{*node, TrackPath::kRotation}}, clip);

  report.duration_s = times.back();
  report.keys = static_cast<int>(clip.tracks.front().key_count());
  report.animation = append_action(doc, clip, options.play);
  return report;
}

}  // namespace anim
