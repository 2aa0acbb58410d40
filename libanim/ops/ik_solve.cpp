// The document-level IK: chain selection, the paper's estimates, key or frame solving, baking.
#include "libanim/ops/ik_solve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>

#include "libanim/core/format.h"
#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/joint_limits.h"
#include "libanim/gltf/node_names.h"
#include "libanim/math/quat.h"
#include "libanim/math/transform.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/rotation_spacing.h"

namespace anim {
namespace {

bool fits_float(double v) {
  return std::isfinite(v) && std::fabs(v) <= static_cast<double>(std::numeric_limits<float>::max());
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

glm::vec3 point(const glm::mat4& m, const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

glm::vec3 sample_target(const TargetTrack& track, float t) {
  const auto& times = track.times;
  if (t <= times.front()) return track.positions.front();
  if (t >= times.back()) return track.positions.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const float u = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return glm::mix(track.positions[k - 1], track.positions[k], u);
}

// The diagonal of the box around every node's origin.
float model_size(const std::vector<glm::mat4>& world) {
  if (world.empty()) return 0;
  glm::vec3 lo(world[0][3]), hi(world[0][3]);
  for (const glm::mat4& m : world) {
    lo = glm::min(lo, glm::vec3(m[3]));
    hi = glm::max(hi, glm::vec3(m[3]));
  }
  return glm::length(hi - lo);
}

const char* order_name(CcdOrder order) { return order == CcdOrder::kOldestFirst ? "oldest-first" : "tip-first"; }
const char* stop_name(IkStop stop) {
  switch (stop) {
    case IkStop::kReached:
      return "reached";
    case IkStop::kNoChange:
      return "no-change";
    case IkStop::kIterations:
      return "iterations";
  }
  return "iterations";
}

Result<void> check_options(const IkSolveOptions& o) {
  const int targets = (o.target ? 1 : 0) + (o.target_track ? 1 : 0) + (o.target_node.empty() ? 0 : 1);
  if (targets != 1) return usage_error("give exactly one of `target`, `target_track` and `target_node`");
  if (o.target && !finite(*o.target)) return usage_error("`target` must be three finite numbers X,Y,Z");
  if (!std::isfinite(o.clamp_deg) || o.clamp_deg <= 0 || o.clamp_deg > 180)
    return usage_error("`clamp_deg` must be in (0, 180] degrees");
  if (o.chain < 0) return usage_error("`chain` must be a number of bones >= 1, or auto");
  if (o.max_iterations < 0) return usage_error("`max_iterations` must be >= 1, or auto");
  if (o.tolerance && (!std::isfinite(*o.tolerance) || *o.tolerance <= 0)) return usage_error("`tolerance` must be > 0");
  if (!std::isfinite(o.speed_rad_per_s) || o.speed_rad_per_s <= 0)
    return usage_error("`speed_rad_per_s` must be > 0 rad/s");
  if (o.duration_s && (!std::isfinite(*o.duration_s) || *o.duration_s <= 0))
    return usage_error("`duration_s` must be > 0 s");
  if (o.tolerance && *o.tolerance > std::numeric_limits<float>::max())
    return usage_error("`tolerance` must be within float range");
  if (o.max_iterations > kMaxIterations)
    return usage_error("`max_iterations` must be at most " + std::to_string(kMaxIterations) + " iterations per solve");
  if (o.keys != 0 && o.keys < 2) return usage_error("`keys` must be at least 2");
  if (o.keys != 0) ANIM_TRY(check_key_budget(o.keys, o.keys, "`keys` " + std::to_string(o.keys), ErrorCode::kUsage));
  if (!std::isfinite(o.fps) || o.fps <= 0) return usage_error("`fps` must be > 0");
  const bool moving = o.target_track || !o.target_node.empty();
  if (moving && o.at_s)
    return usage_error(
        "`at_s` does not apply to a moving target: each frame takes the pose of `animation` at its own time");
  return {};
}

// "'Shoulder' > 'Arm' > node 7", oldest first.
std::string chain_text(const IkSolveReport& r) {
  std::string out;
  for (std::size_t j = 0; j < r.chain.size(); ++j) out += (j ? " > " : "") + node_label(r.chain_nodes[j], r.chain[j]);
  return out;
}

// The warning (or, with --strict, the error) for a target not reached: how far, and with which chain.
std::string miss_message(const IkSolveReport& r, int auto_limit, bool in_skin) {
  const std::size_t bones = r.chain.size();
  char head[200];
  if (r.frames.size() == 1 || r.frames.empty()) {
    std::snprintf(head, sizeof head, "the effector %s stops %.6g from the target (tolerance %.3g)",
                  r.effector_label.c_str(), r.distance, r.tolerance);
  } else {
    std::size_t missed = 0;
    for (const IkFrame& f : r.frames) missed += f.result.reached ? 0 : 1;
    std::snprintf(head, sizeof head,
                  "the effector %s misses the moving target at %zu of %zu frames, by up to %.6g (tolerance %.3g)",
                  r.effector_label.c_str(), missed, r.frames.size(), r.distance, r.tolerance);
  }
  std::string out = std::string(head) + " with a chain of " + std::to_string(bones) + " bone" +
                    (bones == 1 ? "" : "s") + " (" + chain_text(r) + ")";
  if (r.chain_estimated) {
    out += bones > static_cast<std::size_t>(r.chain_estimate)
               ? ", lengthened from the estimated " + std::to_string(r.chain_estimate)
               : ", as estimated";
    if (bones >= static_cast<std::size_t>(auto_limit))
      out += in_skin ? ", up to the skin's root joint" : ", up to the root";
  }
  return out + ": not reached";
}

std::vector<glm::quat> chain_rotations(const IkChain& chain) {
  std::vector<glm::quat> out;
  for (const Transform& t : chain.local) out.push_back(t.rotation);
  return out;
}

}  // namespace

Result<TargetTrack> parse_target_track(std::string_view text, const std::string& file_name) {
  const std::string prefix = "`target_track` " + file_name + ": ";
  auto parsed = parse_json_text(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  if (!parsed) {
    const std::string reason = parsed.error().message.substr(parsed.error().message.find(": ") + 2);
    return usage_error(prefix + "not valid JSON (" + reason + ")");
  }
  const Json j = std::move(*parsed);
  if (!j.is_object() || !j.contains("times") || !j.contains("positions") || !j["times"].is_array() ||
      !j["positions"].is_array())
    return usage_error(prefix + "expected { \"times\": [...], \"positions\": [[x, y, z], ...] }");
  const Json& times = j["times"];
  const Json& positions = j["positions"];
  if (times.empty()) return usage_error(prefix + "/times: needs at least one time");
  if (times.size() != positions.size())
    return usage_error(prefix + "/positions: " + std::to_string(positions.size()) + " positions for " +
                       std::to_string(times.size()) + " times");
  TargetTrack track;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string tk = "/times/" + std::to_string(k);
    if (!times[k].is_number() || !fits_float(times[k].get<double>()) || times[k].get<double>() < 0)
      return usage_error(prefix + tk + ": must be a time >= 0 s within float range");
    const float t = times[k].get<float>();
    if (k > 0 && !(t > track.times.back())) return usage_error(prefix + tk + ": times must increase strictly");
    track.times.push_back(t);
    const Json& p = positions[k];
    const std::string pk = "/positions/" + std::to_string(k);
    if (!p.is_array() || p.size() != 3) return usage_error(prefix + pk + ": must be [x, y, z]");
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!p[i].is_number() || !fits_float(p[i].get<double>()))
        return usage_error(prefix + pk + "/" + std::to_string(i) + ": must be a finite number within float range");
      v[i] = p[i].get<float>();
    }
    track.positions.push_back(v);
  }
  return track;
}

namespace {

// Everything fixed for a whole run: the start pose, the limits, the effector and the target, the
// frame times of a moving target and the first frame's pose and target.
struct Run {
  const Document* doc = nullptr;
  const IkSolveOptions* options = nullptr;
  StartPose start;
  std::vector<std::optional<JointLimit>> limits;
  int effector = -1;
  std::string effector_label;
  int target_node = -1;
  bool moving = false;
  glm::mat4 model{1.0f};           // the effector's model frame in the start pose (TargetSpace::kModel)
  std::vector<float> frame_times;  // of a moving target; empty for a fixed target
  Pose first;                      // the pose the first solve starts from
  glm::vec3 first_target{0.0f};
  std::vector<glm::mat4> world;  // world matrices of `first`
};

// How long the chain is and how far --chain auto may lengthen it.
struct ChainPlan {
  int bones = 0;
  int auto_limit = 0;
  bool in_skin = false;  // auto_limit stops at the root joint of the effector's skin
  bool estimated = false;
  int estimate = 0;
};

// One complete solve (every key or frame) with a chain of a given number of bones.
struct Attempt {
  std::vector<int> nodes;
  std::vector<Warning> warnings;
  float tolerance = 0;
  int max_iterations = 0;
  std::vector<IkFrame> frames;
  bool reached = false;
  double distance = 0;
  int iterations = 0;
  glm::vec3 target{0.0f};
  double duration_s = 0;
  std::vector<float> times;
  std::vector<std::vector<glm::quat>> rotations;  // per joint, per key

