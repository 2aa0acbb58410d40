// The document-level IK: chain selection, the paper's estimates, key or frame solving, baking.
#include "libanim/ops/ik_solve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/joint_limits.h"
#include "libanim/gltf/node_names.h"
#include "libanim/math/transform.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

Error usage(const std::string& message) { return make_error(ErrorCode::kUsage, message); }

bool fits_float(double v) { return std::isfinite(v) && std::fabs(v) <= static_cast<double>(std::numeric_limits<float>::max()); }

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
    case IkStop::kReached: return "reached";
    case IkStop::kNoChange: return "no-change";
    case IkStop::kIterations: return "iterations";
  }
  return "iterations";
}

Result<void> check_options(const IkSolveOptions& o) {
  const int targets = (o.target ? 1 : 0) + (o.target_track ? 1 : 0) + (o.target_node.empty() ? 0 : 1);
  if (targets != 1) return usage("give exactly one of --target, --target-track and --target-node");
  if (o.target && !finite(*o.target)) return usage("--target must be three finite numbers X,Y,Z");
  if (!std::isfinite(o.clamp_deg) || o.clamp_deg <= 0 || o.clamp_deg > 180) return usage("--clamp must be in (0, 180] degrees");
  if (o.chain < 0) return usage("--chain must be a number of bones >= 1, or auto");
  if (o.max_iterations < 0) return usage("--max-iter must be >= 1, or auto");
  if (o.tolerance && (!std::isfinite(*o.tolerance) || *o.tolerance <= 0)) return usage("--tolerance must be > 0");
  if (!std::isfinite(o.speed_rad_per_s) || o.speed_rad_per_s <= 0) return usage("--speed must be > 0 rad/s");
  if (o.duration_s && (!std::isfinite(*o.duration_s) || *o.duration_s <= 0)) return usage("--duration must be > 0 s");
  if (o.tolerance && *o.tolerance > std::numeric_limits<float>::max()) return usage("--tolerance must be within float range");
  if (o.max_iterations > kMaxIterations)
    return usage("--max-iter must be at most " + std::to_string(kMaxIterations) + " iterations per solve");
  if (o.keys < 2) return usage("--keys must be at least 2");
  ANIM_TRY(check_key_budget(o.keys, o.keys, "--keys " + std::to_string(o.keys), ErrorCode::kUsage));
  if (!std::isfinite(o.fps) || o.fps <= 0) return usage("--fps must be > 0");
  const bool moving = o.target_track || !o.target_node.empty();
  if (moving && o.at_s) return usage("--at does not apply to a moving target: each frame takes the pose of --anim at its own time");
  if (!o.target_node.empty() && o.animation.empty()) return usage("--target-node needs --anim, the animation that moves the node");
  return {};
}

// Everything one solve needs besides the target, fixed for a whole run.
struct Setup {
  std::vector<int> chain_nodes;
  IkOptions ik;
};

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
    std::snprintf(head, sizeof head, "the effector %s stops %.6g from the target (tolerance %.3g)", r.effector_label.c_str(),
                  r.distance, r.tolerance);
  } else {
    std::size_t missed = 0;
    for (const IkFrame& f : r.frames) missed += f.result.reached ? 0 : 1;
    std::snprintf(head, sizeof head, "the effector %s misses the moving target at %zu of %zu frames, by up to %.6g (tolerance %.3g)",
                  r.effector_label.c_str(), missed, r.frames.size(), r.distance, r.tolerance);
  }
  std::string out = std::string(head) + " with a chain of " + std::to_string(bones) + " bone" + (bones == 1 ? "" : "s") + " (" +
                    chain_text(r) + ")";
  if (r.chain_estimated) {
    out += bones > static_cast<std::size_t>(r.chain_estimate) ? ", lengthened from the estimated " + std::to_string(r.chain_estimate)
                                                              : ", as estimated";
    if (bones >= static_cast<std::size_t>(auto_limit)) out += in_skin ? ", up to the skin's root joint" : ", up to the root";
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
  const std::string prefix = "--target-track " + file_name + ": ";
  auto parsed = parse_json_text(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  if (!parsed) {
    const std::string reason = parsed.error().message.substr(parsed.error().message.find(": ") + 2);
    return usage(prefix + "not valid JSON (" + reason + ")");
  }
  const Json j = std::move(*parsed);
  if (!j.is_object() || !j.contains("times") || !j.contains("positions") || !j["times"].is_array() || !j["positions"].is_array())
    return usage(prefix + "expected { \"times\": [...], \"positions\": [[x, y, z], ...] }");
  const Json& times = j["times"];
  const Json& positions = j["positions"];
  if (times.empty()) return usage(prefix + "/times: needs at least one time");
  if (times.size() != positions.size())
    return usage(prefix + "/positions: " + std::to_string(positions.size()) + " positions for " + std::to_string(times.size()) + " times");
  TargetTrack track;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string tk = "/times/" + std::to_string(k);
    if (!times[k].is_number() || !fits_float(times[k].get<double>()) || times[k].get<double>() < 0)
      return usage(prefix + tk + ": must be a time >= 0 s within float range");
    const float t = times[k].get<float>();
    if (k > 0 && !(t > track.times.back())) return usage(prefix + tk + ": times must increase strictly");
    track.times.push_back(t);
    const Json& p = positions[k];
    const std::string pk = "/positions/" + std::to_string(k);
    if (!p.is_array() || p.size() != 3) return usage(prefix + pk + ": must be [x, y, z]");
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!p[i].is_number() || !fits_float(p[i].get<double>()))
        return usage(prefix + pk + "/" + std::to_string(i) + ": must be a finite number within float range");
      v[i] = p[i].get<float>();
    }
    track.positions.push_back(v);
  }
  return track;
}

