// Baking layered cycles and actions into one animation: resolve the layers, sample the mixer on a
// key grid (plus pairs of keys around every discontinuity, so sharp changes stay sharp), write.
#include "libanim/ops/mix.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "libanim/blend/mixer.h"
#include "libanim/core/format.h"
#include "libanim/core/limits.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/rotation_spacing.h"

namespace anim {
namespace {

// Keys this close before a discontinuity hold the value just before it.
constexpr double kSharpStep_s = 1e-4;

// Where a layer jumps: every loop start after the first, and every STEP key of every loop that
// can land inside the baked range. Loops that end before time 0 add no key and are skipped.
struct JumpPlan {
  double first_loop = 0;  // index of the first loop that can reach time 0
  double loops = 0;       // loops from there until the layer stops or the range ends
  double jumps = 0;       // change instants they give (plus the layer's switch-on and -off)
  std::vector<const std::vector<float>*> step_times;
};

JumpPlan plan_jumps(const MixLayer& layer, double end) {
  JumpPlan plan;
  plan.jumps = 2;
  const double period = layer.clip->end_s();
  if (period <= 0) return plan;
  double step_keys = 0;
  for (const Track& t : layer.clip->tracks)
    if (t.interpolation == Interpolation::kStep) {
      plan.step_times.push_back(&t.times);
      step_keys += static_cast<double>(t.times.size()) - 1;
    }
  const double period_s = period / layer.speed;
  const double stop = std::min(layer_off_time(layer), end);
  double last = 1;
  if (layer.mode == PlayMode::kCycle) {
    last = std::max(0.0, std::ceil((stop - layer.start_s) / period_s));
    // One loop of margin for rounding: loop k ends at start + (k + 1) * period_s <= 0 before it.
    plan.first_loop = std::min(last, std::max(0.0, std::floor(-layer.start_s / period_s) - 1));
  }
  plan.loops = last - plan.first_loop;
  plan.jumps += plan.loops * (1 + step_keys);
  return plan;
}

struct TrackKey {
  int node;
  TrackPath path;
  bool operator<(const TrackKey& o) const { return node != o.node ? node < o.node : path < o.path; }
};

}  // namespace

Result<void> check_layer(const LayerSpec& l, const std::string& where) {
  if (l.weight && !(std::isfinite(*l.weight) && *l.weight >= 0))
    return usage_error(where + ": weight must be a finite number >= 0");
  if (!std::isfinite(l.start_s)) return usage_error(where + ": start must be a finite number");
  if (!(l.fade_in_s >= 0) || !std::isfinite(l.fade_in_s)) return usage_error(where + ": fade-in cannot be negative");
  if (!(l.fade_out_s >= 0) || !std::isfinite(l.fade_out_s)) return usage_error(where + ": fade-out cannot be negative");
  if (!(l.speed > 0) || !std::isfinite(l.speed)) return usage_error(where + ": speed must be positive");
  if (l.end_s && !(*l.end_s > l.start_s)) return usage_error(where + ": end must come after start");
  return {};
}

bool is_layer_number(const std::string& key) {
  return key == "weight" || key == "start" || key == "end" || key == "fade_in" || key == "fade_out" || key == "speed";
}

void set_layer_number(LayerSpec& layer, const std::string& key, double value) {
  if (key == "weight")
    layer.weight = value;
  else if (key == "start")
    layer.start_s = value;
  else if (key == "end")
    layer.end_s = value;
  else if (key == "fade_in")
    layer.fade_in_s = value;
  else if (key == "fade_out")
    layer.fade_out_s = value;
  else if (key == "speed")
    layer.speed = value;
}

Result<MixSpec> parse_mix_spec(const Json& json) {
  if (!json.is_object()) return usage_error("the spec must be a JSON object", "/");
  MixSpec spec;
  auto num = [&json](const char* key, double& out) -> Result<void> {
    if (!json.contains(key)) return {};
    if (!json[key].is_number())
      return usage_error(std::string("'") + key + "' must be a number", std::string("/") + key);
    out = json[key].get<double>();
    return {};
  };
  ANIM_TRY(num("duration", spec.duration_s));
  ANIM_TRY(num("fps", spec.fps));
  if (json.contains("name")) {
    if (!json["name"].is_string()) return usage_error("'name' must be a string", "/name");
    spec.name = json["name"].get<std::string>();
  }
  if (!json.contains("layers") || !json["layers"].is_array())
    return usage_error("'layers' must be an array", "/layers");
  for (std::size_t i = 0; i < json["layers"].size(); ++i) {
    const Json& j = json["layers"][i];
    const std::string where = "/layers/" + std::to_string(i);
    if (!j.is_object() || !j.contains("animation") ||
        !(j["animation"].is_string() || j["animation"].is_number_integer()))
      return usage_error("a layer needs 'animation' (a name or an index)", where);
    LayerSpec l;
    l.animation =
        j["animation"].is_string() ? j["animation"].get<std::string>() : std::to_string(j["animation"].get<int>());
    for (const auto& [key, value] : j.items()) {
      const std::string kw = where + "/" + key;
      if (key == "animation") continue;
      if (key == "mode") {
        const auto mode = value.is_string() ? parse_play_mode(value.get<std::string>()) : std::nullopt;
        if (!mode) return usage_error("mode must be \"cycle\" or \"action\"", kw);
        l.mode = mode;
      } else if (key == "joints") {
        if (value.is_string())
          l.joints.push_back(value.get<std::string>());
        else if (value.is_array()) {
          for (const auto& g : value) {
            if (!g.is_string()) return usage_error("joints must be strings", kw);
            l.joints.push_back(g.get<std::string>());
          }
        } else
          return usage_error("joints must be a string or an array of strings", kw);
      } else if (key == "additive") {
        if (!value.is_boolean()) return usage_error("additive must be true or false", kw);
        l.additive = value.get<bool>();
      } else if (is_layer_number(key)) {
        if (!value.is_number()) return usage_error(key + " must be a number", kw);
        set_layer_number(l, key, value.get<double>());
      } else {
        return usage_error("unknown layer property '" + key + "'", kw);
      }
    }
    ANIM_TRY(check_layer(l, "layer " + std::to_string(i)));
    spec.layers.push_back(std::move(l));
  }
  return spec;
}

namespace {

Result<void> check_spec(const MixSpec& spec) {
  if (spec.layers.empty()) return usage_error("give at least one layer (`layers`)");
  if (!(spec.duration_s > 0) || !std::isfinite(spec.duration_s))
    return usage_error("`duration_s` must be a positive number");
  if (!(spec.fps > 0) || !std::isfinite(spec.fps) || spec.fps > 1000) return usage_error("`fps` must be in (0, 1000]");
  if (spec.name.empty()) return usage_error("`name` cannot be empty");
  return {};
}

// The rest pose with each node's morph weights (its own, else its mesh's).
Pose rest_pose_with_weights(const Document& doc, const NodeTree& tree) {
  const std::size_t nodes = tree.parents.size();
  Pose rest = rest_pose(tree);
  rest.weights.resize(nodes);
  for (std::size_t n = 0; n < nodes; ++n) {
    const Json& node = doc.json["nodes"][n];
    if (node.contains("weights") && node["weights"].is_array())
      rest.weights[n] = node["weights"].get<std::vector<float>>();
    else if (node.contains("mesh") && node["mesh"].is_number_integer() &&
             node["mesh"].get<std::size_t>() < count_of(doc.json, "meshes")) {
      const Json& mesh = doc.json["meshes"][node["mesh"].get<std::size_t>()];
      if (mesh.contains("weights") && mesh["weights"].is_array())
        rest.weights[n] = mesh["weights"].get<std::vector<float>>();
    }
  }
  return rest;
}

// The resolved layers; each MixLayer points into `clips` (one per animation used), so a Layers is
// filled in place and never copied.
struct Layers {
  std::map<int, Clip> clips;
  std::vector<MixLayer> layers;
  std::vector<int> animations;  // index of each layer's animation
};

// One layer: its animation's clip and stored play info, the spec's overrides, its joint mask.
Result<void> resolve_layer(const Document& doc, const LayerSpec& l, std::size_t nodes, Layers& out) {
  ANIM_TRY_ASSIGN(const int index, find_animation(doc, l.animation));
  if (!out.clips.count(index)) {
    ANIM_TRY_ASSIGN(Clip clip, read_clip(doc, index));
    out.clips.emplace(index, std::move(clip));
  }
  ANIM_TRY_ASSIGN(const auto stored, read_play_info(doc, index));
  MixLayer layer;
  layer.clip = &out.clips.at(index);
  layer.mode = l.mode ? *l.mode : (stored ? stored->mode : PlayMode::kCycle);
  layer.weight =
      l.weight ? *l.weight : (stored && stored->mode == layer.mode ? stored->weight : default_weight(layer.mode));
  layer.start_s = l.start_s;
  layer.end_s = l.end_s;
  layer.fade_in_s = l.fade_in_s;
  layer.fade_out_s = l.fade_out_s;
  layer.speed = l.speed;
  layer.additive = l.additive;
  if (!l.joints.empty()) {
    layer.node_mask.assign(nodes, false);
    for (const std::string& glob : l.joints) {
      bool any = false;
      for (std::size_t n = 0; n < nodes; ++n)
        if (node_matches(doc, static_cast<int>(n), glob)) layer.node_mask[n] = any = true;
      if (!any) return usage_error("layer " + l.animation + ": " + no_node_matches(doc, glob), "/nodes");
    }
  }
  out.layers.push_back(layer);
  out.animations.push_back(index);
  return {};
}

// What the baked animation animates, whether all of it steps, and the width of weights tracks.
struct Outputs {
  std::map<TrackKey, bool> all_step;  // -> every contributing track is STEP
  std::map<TrackKey, int> widths;
};

Result<Outputs> plan_outputs(const std::vector<MixLayer>& layers) {
  Outputs outputs;
  for (const MixLayer& layer : layers)
    for (const Channel& c : layer.clip->channels) {
      if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
      if (!layer.node_mask.empty() && !layer.node_mask[c.node]) continue;
      const Track& t = layer.clip->tracks[c.track];
      const TrackKey key{c.node, c.path};
      auto [it, inserted] = outputs.all_step.try_emplace(key, true);
      it->second = it->second && t.interpolation == Interpolation::kStep && !layer.additive;
      outputs.widths[key] = std::max(outputs.widths[key], t.width);
    }
  if (outputs.all_step.empty()) return usage_error("the layers animate no joint (check their joints= masks)");
  return outputs;
}

// Every layer's jumps, once the fps grid and a pair of keys at every instant where some layer
// jumps fit the key budget. Both are counted before any is made (see plan_jumps), so absurd
// durations, rates, speeds or clips are refused with the estimate instead of looping or allocating
// without bound.
Result<std::vector<JumpPlan>> plan_key_budget(const MixSpec& spec, const Layers& in, std::size_t track_count) {
  const std::vector<MixLayer>& layers = in.layers;
  const double end = spec.duration_s;
  ANIM_TRY(check_float_time(end, "`duration_s` " + format_quantity(end) + " s", ErrorCode::kUsage));
  const double grid_keys = grid_key_estimate(end, spec.fps);
  const double tracks = static_cast<double>(track_count);
  ANIM_TRY(check_key_budget(grid_keys, grid_keys * tracks,
                            "`duration_s` " + format_quantity(end) + " s at `fps` " + format_quantity(spec.fps),
                            ErrorCode::kUsage));
  std::vector<JumpPlan> plans;
  double jumps = 0;
  std::size_t busiest = 0;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    plans.push_back(plan_jumps(layers[i], end));
    jumps += plans[i].jumps;
    if (plans[i].jumps > plans[busiest].jumps) busiest = i;
  }
  const double keys = grid_keys + 2 * jumps;
  if (!(keys <= static_cast<double>(kMaxKeysPerTrack)) || !(keys * tracks <= static_cast<double>(kMaxTotalKeys))) {
    // The clip is to blame when even one second of it, at speed 1, would be too many jumps.
    MixLayer reference = layers[busiest];
    reference.start_s = 0;
    reference.end_s.reset();
    reference.speed = 1;
    const bool clip_to_blame = !(3 + 2 * plan_jumps(reference, 1.0).jumps <= static_cast<double>(kMaxKeysPerTrack));
    const double period_s = layers[busiest].clip->end_s() / layers[busiest].speed;
    ANIM_TRY(check_key_budget(
        keys, keys * tracks,
        "`duration_s` " + format_quantity(end) + " s with layer '" + spec.layers[busiest].animation + "' jumping " +
            format_quantity(plans[busiest].jumps, 3) + " times (" + format_quantity(plans[busiest].loops, 3) +
            " loops of " + format_quantity(period_s, 3) + " s)",
        clip_to_blame ? ErrorCode::kUnsupported : ErrorCode::kUsage,
        clip_to_blame ? pointer_to("animations", in.animations[busiest]) : std::string()));
  }
  return plans;
}

// The instants where some layer jumps: a switch-on or -off without a fade, a loop start, a STEP key.
std::set<double> change_instants(const std::vector<MixLayer>& layers, const std::vector<JumpPlan>& plans) {
  std::set<double> change;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const MixLayer& layer = layers[i];
    const JumpPlan& plan = plans[i];
    const double off = layer_off_time(layer);
    if (layer.start_s > 0 && layer.fade_in_s == 0) change.insert(layer.start_s);
    if (std::isfinite(off) && layer.fade_out_s == 0) change.insert(off);
    const double period_s = layer.clip->end_s() / layer.speed;
    // In range now: the plan is within kMaxKeysPerTrack.
    const auto loops = static_cast<std::size_t>(plan.loops);
    for (std::size_t j = 0; j < loops; ++j) {
      const double k = plan.first_loop + static_cast<double>(j);
      const double base = layer.start_s + k * period_s;
      if (k > 0) change.insert(base);
      for (const std::vector<float>* step_times : plan.step_times)
        for (std::size_t s = 1; s < step_times->size(); ++s) change.insert(base + (*step_times)[s] / layer.speed);
    }
  }
  return change;
}