  void record(float t, const IkChain& chain) {
    times.push_back(t);
    for (std::size_t j = 0; j < chain.local.size(); ++j) rotations[j].push_back(chain.local[j].rotation);
  }
};

// The effector, the target node, the start pose and the joint limits.
Result<void> resolve_nodes(const Document& doc, const IkSolveOptions& options, Run& run) {
  run.doc = &doc;
  run.options = &options;
  ANIM_TRY_ASSIGN(run.effector, find_node(doc, options.effector, "`effector`"));
  if (!options.target_node.empty()) {
    ANIM_TRY_ASSIGN(run.target_node, find_node(doc, options.target_node, "`target_node`"));
  }
  run.moving = options.target_track || run.target_node >= 0;
  // A target node moves with an animation: given, or the file's only one.
  ANIM_TRY_ASSIGN(
      run.start,
      start_pose(doc, options.animation, options.at_s,
                 run.target_node >= 0 ? "`target_node` needs `animation`, the animation that moves the node" : ""));
  ANIM_TRY_ASSIGN(run.limits, read_joint_limits(doc, run.start.tree));
  if (options.limits_text)
    ANIM_TRY(apply_limits_file(doc, run.start.tree, *options.limits_text, options.limits_file, run.limits));
  run.effector_label = node_label(doc, run.effector);
  run.model = model_frame(doc, run.start.tree, run.start.pose, run.effector);
  return {};
}

// The pose a frame at time t starts from: the animation's pose (or the rest pose) there.
Pose frame_pose(const Run& run, float t) {
  Pose pose = rest_pose(run.start.tree);
  if (run.start.animation >= 0) apply_clip(run.start.clip, t, pose);
  return pose;
}

// World target of a frame: the fixed target, from the track (in its space) or the target node.
glm::vec3 world_target(const Run& run, float t, const Pose& pose) {
  const IkSolveOptions& options = *run.options;
  if (options.target)
    return options.target_space == TargetSpace::kModel ? point(run.model, *options.target) : *options.target;
  if (options.target_track) {
    const glm::vec3 p = sample_target(*options.target_track, t);
    return options.target_space == TargetSpace::kModel
               ? point(model_frame(*run.doc, run.start.tree, pose, run.effector), p)
               : p;
  }
  std::vector<glm::mat4> world;
  local_to_world(run.start.tree.parents, pose.local, world);
  return glm::vec3(world[run.target_node][3]);
}

// Frame times of a moving target (the fixed target has one "frame": the start pose). Their number
// is estimated in double and checked before the loop: --fps 1e9 over a long track must be refused,
// not allocated; then frame_grid's key times (its end rule: kEndSnap_frames).
Result<std::vector<float>> moving_frame_times(const Run& run) {
  const IkSolveOptions& options = *run.options;
  float t0, t1;
  if (options.target_track) {
    t0 = options.target_track->times.front();
    t1 = options.target_track->times.back();
  } else {
    t0 = run.start.clip.start_s();
    t1 = run.start.clip.end_s();
  }
  const double span_s = double(t1) - double(t0);
  ANIM_TRY_ASSIGN(const std::size_t frames, bounded_grid_keys(span_s, options.fps,
                                                              "`fps` " + format_quantity(options.fps) + " over " +
                                                                  format_quantity(span_s) + " s of moving target",
                                                              ErrorCode::kUsage));
  static_cast<void>(frames);  // the grid's key count is at most this
  return frame_key_times(t0, t1, options.fps);
}

// The first frame: its times (moving target), pose, target and world matrices.
Result<void> resolve_first_frame(Run& run) {
  if (run.moving) {
    ANIM_TRY_ASSIGN(run.frame_times, moving_frame_times(run));
  }
  run.first = run.moving ? frame_pose(run, run.frame_times.front()) : run.start.pose;
  run.first_target = world_target(run, run.moving ? run.frame_times.front() : 0.0f, run.first);
  if (!finite(run.first_target)) return usage_error("the target is not a finite point");
  local_to_world(run.start.tree.parents, run.first.local, run.world);
  return {};
}

// The chain's length: --chain N, or the paper's estimate within the skeleton (auto).
Result<ChainPlan> plan_chain(const Run& run) {
  const Document& doc = *run.doc;
  const NodeTree& tree = run.start.tree;
  const int effector = run.effector;
  // The chain may climb as far as the first ancestor with a matrix (glTF forbids animating one).
  int above = 0;
  for (int n = tree.parents[effector]; n >= 0 && !doc.json["nodes"][n].contains("matrix"); n = tree.parents[n]) ++above;
  const int all_above = ancestor_count(tree.parents, effector);
  if (all_above == 0)
    return usage_error("`effector` " + run.effector_label + " has no parent joint to turn",
                       pointer_to("nodes", effector));
  if (above == 0) ANIM_TRY(check_animatable(doc, tree.parents[effector]));
  // --chain auto stays within the skeleton: up to the root joint of the skin holding the effector
  // (when the effector is not that root itself), else up to the root of the hierarchy.
  ChainPlan plan;
  plan.auto_limit = above;
  const int skin_root = skin_root_above(doc, tree, effector);
  plan.in_skin = skin_root >= 0 && skin_root != effector;
  if (plan.in_skin) {
    int depth = 0;
    for (int n = effector; n != skin_root; n = tree.parents[n]) ++depth;
    plan.auto_limit = std::min(above, depth);
  }
  plan.bones = run.options->chain;
  if (plan.bones == 0) {
    std::vector<glm::vec3> path{glm::vec3(run.world[effector][3])};
    int n = tree.parents[effector];
    for (int k = 0; k < plan.auto_limit; ++k, n = tree.parents[n]) path.emplace_back(run.world[n][3]);
    plan.bones = estimate_chain_length(path, run.first_target);
    plan.estimated = true;
    plan.estimate = plan.bones;
  } else if (plan.bones > all_above) {
    return usage_error("`chain` " + std::to_string(plan.bones) + ": the effector " + run.effector_label + " has only " +
                           std::to_string(all_above) + " node" + (all_above == 1 ? "" : "s") + " above it",
                       pointer_to("nodes", effector));
  }
  return plan;
}

// The chain of `bones` bones above the effector in the first pose, when every joint of it can turn.
Result<NodeChain> usable_chain(const Run& run, int bones) {
  const Document& doc = *run.doc;
  NodeChain nc = chain_above(run.start.tree.parents, run.first.local, run.effector, bones);
  for (const int n : nc.nodes) {
    ANIM_TRY(check_animatable(doc, n));
    const glm::vec3 s = run.first.local[n].scale;
    if (s.x == 0 || s.y == 0 || s.z == 0)
      return unsupported_error("a joint with zero scale cannot turn the chain", pointer_to("nodes", n));
  }
  if (run.target_node >= 0)
    for (int n = run.target_node; n >= 0; n = run.start.tree.parents[n])
      if (n == nc.nodes.front())
        return usage_error("`target_node` " + node_label(doc, run.target_node) +
                               " hangs below the chain, so it would move with it; use a shorter `chain`",
                           pointer_to("nodes", run.target_node));
  return nc;
}

// The solver's options for the chain: its limits (the chain moved into them first), the tolerance
// and the iteration budget. Records the warnings, tolerance and budget in the attempt.
IkOptions solver_options(const Run& run, NodeChain& nc, Attempt& a) {
  const IkSolveOptions& options = *run.options;
  IkOptions ik;
  ik.order = options.order;
  ik.clamp_rad = static_cast<float>(options.clamp_deg * std::numbers::pi / 180.0);
  for (const int n : nc.nodes) ik.limits.push_back(run.limits[n]);
  if (std::none_of(ik.limits.begin(), ik.limits.end(), [](const auto& l) { return l.has_value(); })) ik.limits.clear();
  for (std::size_t j = 0; j < ik.limits.size(); ++j)
    if (ik.limits[j] && !within_limit(*ik.limits[j], nc.chain.local[j].rotation))
      a.warnings.push_back(make_warning("joint " + node_label(*run.doc, nc.nodes[j]) +
                                        " starts outside its limits; it is moved into them first"));
  for (std::size_t j = 0; j < ik.limits.size(); ++j)
    if (ik.limits[j]) nc.chain.local[j].rotation = project_to_limit(*ik.limits[j], nc.chain.local[j].rotation);
  const auto positions = joint_positions(nc.chain);
  float chain_length = 0;
  for (std::size_t i = 1; i < positions.size(); ++i) chain_length += glm::length(positions[i] - positions[i - 1]);
  if (options.tolerance) {
    ik.tolerance = static_cast<float>(*options.tolerance);
  } else {
    float size = model_size(run.world);
    if (!(size > 0)) size = chain_length;
    ik.tolerance = size > 0 ? static_cast<float>(kDefaultToleranceFraction * size) : 1e-6f;
  }
  a.tolerance = ik.tolerance;
  // The budget per solve: the paper's estimate from the first target, extended while progress is made.
  if (options.max_iterations > 0) {
    ik.max_iterations = options.max_iterations;
    ik.budget = IkBudget::kFixed;
  } else {
    ik.max_iterations = estimate_iterations(positions.front(), positions.back(), run.first_target, ik.clamp_rad);
    ik.budget = IkBudget::kExtendWhileNearer;
  }
  a.max_iterations = ik.max_iterations;
  return ik;
}

// The fixed target's motion duration: --duration, or the largest angle a joint turns from the start
// to the solution at --speed; at least kMinDurationS and a float time.
Result<double> motion_duration(const IkSolveOptions& options, const IkChain& from, const IkChain& to) {
  double largest = 0;
  for (std::size_t j = 0; j < from.local.size(); ++j)
    largest = std::max(largest, quat_angle_rad(from.local[j].rotation, to.local[j].rotation));
  double duration = options.duration_s ? *options.duration_s : largest / options.speed_rad_per_s;
  duration = std::max(duration, kMinDurationS);
  ANIM_TRY(check_float_time(duration,
                            options.duration_s ? "`duration_s` " + format_quantity(duration) + " s"
                                               : "at `speed_rad_per_s` " + format_quantity(options.speed_rad_per_s) +
                                                     " rad/s, a motion of " + format_quantity(duration) + " s,",
                            ErrorCode::kUsage));
  return duration;
}

// A fixed target: `keys` - 1 solves towards points on the line from the effector to the target, each
// from the previous one, keyed over the motion's duration after the start key.
Result<void> solve_keys(const Run& run, NodeChain& nc, const IkOptions& ik, Attempt& a) {
  const IkSolveOptions& options = *run.options;
  const int keys = options.keys != 0 ? options.keys : 2;  // 0: two, spaced afterwards (see ik_solve)
  const glm::vec3 from = effector_position(nc.chain);
  const IkChain start_chain = nc.chain;
  std::vector<IkChain> solved;
  for (int k = 1; k < keys; ++k) {
    const float f = static_cast<float>(k) / static_cast<float>(keys - 1);
    const glm::vec3 target = k == keys - 1 ? run.first_target : glm::mix(from, run.first_target, f);
    IkOptions key_options = ik;
    if (k < keys - 1 && options.max_iterations == 0)
      key_options.max_iterations =
          estimate_iterations(joint_positions(nc.chain).front(), effector_position(nc.chain), target, ik.clamp_rad);
    const IkResult r = solve_ccd(nc.chain, target, key_options);
    a.frames.push_back(IkFrame{0, r});
    solved.push_back(nc.chain);
  }
  ANIM_TRY_ASSIGN(const double duration, motion_duration(options, start_chain, nc.chain));
  a.record(0.0f, start_chain);
  for (std::size_t k = 0; k < solved.size(); ++k) {
    const float t =
        k + 1 == solved.size() ? static_cast<float>(duration) : static_cast<float>(duration * (k + 1) / (keys - 1));
    if (!(t > a.times.back()))
      return usage_error("`keys` " + std::to_string(keys) + " over " + format_seconds(duration) +
                         ": the key times are too close for float times to keep them increasing");
    a.frames[k].time_s = t;
    a.record(t, solved[k]);
  }
  a.target = run.first_target;
  a.duration_s = a.times.back();
  const IkResult& last = a.frames.back().result;
  a.reached = last.reached;
  a.distance = last.distance;
  a.iterations = last.iterations;
  return {};
}

// A moving target: one solve per frame, from that frame's pose with the chain as the previous frame
// left it.
Result<void> solve_frames(const Run& run, int bones, const NodeChain& nc, const IkOptions& ik, Attempt& a) {
  a.reached = true;
  std::vector<glm::quat> previous = chain_rotations(nc.chain);
  for (std::size_t f = 0; f < run.frame_times.size(); ++f) {
    const float t = run.frame_times[f];
    const Pose pose = f == 0 ? run.first : frame_pose(run, t);
    const glm::vec3 target = f == 0 ? run.first_target : world_target(run, t, pose);
    if (!finite(target)) return usage_error("the target at " + format_seconds(t) + " is not a finite point");
    NodeChain frame = chain_above(run.start.tree.parents, pose.local, run.effector, bones);
    for (std::size_t j = 0; j < previous.size(); ++j) frame.chain.local[j].rotation = previous[j];
    const IkResult r = solve_ccd(frame.chain, target, ik);
    a.frames.push_back(IkFrame{t, r});
    a.reached = a.reached && r.reached;
    a.distance = std::max(a.distance, double(r.distance));
    a.iterations = std::max(a.iterations, r.iterations);
    a.target = target;
    previous = chain_rotations(frame.chain);
    a.record(t, frame.chain);
    if (run.options->progress) run.options->progress(f + 1, run.frame_times.size());
  }
  a.duration_s = a.times.back() - a.times.front();
  return {};
}

// One complete solve (every key or frame) with a chain of `bones` bones.
Result<Attempt> solve_with(const Run& run, int bones) {
  ANIM_TRY_ASSIGN(NodeChain nc, usable_chain(run, bones));
  Attempt a;
  a.nodes = nc.nodes;
  const IkOptions ik = solver_options(run, nc, a);
  a.rotations.resize(nc.nodes.size());
  if (!run.moving) {
    ANIM_TRY(solve_keys(run, nc, ik, a));
  } else {
    ANIM_TRY(solve_frames(run, bones, nc, ik, a));
  }
  return a;
}

// --chain auto: the paper's estimate first; when that chain does not reach, one bone more at a
// time up to auto_limit. A longer chain that cannot be used (a matrix, a zero scale, the target
// node inside it) ends the lengthening with the last usable attempt.
Result<Attempt> solve_chain(const Run& run, const ChainPlan& plan) {
  int bones = plan.bones;
  ANIM_TRY_ASSIGN(Attempt attempt, solve_with(run, bones));
  while (plan.estimated && !attempt.reached && bones < plan.auto_limit) {
    auto longer = solve_with(run, bones + 1);
    if (!longer) break;
    ++bones;
    attempt = std::move(*longer);
  }
  return attempt;
}

// The report of the attempt kept (its frames and warnings moved out of it).
void fill_report(const Document& doc, const Run& run, const ChainPlan& plan, Attempt& a, IkSolveReport& report) {
  report.effector = node_name(doc, run.effector);
  report.effector_node = run.effector;
  report.effector_label = run.effector_label;
  report.order = run.options->order;
  report.clamp_deg = run.options->clamp_deg;
  report.chain_estimated = plan.estimated;
  report.chain_estimate = plan.estimate;
  report.chain_nodes = a.nodes;
  for (const int n : a.nodes) report.chain.push_back(node_name(doc, n));
  report.warnings = std::move(a.warnings);
  report.tolerance = a.tolerance;
  report.max_iterations = a.max_iterations;
  report.iterations_estimated = run.options->max_iterations == 0;
  report.frames = std::move(a.frames);
  report.reached = a.reached;
  report.distance = a.distance;
  report.iterations = a.iterations;
  report.target = a.target;
  report.duration_s = a.duration_s;
  if (!report.reached) report.miss = miss_message(report, plan.auto_limit, plan.in_skin);
}

// The new action: a rotation track per chain joint, and the start pose around the chain.
Clip solved_clip(const Run& run, const IkSolveReport& report, const Attempt& a) {
  Clip clip;
  const std::string effector_name = report.effector.empty() ? "node " + std::to_string(run.effector) : report.effector;
  clip.name = run.options->name.empty() ? "IK " + effector_name : run.options->name;
  for (std::size_t j = 0; j < a.nodes.size(); ++j) {
    clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size()), a.nodes[j], TrackPath::kRotation, -1});
    clip.tracks.push_back(rotation_track(a.times, a.rotations[j]));
  }
  // A player that plays the new action alone must see the start pose around the chain: hold the
  // other channels of --anim (fixed target) or copy them (moving target).
  if (run.start.animation < 0) return clip;
  std::set<std::pair<int, TrackPath>> skip;
  for (const int n : a.nodes) skip.insert({n, TrackPath::kRotation});
  if (!run.moving) {
    add_hold_tracks(run.start.clip, run.start.pose, a.times.back(), skip, clip);
    return clip;
  }
  for (const Channel& c : run.start.clip.channels) {
    if (c.node < 0 ||
        (c.path != TrackPath::kTranslation && c.path != TrackPath::kRotation && c.path != TrackPath::kScale))
      continue;
    if (!skip.insert({c.node, c.path}).second) continue;
    Track track = run.start.clip.tracks[c.track];
    track.source = -1;
    clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size()), c.node, c.path, -1});
    clip.tracks.push_back(std::move(track));
  }
  return clip;
}

}  // namespace

