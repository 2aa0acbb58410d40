// The document-level IK: chain selection, the paper's estimates, key or frame solving, baking.
#include "libanim/ops/ik_solve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/joint_limits.h"
#include "libanim/math/transform.h"

namespace anim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Error usage(const std::string& message) { return make_error(ErrorCode::kUsage, message); }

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
  if (o.keys < 2) return usage("--keys must be at least 2");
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
    if (!times[k].is_number() || !std::isfinite(times[k].get<double>()) || times[k].get<double>() < 0)
      return usage(prefix + tk + ": must be a finite time >= 0 s");
    const float t = times[k].get<float>();
    if (k > 0 && !(t > track.times.back())) return usage(prefix + tk + ": times must increase strictly");
    track.times.push_back(t);
    const Json& p = positions[k];
    const std::string pk = "/positions/" + std::to_string(k);
    if (!p.is_array() || p.size() != 3) return usage(prefix + pk + ": must be [x, y, z]");
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!p[i].is_number() || !std::isfinite(p[i].get<double>())) return usage(prefix + pk + "/" + std::to_string(i) + ": must be a finite number");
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

  IkSolveReport report;
  report.effector = options.effector;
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

  // Frame times of a moving target (the fixed target has one "frame": the start pose).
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

  // The chain: --chain N, or the paper's estimate from the first target.
  std::vector<glm::mat4> world;
  world_matrices(tree.parents, first.local, world);
  // The chain may climb as far as the first ancestor with a matrix (glTF forbids animating one).
  int above = 0;
  for (int n = tree.parents[*effector]; n >= 0 && !doc.json["nodes"][n].contains("matrix"); n = tree.parents[n]) ++above;
  const int all_above = ancestor_count(tree.parents, *effector);
  if (all_above == 0)
    return make_error(ErrorCode::kUsage, "--effector '" + options.effector + "' has no parent joint to turn", pointer_to("nodes", *effector));
  if (above == 0) ANIM_TRY(check_animatable(doc, tree.parents[*effector]));
  int bones = options.chain;
  if (bones == 0) {
    std::vector<glm::vec3> path{glm::vec3(world[*effector][3])};
    int n = tree.parents[*effector];
    for (int k = 0; k < above; ++k, n = tree.parents[n]) path.emplace_back(world[n][3]);
    bones = estimate_chain_length(path, first_target);
    report.chain_estimated = true;
  } else if (bones > all_above) {
    return make_error(ErrorCode::kUsage,
                      "--chain " + std::to_string(bones) + ": the effector '" + options.effector + "' has only " +
                          std::to_string(all_above) + " node" + (all_above == 1 ? "" : "s") + " above it",
                      pointer_to("nodes", *effector));
  }
  NodeChain nc = chain_above(tree.parents, first.local, *effector, bones);
  for (const int n : nc.nodes) {
    ANIM_TRY(check_animatable(doc, n));
    const glm::vec3 s = first.local[n].scale;
    if (s.x == 0 || s.y == 0 || s.z == 0)
      return make_error(ErrorCode::kUnsupported, "a joint with zero scale cannot turn the chain", pointer_to("nodes", n));
    report.chain.push_back(node_name(doc, n));
  }

  if (target_node >= 0)
    for (int n = target_node; n >= 0; n = tree.parents[n])
      if (n == nc.nodes.front())
        return make_error(ErrorCode::kUsage,
                          "--target-node '" + options.target_node + "' hangs below the chain, so it would move with it; use a shorter --chain",
                          pointer_to("nodes", target_node));

  IkOptions ik;
  ik.order = options.order;
  ik.clamp_rad = static_cast<float>(options.clamp_deg * kPi / 180.0);
  for (const int n : nc.nodes) ik.limits.push_back((*limits)[n]);
  if (std::none_of(ik.limits.begin(), ik.limits.end(), [](const auto& l) { return l.has_value(); })) ik.limits.clear();
  for (std::size_t j = 0; j < ik.limits.size(); ++j)
    if (ik.limits[j] && !within_limit(*ik.limits[j], nc.chain.local[j].rotation))
      report.warnings.push_back("joint '" + report.chain[j] + "' starts outside its limits; it is moved into them first");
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
  report.tolerance = ik.tolerance;
  // The budget per solve: the paper's estimate from the first target, extended while progress is made.
  if (options.max_iterations > 0) {
    ik.max_iterations = options.max_iterations;
    ik.budget = IkBudget::kFixed;
  } else {
    ik.max_iterations = estimate_iterations(positions.front(), positions.back(), first_target, ik.clamp_rad);
    ik.budget = IkBudget::kExtendWhileNearer;
    report.iterations_estimated = true;
  }
  report.max_iterations = ik.max_iterations;

  Clip clip;
  clip.name = options.name.empty() ? "IK " + options.effector : options.name;
  std::vector<float> times;
  std::vector<std::vector<glm::quat>> rotations(nc.nodes.size());  // per joint, per key
  auto record = [&](float t, const IkChain& chain) {
    times.push_back(t);
    for (std::size_t j = 0; j < chain.local.size(); ++j) rotations[j].push_back(chain.local[j].rotation);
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
      report.frames.push_back(IkFrame{0, r});
      solved.push_back(nc.chain);
    }
    // The duration from the largest angle a joint turns from the start to the solution.
    double largest = 0;
    for (std::size_t j = 0; j < nc.nodes.size(); ++j)
      largest = std::max(largest, double(rotation_angle_between(start_chain.local[j].rotation, nc.chain.local[j].rotation)));
    double duration = options.duration_s ? *options.duration_s : largest / options.speed_rad_per_s;
    duration = std::max(duration, kMinDurationS);
    record(0.0f, start_chain);
    for (std::size_t k = 0; k < solved.size(); ++k) {
      const float t = k + 1 == solved.size() ? static_cast<float>(duration) : static_cast<float>(duration * (k + 1) / (options.keys - 1));
      report.frames[k].time_s = t;
      record(t, solved[k]);
    }
    report.target = first_target;
    report.duration_s = times.back();
    const IkResult& last = report.frames.back().result;
    report.reached = last.reached;
    report.distance = last.distance;
    report.iterations = last.iterations;
  } else {
    report.reached = true;
    std::vector<glm::quat> previous = chain_rotations(nc.chain);
    for (std::size_t f = 0; f < frame_times.size(); ++f) {
      const float t = frame_times[f];
      const Pose pose = f == 0 ? first : frame_pose(t);
      const glm::vec3 target = f == 0 ? first_target : world_target(t, pose);
      NodeChain frame = chain_above(tree.parents, pose.local, *effector, bones);
      for (std::size_t j = 0; j < previous.size(); ++j) frame.chain.local[j].rotation = previous[j];
      const IkResult r = solve_ccd(frame.chain, target, ik);
      report.frames.push_back(IkFrame{t, r});
      report.reached = report.reached && r.reached;
      report.distance = std::max(report.distance, double(r.distance));
      report.iterations = std::max(report.iterations, r.iterations);
      report.target = target;
      previous = chain_rotations(frame.chain);
      record(t, frame.chain);
    }
    report.duration_s = times.back() - times.front();
  }

  for (std::size_t j = 0; j < nc.nodes.size(); ++j) {
    clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size()), nc.nodes[j], TrackPath::kRotation, -1});
    clip.tracks.push_back(rotation_track(times, rotations[j]));
  }
  // A player that plays the new action alone must see the start pose around the chain: hold the
  // other channels of --anim (fixed target) or copy them (moving target).
  if (start->animation >= 0) {
    std::set<std::pair<int, TrackPath>> skip;
    for (const int n : nc.nodes) skip.insert({n, TrackPath::kRotation});
    if (!moving) {
      add_hold_tracks(start->clip, start->pose, times.back(), skip, clip);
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
  j["chain"] = r.chain;
  j["chain_estimated"] = r.chain_estimated;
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
                      {"max_step_deg", f.result.max_step_rad * 180.0 / kPi}});
  j["frames"] = std::move(frames);
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

std::string ik_report_line(const IkSolveReport& r) {
  std::string chain;
  for (const auto& n : r.chain) chain += (chain.empty() ? "" : " > ") + n;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s: %s, distance %.6g (tolerance %.3g), %d iterations (budget %d%s), %zu %s, chain %s%s, %.4g s",
                r.effector.c_str(), r.reached ? "reached" : "NOT reached", r.distance, r.tolerance, r.iterations,
                r.max_iterations, r.iterations_estimated ? ", estimated" : "", r.frames.size(),
                r.frames.size() == 1 ? "key solve" : "solves", chain.c_str(), r.chain_estimated ? " (estimated)" : "",
                r.duration_s);
  return buf;
}

}  // namespace anim