// Key times: the fps grid, the end, and a pair of keys around every change instant; sorted, and
// without two times that are the same float. The grid is frame_grid's (its end rule: kEndSnap_frames).
std::vector<double> key_times(const MixSpec& spec, const std::set<double>& change) {
  const double end = spec.duration_s;
  // At most grid_keys (checked by plan_key_budget).
  std::vector<double> times = frame_times(0.0, end, spec.fps);
  times.reserve(times.size() + 2 * change.size());
  for (const double c : change) {
    if (c <= kSharpStep_s || c >= end) continue;
    times.push_back(c - kSharpStep_s);
    times.push_back(c);
  }
  std::sort(times.begin(), times.end());
  std::vector<double> unique;
  for (const double t : times)
    if (unique.empty() || static_cast<float>(t) > static_cast<float>(unique.back())) unique.push_back(t);
  return unique;
}

// The baked clip's tracks, keyed at `times` with no values yet; `track_of` maps each output to its track.
Clip empty_clip(const std::string& name, const Outputs& outputs, const std::vector<double>& times,
                std::map<TrackKey, int>& track_of) {
  Clip out;
  out.name = name;
  for (const auto& [key, all_step] : outputs.all_step) {
    Track t;
    t.interpolation = all_step ? Interpolation::kStep : Interpolation::kLinear;
    t.kind = key.path == TrackPath::kRotation ? ValueKind::kQuaternion : ValueKind::kVector;
    t.width = key.path == TrackPath::kRotation ? 4 : key.path == TrackPath::kWeights ? outputs.widths.at(key) : 3;
    t.times.reserve(times.size());
    for (const double time : times) t.times.push_back(static_cast<float>(time));
    t.values.reserve(times.size() * t.width);
    track_of[key] = static_cast<int>(out.tracks.size());
    out.channels.push_back({static_cast<int>(out.tracks.size()), key.node, key.path, -1});
    out.tracks.push_back(std::move(t));
  }
  return out;
}