namespace {

// Float arithmetic overflows for targets near float range (a squared distance past 3.4e38), and a
// key that is not a finite number would make the output invalid glTF: such a solve is refused.
Result<void> check_finite_keys(const Clip& clip) {
  const auto finite = [](float v) { return std::isfinite(v); };
  for (const Track& t : clip.tracks)
    if (!std::all_of(t.times.begin(), t.times.end(), finite) || !std::all_of(t.values.begin(), t.values.end(), finite))
      return unsupported_error(
          "the solve gave keys that are not finite numbers: the target is too far from the chain for float "
          "arithmetic (distances of about 1e19 or more)");
  return {};
}

}  // namespace

Result<IkSolveReport> ik_solve(Document& doc, const IkSolveOptions& options) {
  ANIM_TRY(check_options(options));
  Run run;
  ANIM_TRY(resolve_nodes(doc, options, run));
  ANIM_TRY(resolve_first_frame(run));
  ANIM_TRY_ASSIGN(const ChainPlan plan, plan_chain(run));
  ANIM_TRY_ASSIGN(Attempt attempt, solve_chain(run, plan));
  IkSolveReport report;
  fill_report(doc, run, plan, attempt, report);
  Clip clip = solved_clip(run, report, attempt);
  // The chain's tracks (the first ones) get slerp samples wherever neighbouring keys are more than
  // kMaxKeyAngle_deg apart, so that players that lerp quaternion components (Blender's importer)
  // show the solution within kPlayerAgreement_deg of glTF's slerp; not when --keys asks for a count.
  if (options.keys == 0 || run.moving)
    for (std::size_t j = 0; j < attempt.nodes.size(); ++j)
      ANIM_TRY(space_rotation_keys(clip.tracks[j], run.moving ? "the moving target's frames" : "the solved keys"));
  ANIM_TRY(check_finite_keys(clip));
  report.start_animation = run.start.animation;
  report.animation = append_action(doc, clip, options.play);
  return report;
}

