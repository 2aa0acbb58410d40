// The document-level FK rotation, and the start-pose and action-writing helpers ik_solve shares.
#include "libanim/ops/fk_rotate.h"

#include <cmath>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/math/transform.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Error usage(const std::string& message) { return make_error(ErrorCode::kUsage, message); }


}  // namespace

Result<StartPose> start_pose(const Document& doc, const std::string& animation, std::optional<double> at_s) {
  if (at_s && animation.empty()) return usage("--at needs --anim (the rest pose has no time)");
  if (at_s && (!std::isfinite(*at_s) || *at_s < 0)) return usage("--at must be a time >= 0 s");
  if (at_s) ANIM_TRY(check_float_time(*at_s, "--at " + format_quantity(*at_s) + " s", ErrorCode::kUsage));
  StartPose start;
  auto tree = read_node_tree(doc);
  if (!tree) return tree.error();
  start.tree = std::move(*tree);
  start.pose = rest_pose(start.tree);
  if (!animation.empty()) {
    auto index = find_animation(doc, animation);
    if (!index) return index.error();
    auto clip = read_clip(doc, *index);
    if (!clip) return clip.error();
    start.animation = *index;
    start.clip = std::move(*clip);
    apply_clip(start.clip, static_cast<float>(at_s.value_or(0.0)), start.pose);
  }
  return start;
}

int skin_root_above(const Document& doc, const NodeTree& tree, int node) {
  const std::size_t skins = count_of(doc.json, "skins");
  for (std::size_t s = 0; s < skins; ++s) {
    const Json& joints = doc.json["skins"][s].value("joints", Json::array());
    std::vector<bool> is_joint(tree.parents.size(), false);
    bool holds = false;
    for (const Json& j : joints) {
      if (!j.is_number_integer()) continue;
      const int k = j.get<int>();
      if (k < 0 || k >= static_cast<int>(is_joint.size())) continue;
      is_joint[k] = true;
      holds = holds || k == node;
    }
    if (!holds) continue;
    int root = node;
    for (int n = tree.parents[node]; n >= 0; n = tree.parents[n])
      if (is_joint[n]) root = n;
    return root;
  }
  return -1;
}

glm::mat4 model_frame(const Document& doc, const NodeTree& tree, const Pose& pose, int node) {
  const int root = skin_root_above(doc, tree, node);
  if (root < 0 || tree.parents[root] < 0) return glm::mat4(1.0f);
  std::vector<glm::mat4> world;
  world_matrices(tree.parents, pose.local, world);
  return world[tree.parents[root]];
}

JointFrames joint_frames(const Document& doc, const NodeTree& tree, const Pose& pose, int node) {
  std::vector<glm::mat4> world;
  world_matrices(tree.parents, pose.local, world);
  const int parent = tree.parents[node];
  return frames_of(parent >= 0 ? world[parent] : glm::mat4(1.0f), model_frame(doc, tree, pose, node));
}

Result<void> check_animatable(const Document& doc, int node) {
  if (doc.json["nodes"][node].contains("matrix"))
    return make_error(ErrorCode::kUnsupported, "the node has a matrix, and glTF forbids animating such a node; give it TRS instead",
                      pointer_to("nodes", node));
  return {};
}

void add_hold_tracks(const Clip& source, const Pose& pose, float end_s, const std::set<std::pair<int, TrackPath>>& skip,
                     Clip& out) {
  std::set<std::pair<int, TrackPath>> done = skip;
  for (const Channel& c : source.channels) {
    if (c.node < 0 || c.node >= static_cast<int>(pose.local.size())) continue;
    if (c.path != TrackPath::kTranslation && c.path != TrackPath::kRotation && c.path != TrackPath::kScale) continue;
    if (!done.insert({c.node, c.path}).second) continue;
    const Transform& t = pose.local[c.node];
    Track track;
    track.interpolation = Interpolation::kLinear;
    track.times = {0.0f, end_s};
    if (c.path == TrackPath::kRotation) {
      track.kind = ValueKind::kQuaternion;
      track.width = 4;
      const glm::quat q = glm::normalize(t.rotation);
      track.values = {q.x, q.y, q.z, q.w, q.x, q.y, q.z, q.w};
    } else {
      track.width = 3;
      const glm::vec3 v = c.path == TrackPath::kTranslation ? t.translation : t.scale;
      track.values = {v.x, v.y, v.z, v.x, v.y, v.z};
    }
    out.channels.push_back(Channel{static_cast<int>(out.tracks.size()), c.node, c.path, -1});
    out.tracks.push_back(std::move(track));
  }
}

Track rotation_track(const std::vector<float>& times, const std::vector<glm::quat>& rotations) {
  Track track;
  track.interpolation = Interpolation::kLinear;
  track.kind = ValueKind::kQuaternion;
  track.width = 4;
  track.times = times;
  glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    glm::quat q = glm::normalize(rotations[k]);
    if (k > 0 && glm::dot(q, previous) < 0) q = -q;
    previous = q;
    track.values.insert(track.values.end(), {q.x, q.y, q.z, q.w});
  }
  return track;
}

int append_action(Document& doc, const Clip& clip, const PlayInfo& play) {
  const int index = append_clip(doc, clip);
  write_play_info(doc, index, play);
  return index;
}

Result<FkRotateReport> fk_rotate(Document& doc, const FkRotateOptions& options) {
  const glm::vec3 axis = options.axis;
  if (!std::isfinite(axis.x) || !std::isfinite(axis.y) || !std::isfinite(axis.z) || glm::length(axis) <= 0)
    return usage("--axis must be a non-zero, finite X,Y,Z");
  if (!std::isfinite(options.angle_deg)) return usage("--angle must be a finite number of degrees");
  if (!std::isfinite(options.speed_rad_per_s) || options.speed_rad_per_s <= 0) return usage("--speed must be > 0 rad/s");
  if (options.duration_s && (!std::isfinite(*options.duration_s) || *options.duration_s <= 0))
    return usage("--duration must be > 0 s");
  if (options.keys != 0 && options.keys < 2) return usage("--keys must be at least 2");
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
  const double angle_rad = options.angle_deg * (kPi / 180.0);  // never overflows for finite degrees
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
    const double turn_rad = std::fmod(angle_rad * f, 4 * kPi);
    const glm::quat turn = glm::angleAxis(static_cast<float>(turn_rad), unit_axis);
    rotations.push_back(turn_local(start_rotation, turn, options.space, frames));
    if (k > 0 && !(times[k] > times[k - 1]))
      return usage("--keys " + std::to_string(keys) + " over " + format_seconds(duration_s) +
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