Result<IkSolveReport> ik_solve(Document& doc, const IkSolveOptions& options) {
  ANIM_TRY(check_options(options));
  auto effector = find_node(doc, options.effector, "--effector");
  if (!effector) return effector.error();
  int target_node = -1;
  if (!options.target_node.empty()) {
    auto n = find_node(doc, options.target_node, "--target-node");
    if (!n) return n.error();
    target_node = *n;
  }
  const bool moving = options.target_track || target_node >= 0;
  auto start = start_pose(doc, options.animation, options.at_s);
  if (!start) return start.error();
  const NodeTree& tree = start->tree;

  auto limits = read_joint_limits(doc, tree);
  if (!limits) return limits.error();
  if (options.limits_text) ANIM_TRY(apply_limits_file(doc, tree, *options.limits_text, options.limits_file, *limits));

  const std::string effector_label = node_label(doc, *effector);
  IkSolveReport report;
  report.effector = node_name(doc, *effector);
  report.effector_node = *effector;
  report.effector_label = effector_label;
  report.order = options.order;
  report.clamp_deg = options.clamp_deg;

  // The pose a frame at time t starts from: the animation's pose (or the rest pose) there.
  auto frame_pose = [&](float t) {
    Pose pose = rest_pose(tree);
    if (start->animation >= 0) apply_clip(start->clip, t, pose);
    return pose;
  };
  // World target of a frame: from the track (in its space) or the target node.
  const glm::mat4 model = model_frame(doc, tree, start->pose, *effector);
  auto world_target = [&](float t, const Pose& pose) -> glm::vec3 {
    if (options.target) return options.target_space == TargetSpace::kModel ? point(model, *options.target) : *options.target;
    if (options.target_track) {
      const glm::vec3 p = sample_target(*options.target_track, t);
      return options.target_space == TargetSpace::kModel ? point(model_frame(doc, tree, pose, *effector), p) : p;
    }
    std::vector<glm::mat4> world;
    world_matrices(tree.parents, pose.local, world);
    return glm::vec3(world[target_node][3]);
  };

  // Frame times of a moving target (the fixed target has one "frame": the start pose). Their number
  // is estimated in double and checked before the loop: --fps 1e9 over a long track must be refused,
  // not allocated.
  std::vector<float> frame_times;
  if (moving) {
    float t0, t1;
    if (options.target_track) {
      t0 = options.target_track->times.front();
      t1 = options.target_track->times.back();
    } else {
      t0 = start->clip.start_s();
      t1 = start->clip.end_s();
    }
    const double span_s = double(t1) - double(t0);
    auto frames = bounded_grid_keys(span_s, options.fps,
                                    "--fps " + format_quantity(options.fps) + " over " + format_quantity(span_s) + " s of moving target",
                                    ErrorCode::kUsage);
    if (!frames) return frames.error();
    frame_times.reserve(*frames);
    const double step = 1.0 / options.fps;
    for (int i = 0;; ++i) {
      const double t = t0 + i * step;
      if (t >= t1 - 1e-6 * std::max(1.0, std::fabs(double(t1)))) break;
      frame_times.push_back(static_cast<float>(t));
    }
    frame_times.push_back(t1);
  }

  Pose first = moving ? frame_pose(frame_times.front()) : start->pose;
  const glm::vec3 first_target = world_target(moving ? frame_times.front() : 0.0f, first);
  if (!finite(first_target)) return usage("the target is not a finite point");

  std::vector<glm::mat4> world;
  world_matrices(tree.parents, first.local, world);
  // The chain may climb as far as the first ancestor with a matrix (glTF forbids animating one).
  int above = 0;
  for (int n = tree.parents[*effector]; n >= 0 && !doc.json["nodes"][n].contains("matrix"); n = tree.parents[n]) ++above;
  const int all_above = ancestor_count(tree.parents, *effector);
  if (all_above == 0)
    return make_error(ErrorCode::kUsage, "--effector " + effector_label + " has no parent joint to turn", pointer_to("nodes", *effector));
  if (above == 0) ANIM_TRY(check_animatable(doc, tree.parents[*effector]));
  // --chain auto stays within the skeleton: up to the root joint of the skin holding the effector
  // (when the effector is not that root itself), else up to the root of the hierarchy.
  int auto_limit = above;
  const int skin_root = skin_root_above(doc, tree, *effector);
  if (skin_root >= 0 && skin_root != *effector) {
    int depth = 0;
    for (int n = *effector; n != skin_root; n = tree.parents[n]) ++depth;
    auto_limit = std::min(above, depth);
  }
  int bones = options.chain;
  if (bones == 0) {
    std::vector<glm::vec3> path{glm::vec3(world[*effector][3])};
    int n = tree.parents[*effector];
    for (int k = 0; k < auto_limit; ++k, n = tree.parents[n]) path.emplace_back(world[n][3]);
    bones = estimate_chain_length(path, first_target);
    report.chain_estimated = true;
    report.chain_estimate = bones;
  } else if (bones > all_above) {
    return make_error(ErrorCode::kUsage,
                      "--chain " + std::to_string(bones) + ": the effector " + effector_label + " has only " +
                          std::to_string(all_above) + " node" + (all_above == 1 ? "" : "s") + " above it",
                      pointer_to("nodes", *effector));
  }

  // One complete solve (every key or frame) with a chain of `bones` bones.
  struct Attempt {
    std::vector<int> nodes;
    std::vector<std::string> warnings;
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
  };
  auto solve_with = [&](int chain_bones) -> Result<Attempt> {
    Attempt a;
    NodeChain nc = chain_above(tree.parents, first.local, *effector, chain_bones);
    for (const int n : nc.nodes) {
      ANIM_TRY(check_animatable(doc, n));
      const glm::vec3 s = first.local[n].scale;
      if (s.x == 0 || s.y == 0 || s.z == 0)
        return make_error(ErrorCode::kUnsupported, "a joint with zero scale cannot turn the chain", pointer_to("nodes", n));
    }
    a.nodes = nc.nodes;
    if (target_node >= 0)
      for (int n = target_node; n >= 0; n = tree.parents[n])
        if (n == nc.nodes.front())
          return make_error(ErrorCode::kUsage,
                            "--target-node " + node_label(doc, target_node) + " hangs below the chain, so it would move with it; use a shorter --chain",
                            pointer_to("nodes", target_node));

    IkOptions ik;
    ik.order = options.order;
    ik.clamp_rad = static_cast<float>(options.clamp_deg * std::numbers::pi / 180.0);
    for (const int n : nc.nodes) ik.limits.push_back((*limits)[n]);
    if (std::none_of(ik.limits.begin(), ik.limits.end(), [](const auto& l) { return l.has_value(); })) ik.limits.clear();
    for (std::size_t j = 0; j < ik.limits.size(); ++j)
      if (ik.limits[j] && !within_limit(*ik.limits[j], nc.chain.local[j].rotation))
        a.warnings.push_back("joint " + node_label(doc, nc.nodes[j]) + " starts outside its limits; it is moved into them first");
    for (std::size_t j = 0; j < ik.limits.size(); ++j)
      if (ik.limits[j]) nc.chain.local[j].rotation = project_to_limit(*ik.limits[j], nc.chain.local[j].rotation);
    const auto positions = joint_positions(nc.chain);
    float chain_length = 0;
    for (std::size_t i = 1; i < positions.size(); ++i) chain_length += glm::length(positions[i] - positions[i - 1]);
    if (options.tolerance) {
      ik.tolerance = static_cast<float>(*options.tolerance);
    } else {
      float size = model_size(world);
      if (!(size > 0)) size = chain_length;
      ik.tolerance = size > 0 ? static_cast<float>(kDefaultToleranceFraction * size) : 1e-6f;
    }
    a.tolerance = ik.tolerance;
    // The budget per solve: the paper's estimate from the first target, extended while progress is made.
    if (options.max_iterations > 0) {
      ik.max_iterations = options.max_iterations;
      ik.budget = IkBudget::kFixed;
    } else {
      ik.max_iterations = estimate_iterations(positions.front(), positions.back(), first_target, ik.clamp_rad);
      ik.budget = IkBudget::kExtendWhileNearer;
    }
    a.max_iterations = ik.max_iterations;

    a.rotations.resize(nc.nodes.size());
    auto record = [&a](float t, const IkChain& chain) {
      a.times.push_back(t);
      for (std::size_t j = 0; j < chain.local.size(); ++j) a.rotations[j].push_back(chain.local[j].rotation);
    };

    if (!moving) {
      const glm::vec3 from = effector_position(nc.chain);
      const IkChain start_chain = nc.chain;
      std::vector<IkChain> solved;
      for (int k = 1; k < options.keys; ++k) {
        const float f = static_cast<float>(k) / static_cast<float>(options.keys - 1);
        const glm::vec3 target = k == options.keys - 1 ? first_target : glm::mix(from, first_target, f);
        IkOptions key_options = ik;
        if (k < options.keys - 1 && options.max_iterations == 0)
          key_options.max_iterations = estimate_iterations(joint_positions(nc.chain).front(), effector_position(nc.chain), target, ik.clamp_rad);
        const IkResult r = solve_ccd(nc.chain, target, key_options);
        a.frames.push_back(IkFrame{0, r});
        solved.push_back(nc.chain);
      }
      // The duration from the largest angle a joint turns from the start to the solution.
      double largest = 0;
      for (std::size_t j = 0; j < nc.nodes.size(); ++j)
        largest = std::max(largest, double(rotation_angle_between(start_chain.local[j].rotation, nc.chain.local[j].rotation)));
      double duration = options.duration_s ? *options.duration_s : largest / options.speed_rad_per_s;
      duration = std::max(duration, kMinDurationS);
      ANIM_TRY(check_float_time(duration,
                                options.duration_s ? "--duration " + format_quantity(duration) + " s"
                                                   : "at --speed " + format_quantity(options.speed_rad_per_s) + " rad/s, a motion of " +
                                                         format_quantity(duration) + " s,",
                                ErrorCode::kUsage));
      record(0.0f, start_chain);
      for (std::size_t k = 0; k < solved.size(); ++k) {
        const float t = k + 1 == solved.size() ? static_cast<float>(duration) : static_cast<float>(duration * (k + 1) / (options.keys - 1));
        if (!(t > a.times.back()))
          return usage("--keys " + std::to_string(options.keys) + " over " + format_seconds(duration) +
                       ": the key times are too close for float times to keep them increasing");
        a.frames[k].time_s = t;
        record(t, solved[k]);
      }
      a.target = first_target;
      a.duration_s = a.times.back();
      const IkResult& last = a.frames.back().result;
      a.reached = last.reached;
      a.distance = last.distance;
      a.iterations = last.iterations;
    } else {
      a.reached = true;
      std::vector<glm::quat> previous = chain_rotations(nc.chain);
      for (std::size_t f = 0; f < frame_times.size(); ++f) {
        const float t = frame_times[f];
        const Pose pose = f == 0 ? first : frame_pose(t);
        const glm::vec3 target = f == 0 ? first_target : world_target(t, pose);
        if (!finite(target)) return usage("the target at " + format_seconds(t) + " is not a finite point");
        NodeChain frame = chain_above(tree.parents, pose.local, *effector, chain_bones);
        for (std::size_t j = 0; j < previous.size(); ++j) frame.chain.local[j].rotation = previous[j];
        const IkResult r = solve_ccd(frame.chain, target, ik);
        a.frames.push_back(IkFrame{t, r});
        a.reached = a.reached && r.reached;
        a.distance = std::max(a.distance, double(r.distance));
        a.iterations = std::max(a.iterations, r.iterations);
        a.target = target;
        previous = chain_rotations(frame.chain);
        record(t, frame.chain);
      }
      a.duration_s = a.times.back() - a.times.front();
    }
    return a;
  };

  // --chain auto: the paper's estimate first; when that chain does not reach, one bone more at a
  // time up to auto_limit. A longer chain that cannot be used (a matrix, a zero scale, the target
  // node inside it) ends the lengthening with the last usable attempt.
  auto attempt = solve_with(bones);
  if (!attempt) return attempt.error();
  while (report.chain_estimated && !attempt->reached && bones < auto_limit) {
    auto longer = solve_with(bones + 1);
    if (!longer) break;
    ++bones;
    attempt = std::move(longer);
  }
  Attempt& a = *attempt;
  report.chain_nodes = a.nodes;
  for (const int n : a.nodes) report.chain.push_back(node_name(doc, n));
  report.warnings = std::move(a.warnings);
  report.tolerance = a.tolerance;
  report.max_iterations = a.max_iterations;
  report.iterations_estimated = options.max_iterations == 0;
  report.frames = std::move(a.frames);
  report.reached = a.reached;
  report.distance = a.distance;
  report.iterations = a.iterations;
  report.target = a.target;
  report.duration_s = a.duration_s;
  if (!report.reached) report.miss = miss_message(report, auto_limit, skin_root >= 0 && skin_root != *effector);

  Clip clip;
  const std::string effector_name = report.effector.empty() ? "node " + std::to_string(*effector) : report.effector;
  clip.name = options.name.empty() ? "IK " + effector_name : options.name;
  for (std::size_t j = 0; j < a.nodes.size(); ++j) {
    clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size()), a.nodes[j], TrackPath::kRotation, -1});
    clip.tracks.push_back(rotation_track(a.times, a.rotations[j]));
  }
  // A player that plays the new action alone must see the start pose around the chain: hold the
  // other channels of --anim (fixed target) or copy them (moving target).
  if (start->animation >= 0) {
    std::set<std::pair<int, TrackPath>> skip;
    for (const int n : a.nodes) skip.insert({n, TrackPath::kRotation});
    if (!moving) {
      add_hold_tracks(start->clip, start->pose, a.times.back(), skip, clip);
    } else {
      std::set<std::pair<int, TrackPath>> done = skip;
      for (const Channel& c : start->clip.channels) {
        if (c.node < 0 || (c.path != TrackPath::kTranslation && c.path != TrackPath::kRotation && c.path != TrackPath::kScale)) continue;
        if (!done.insert({c.node, c.path}).second) continue;
        Track track = start->clip.tracks[c.track];
        track.source = -1;
        clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size()), c.node, c.path, -1});
        clip.tracks.push_back(std::move(track));
      }
    }
  }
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
  Json warnings = r.warnings;
  if (!r.miss.empty()) warnings.push_back(r.miss);
  j["warnings"] = std::move(warnings);
  return j.dump(2) + "\n";
}

std::string ik_report_line(const IkSolveReport& r) {
  const std::string estimated =
      !r.chain_estimated ? ""
      : r.chain.size() > static_cast<std::size_t>(r.chain_estimate) ? " (estimated " + std::to_string(r.chain_estimate) + ", lengthened)"
                                                                    : " (estimated)";
  // The numbers through a fixed buffer; the names, which may be long, appended as strings.
  char numbers[200];
  std::snprintf(numbers, sizeof numbers, ": %s, distance %.6g (tolerance %.3g), %d iterations (budget %d%s), %zu %s, chain ",
                r.reached ? "reached" : "NOT reached", r.distance, r.tolerance, r.iterations, r.max_iterations,
                r.iterations_estimated ? ", estimated" : "", r.frames.size(), r.frames.size() == 1 ? "key solve" : "solves");
  char duration[32];
  std::snprintf(duration, sizeof duration, ", %.4g s", r.duration_s);
  return r.effector_label + numbers + chain_text(r) + estimated + duration;
}

}  // namespace anim