std::string ik_report_json(const IkSolveReport& r) {
  Json j;
  j["effector"] = r.effector;
  j["effector_node"] = r.effector_node;
  j["chain"] = r.chain;
  j["chain_nodes"] = r.chain_nodes;
  j["chain_estimated"] = r.chain_estimated;
  if (r.chain_estimated) j["chain_estimate"] = r.chain_estimate;
  j["order"] = order_name(r.order);
  j["clamp_deg"] = r.clamp_deg;
  j["max_iterations"] = r.max_iterations;
  j["iterations_estimated"] = r.iterations_estimated;
  j["tolerance"] = r.tolerance;
  j["target"] = {r.target.x, r.target.y, r.target.z};
  j["reached"] = r.reached;
  j["distance"] = r.distance;
  j["iterations"] = r.iterations;
  j["animation"] = r.animation;
  j["duration_s"] = r.duration_s;
  Json frames = Json::array();
  for (const IkFrame& f : r.frames)
    frames.push_back({{"time_s", f.time_s},
                      {"reached", f.result.reached},
                      {"distance", f.result.distance},
                      {"start_distance", f.result.start_distance},
                      {"iterations", f.result.iterations},
                      {"stop", stop_name(f.result.stop)},
                      {"max_step_deg", f.result.max_step_rad * 180.0 / std::numbers::pi}});
  j["frames"] = std::move(frames);
  Json warnings = Json::array();
  for (const Warning& w : r.warnings) warnings.push_back(w.message);
  if (!r.miss.empty()) warnings.push_back(r.miss);
  j["warnings"] = std::move(warnings);
  return j.dump(2) + "\n";
}

std::string ik_report_line(const IkSolveReport& r) {
  const std::string estimated = !r.chain_estimated ? ""
                                : r.chain.size() > static_cast<std::size_t>(r.chain_estimate)
                                    ? " (estimated " + std::to_string(r.chain_estimate) + ", lengthened)"
                                    : " (estimated)";
  // The numbers through a fixed buffer; the names, which may be long, appended as strings.
  char numbers[200];
  std::snprintf(
      numbers, sizeof numbers, ": %s, distance %.6g (tolerance %.3g), %d iterations (budget %d%s), %zu %s, chain ",
      r.reached ? "reached" : "NOT reached", r.distance, r.tolerance, r.iterations, r.max_iterations,
      r.iterations_estimated ? ", estimated" : "", r.frames.size(), r.frames.size() == 1 ? "key solve" : "solves");
  char duration[32];
  std::snprintf(duration, sizeof duration, ", %.4g s", r.duration_s);
  return r.effector_label + numbers + chain_text(r) + estimated + duration;
}

}  // namespace anim