// Appends the pose's value for one output to its track.
void append_value(const TrackKey& key, const Pose& pose, Track& t) {
  const Transform& local = pose.local[key.node];
  switch (key.path) {
    case TrackPath::kTranslation:
      t.values.insert(t.values.end(), {local.translation.x, local.translation.y, local.translation.z});
      break;
    case TrackPath::kScale:
      t.values.insert(t.values.end(), {local.scale.x, local.scale.y, local.scale.z});
      break;
    case TrackPath::kRotation: {
      glm::quat q = glm::normalize(local.rotation);
      // Keep consecutive keys on one hemisphere: same rotations, smoother to read.
      if (t.values.size() >= 4) {
        const float* p = &t.values[t.values.size() - 4];
        if (p[0] * q.x + p[1] * q.y + p[2] * q.z + p[3] * q.w < 0) q = -q;
      }
      t.values.insert(t.values.end(), {q.x, q.y, q.z, q.w});
      break;
    }
    case TrackPath::kWeights: {
      std::vector<float> w = pose.weights[key.node];
      w.resize(t.width, 0.0f);
      t.values.insert(t.values.end(), w.begin(), w.end());
      break;
    }
    default:
      break;
  }
}

// Samples the mixer at every key time into the clip's tracks; returns the first time at which no
// layer has weight (-1 when there is none).
double sample_keys(const std::vector<MixLayer>& layers, const Pose& rest, const std::vector<double>& times,
                   const std::map<TrackKey, int>& track_of, Clip& out) {
  Pose pose;
  double silent_from = -1;
  for (const double time : times) {
    const double total = mix_pose(layers, time, rest, pose);
    bool any_on = total > 0;
    for (const MixLayer& l : layers) any_on = any_on || (l.additive && layer_weight(l, time) > 0);
    if (!any_on && silent_from < 0) silent_from = time;
    for (const auto& [key, index] : track_of) append_value(key, pose, out.tracks[index]);
  }
  return silent_from;
}

// Finite options can still overflow float arithmetic (an additive layer of weight 1e300 scales a
// translation past float range; found by fuzz-op-mix): never write a NaN or infinite key.
Result<void> check_finite_keys(const Document& doc, const Clip& out, const std::map<TrackKey, int>& track_of) {
  for (const auto& [key, index] : track_of) {
    const Track& t = out.tracks[index];
    for (std::size_t v = 0; v < t.values.size(); ++v)
      if (!std::isfinite(t.values[v]))
        return usage_error("the mixed pose of " + node_label(doc, key.node) + " at " +
                           format_seconds(t.times[v / t.width]) +
                           " is not a finite number: the layers' weights, fades or speeds are too extreme for float32");
  }
  return {};
}

}  // namespace

Result<MixReport> mix(Document& doc, const MixSpec& spec, const PlayInfo& play) {
  ANIM_TRY(check_spec(spec));
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  const Pose rest = rest_pose_with_weights(doc, tree);
  Layers layers;
  for (const LayerSpec& l : spec.layers) ANIM_TRY(resolve_layer(doc, l, tree.parents.size(), layers));
  ANIM_TRY_ASSIGN(const Outputs outputs, plan_outputs(layers.layers));
  ANIM_TRY_ASSIGN(const std::vector<JumpPlan> plans, plan_key_budget(spec, layers, outputs.all_step.size()));
  const std::vector<double> times = key_times(spec, change_instants(layers.layers, plans));

  std::map<TrackKey, int> track_of;
  Clip out = empty_clip(spec.name, outputs, times, track_of);
  const double silent_from = sample_keys(layers.layers, rest, times, track_of, out);
  MixReport report;
  if (silent_from >= 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "every layer has zero weight at %.4g s: the rest pose is shown there", silent_from);
    report.warnings.push_back(make_warning(buf));
  }
  ANIM_TRY(check_finite_keys(doc, out, track_of));
  report.keys = times.size();
  // Slerp samples where neighbouring baked rotations turn more than kMaxKeyAngle_deg (a low --fps,
  // a fast layer), for players that lerp quaternion components (docs/players.md).
  ANIM_TRY_ASSIGN(report.added_rotation_keys,
                  space_rotation_keys(out, "`duration_s` " + format_quantity(spec.duration_s) + " s at `fps` " +
                                               format_quantity(spec.fps)));
  report.animation = append_clip(doc, out);
  write_play_info(doc, report.animation, play);
  return report;
}

}  // namespace anim
