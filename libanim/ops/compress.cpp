// The document-level compression: the world-space tolerance split along the hierarchy into a
// tolerance per track, greedy key reduction per track, a world-space check of the whole result
// against the original, and a bisection of the split between the check's pass and fail. The original's
// side of the check (its world matrices at every checked instant) is computed once per animation and
// kept within kMaxCompressCacheBytes; both sides are posed through ClipSampler (gltf/scene_pose.h).
#include "libanim/ops/compress.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <span>

#include "libanim/compress/key_reduction.h"
#include "libanim/compress/world_error.h"
#include "libanim/core/format.h"
#include "libanim/core/limits.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/ops/common.h"
#include "libanim/track/rotation_spacing.h"

namespace anim {
namespace {

// Instants at which the hierarchy's reach is measured (evenly chosen among the checked ones): the
// reach only scales the per-track split, the check itself uses every instant.
constexpr std::size_t kExtentInstants = 256;
// What the JSON of a new time accessor costs in a file, about (bufferView, byteOffset, componentType,
// count, type, min and max of 17-digit floats: 110-130 bytes): the bytes the writer adds for each
// track that leaves a shared time accessor for times of its own, weighed against the keys it saves.
constexpr std::size_t kTimeAccessorJsonBytes = 120;
// Bisection steps of the split between a passing and a failing factor, and the halvings tried
// when even the first-order split fails the check.
constexpr int kBisectionSteps = 6;
constexpr int kNarrowingSteps = 3;

Result<void> check_options(const CompressOptions& o) {
  if (o.tolerance && !(std::isfinite(*o.tolerance) && *o.tolerance > 0))
    return usage_error("`tolerance` must be a positive distance, not " + format_number(*o.tolerance));
  if (o.distance && !(std::isfinite(*o.distance) && *o.distance >= 0))
    return usage_error("`distance` must be a distance >= 0, not " + format_number(*o.distance));
  if (o.angle_tolerance_deg &&
      !(std::isfinite(*o.angle_tolerance_deg) && *o.angle_tolerance_deg > 0 && *o.angle_tolerance_deg <= 180))
    return usage_error("`angle_tolerance_deg` must be an angle in (0, 180] degrees, not " +
                       format_number(*o.angle_tolerance_deg));
  return {};
}

bool is_transform(TrackPath path) {
  return path == TrackPath::kTranslation || path == TrackPath::kRotation || path == TrackPath::kScale;
}

// Steps of the kCompressCheckRateHz grid over the clip's span (a double: a hostile span of 1e38 s
// must be refused before anything is counted in integers).
double grid_steps(const Clip& clip) {
  return std::ceil((static_cast<double>(clip.end_s()) - clip.start_s()) * kCompressCheckRateHz);
}

// Every key time, kCompressCheckRateHz over the clip's span, and the middle between neighbours.
// Precondition: grid_steps(clip) was checked against the work limit.
std::vector<float> check_instants(const Clip& clip) {
  std::set<float> times;
  for (const Track& track : clip.tracks) times.insert(track.times.begin(), track.times.end());
  const double start = clip.start_s(), end = clip.end_s();
  const auto steps = static_cast<std::size_t>(grid_steps(clip));
  for (std::size_t i = 0; i <= steps && steps > 0; ++i)
    times.insert(static_cast<float>(start + (end - start) * static_cast<double>(i) / static_cast<double>(steps)));
  std::vector<float> out(times.begin(), times.end());
  const std::size_t n = out.size();
  for (std::size_t i = 0; i + 1 < n; ++i) out.push_back(out[i] + 0.5f * (out[i + 1] - out[i]));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The largest vertex displacement each morph target of `node`'s mesh can make (per unit weight),
// placed by the node's world stretch.
Result<std::vector<double>> target_reach(const Document& doc, int node, double stretch, std::size_t width) {
  std::vector<double> reach(width, 0.0);
  const Json& n = doc.json["nodes"][node];
  if (!n.is_object() || !n.contains("mesh") || !n["mesh"].is_number_unsigned()) return reach;
  const Json& mesh = doc.json["meshes"][n["mesh"].get<std::size_t>()];
  if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) return reach;
  for (const Json& primitive : mesh["primitives"]) {
    if (!primitive.is_object() || !primitive.contains("targets") || !primitive["targets"].is_array()) continue;
    const Json& targets = primitive["targets"];
    for (std::size_t t = 0; t < targets.size() && t < width; ++t) {
      if (!targets[t].is_object() || !targets[t].contains("POSITION")) continue;
      ANIM_TRY_ASSIGN(const int accessor, accessor_reference(doc, targets[t]["POSITION"], {"VEC3"}, "POSITION",
                                                             pointer_to("meshes", n["mesh"].get<std::size_t>())));
      ANIM_TRY_ASSIGN(const std::vector<float> offsets, read_accessor_floats(doc, accessor));
      for (std::size_t v = 0; v + 2 < offsets.size(); v += 3)
        reach[t] = std::max(reach[t], std::hypot(static_cast<double>(offsets[v]), offsets[v + 1], offsets[v + 2]));
    }
  }
  for (double& r : reach) r *= stretch;
  return reach;
}

// What a candidate measured against the original.
struct Check {
  double max_error = 0;
  int node = -1;
  double time_s = 0;
  double angle_rad = 0;
  double morph = 0;  // the largest morph-weight error, where and when it is
  int morph_node = -1;
  double morph_time_s = 0;
};

struct Candidate {
  Clip clip;
  std::vector<Quantization> quantization;  // how each track of clip is stored
  Check check;                             // of a failing candidate: only up to the instant where it failed
  std::size_t bytes = 0;                   // estimated from the tracks (track_bytes)
  bool original = false;                   // the input's own clip: nothing passed the check
};

// One animation's compression: the original, the hierarchy figures, and candidates built from a
// factor on the first-order split of the tolerance.
class ClipCompressor {
 public:
  ClipCompressor(const Document& doc, const NodeTree& tree, const Clip& original, double tolerance, double distance,
                 std::optional<double> angle_rad, bool quantize, std::size_t cache_bytes)
      : doc_(doc),
        tree_(tree),
        original_(original),
        tolerance_(tolerance),
        distance_(distance),
        angle_rad_(angle_rad),
        quantize_(quantize),
        cache_bytes_(cache_bytes),
        rest_(rest_pose(tree)) {}

  void set_lerp_players(bool on) { lerp_players_ = on; }

  Result<void> prepare() {
    const std::size_t nodes = tree_.parents.size();
    std::vector<bool> animated(nodes, false);
    affected_.assign(nodes, false);
    node_tracks_.assign(nodes, 0);
    for (const Channel& c : original_.channels) {
      if (c.node < 0 || !is_transform(c.path)) continue;
      animated[c.node] = true;
      ++node_tracks_[c.node];
    }
    // A node moves when it or an ancestor is animated; only those are checked.
    for (std::size_t i = 0; i < nodes; ++i) {
      std::size_t steps = 0;
      for (int a = static_cast<int>(i); a >= 0 && steps <= nodes && !affected_[i]; a = tree_.parents[a], ++steps)
        affected_[i] = animated[a];
    }
    std::size_t checked = 0;
    for (const bool a : affected_) checked += a ? 1 : 0;
    // Instants: the grid and its middles, every distinct key time and its middles (an upper bound;
    // the key times are in memory already, the grid is counted before it is made).
    std::vector<float> key_times;
    for (const Track& t : original_.tracks) key_times.insert(key_times.end(), t.times.begin(), t.times.end());
    std::sort(key_times.begin(), key_times.end());
    const double keys = static_cast<double>(std::unique(key_times.begin(), key_times.end()) - key_times.begin());
    const double instants = 2 * (grid_steps(original_) + 1 + keys);
    if (!(instants * static_cast<double>(std::max<std::size_t>(checked, 1)) <=
          static_cast<double>(kMaxCompressCheckWork)))
      return usage_error("checking " + clip_label() + " takes up to " + format_number(instants) + " instants x " +
                         std::to_string(checked) + " moving nodes, over the limit of " +
                         std::to_string(kMaxCompressCheckWork) + " node checks (compress a shorter animation)");
    instants_ = check_instants(original_);
    chains_ = chain_counts(tree_.parents, animated);
    for (std::size_t i = 0; i < nodes; ++i)
      if (affected_[i]) moving_.push_back(static_cast<int>(i));
    // Morph weights: the vertex reach of each target of the channels' meshes.
    const std::vector<glm::mat4> rest_world = world_matrices(tree_);
    for (const Channel& c : original_.channels) {
      if (c.path != TrackPath::kWeights || c.node < 0 || weight_reach_.count(c.node)) continue;
      ANIM_TRY_ASSIGN(auto reach, target_reach(doc_, c.node, spectral_norm(glm::dmat3(rest_world[c.node])),
                                               static_cast<std::size_t>(original_.tracks[c.track].width)));
      weight_reach_.emplace(c.node, std::move(reach));
      ANIM_TRY_ASSIGN(auto weights, rest_weights(c.node, original_.tracks[c.track].width));
      rest_weights_.emplace(c.node, std::move(weights));
      weight_count_ += weight_reach_.at(c.node).size();
    }
    // One pass over the original: the instants the hierarchy's reach is measured at, and the
    // original's side of the check for as many instants as the cache holds.
    const std::size_t row_bytes =
        moving_.size() * (sizeof(glm::mat4) + sizeof(double) + (angle_rad_ ? sizeof(glm::quat) : 0)) +
        weight_count_ * sizeof(double);
    cached_instants_ = row_bytes > 0 ? std::min(instants_.size(), cache_bytes_ / row_bytes) : instants_.size();
    original_world_.resize(cached_instants_ * moving_.size());
    original_stretch_.resize(cached_instants_ * moving_.size());
    if (angle_rad_) original_rotation_.resize(cached_instants_ * moving_.size());
    original_weights_.resize(cached_instants_ * weight_count_);
    std::vector<std::vector<glm::mat4>> worlds;
    const std::size_t step = std::max<std::size_t>(1, instants_.size() / kExtentInstants);
    ScenePoser poser(tree_, original_);
    for (std::size_t s = 0; s < instants_.size(); ++s) {
      if (s >= cached_instants_ && s % step != 0) continue;
      const ScenePose& a = poser.at(instants_[s]);
      if (s % step == 0) worlds.push_back(a.world);
      if (s < cached_instants_) {
        const std::size_t m = s * moving_.size();
        record(a, original_world_.data() + m, original_stretch_.data() + m,
               angle_rad_ ? original_rotation_.data() + m : nullptr, original_weights_.data() + s * weight_count_);
      }
    }
    extent_ = measure_extent(tree_.parents, worlds, distance_);
    int widest = 1;
    for (std::size_t i = 0; i < nodes; ++i) widest = std::max(widest, chains_[i] * std::max(node_tracks_[i], 1));
    widest_factor_ = widest;
    return {};
  }

  // The widest factor worth trying: every track given the whole tolerance.
  double widest_factor() const { return widest_factor_; }

  Candidate build(double factor) const {
    Candidate out;
    const std::size_t n = original_.tracks.size();
    std::vector<ReducedTrack> reduced(n);
    std::vector<double> tolerance(n, std::numeric_limits<double>::infinity());
    std::vector<ErrorMeasure> measure(n);
    std::vector<bool> reducible(n, true), used(n, false), shareable(n, false);
    std::vector<ReductionOptions> ro(n);
    std::vector<TrackPath> path(n, TrackPath::kOther);
    for (const Channel& c : original_.channels) {
      used[c.track] = true;
      const bool kept_path = c.node >= 0 && (is_transform(c.path) || c.path == TrackPath::kWeights);
      if (!kept_path || (path[c.track] != TrackPath::kOther && path[c.track] != c.path)) {
        reducible[c.track] = false;  // pointer and unknown paths, or one sampler driving two paths
        continue;
      }
      path[c.track] = c.path;
      const auto [m, tol] = channel_budget(c, factor);
      if (tol < tolerance[c.track]) {
        tolerance[c.track] = tol;
        measure[c.track] = m;
      }
    }
    for (std::size_t t = 0; t < n; ++t) {
      if (!used[t] || !reducible[t] || !(tolerance[t] < std::numeric_limits<double>::infinity())) {
        reduced[t].track = original_.tracks[t];
        continue;
      }
      ro[t].measure = measure[t];
      ro[t].tolerance = tolerance[t];
      const std::vector<Quantization> quantizations =
          quantize_ ? quantizations_for(original_.tracks[t], path[t]) : std::vector<Quantization>{};
      reduced[t] = reduce_narrowest(prepared(t, quantizations), ro[t], quantizations);
      ro[t].quantization = reduced[t].quantization;
      shareable[t] = true;
    }
    share_times(reduced, ro, shareable);
    if (lerp_players_)
      for (std::size_t t = 0; t < n; ++t)
        if (shareable[t] && path[t] == TrackPath::kRotation) space_for_lerp_players(original_.tracks[t], reduced[t]);
    // Channels whose one remaining key is the node's rest value go; the others keep their track.
    std::vector<int> renumber(n, -1);
    for (const Channel& c : original_.channels) {
      if (reducible[c.track] && drops_to_rest(c, reduced[c.track].track, tolerance[c.track], measure[c.track]))
        continue;
      if (renumber[c.track] < 0) {
        renumber[c.track] = static_cast<int>(out.clip.tracks.size());
        out.clip.tracks.push_back(reduced[c.track].track);
        out.quantization.push_back(reduced[c.track].quantization);
      }
      Channel kept = c;
      kept.track = renumber[c.track];
      out.clip.channels.push_back(kept);
    }
    out.clip.name = original_.name;
    keep_span(out, reduced);
    out.bytes = file_bytes(out);
    out.check = check(out.clip);
    return out;
  }

  // What a candidate adds to the file: its values, each distinct key time accessor once, and the
  // JSON of the time accessors the original did not have.
  std::size_t file_bytes(const Candidate& c) const {
    std::size_t bytes = 0;
    std::set<std::vector<float>> times;
    for (std::size_t t = 0; t < c.clip.tracks.size(); ++t) {
      bytes += c.clip.tracks[t].values.size() * quantization_bytes(c.quantization[t]);
      times.insert(c.clip.tracks[t].times);
    }
    for (const std::vector<float>& keys : times) {
      bytes += 4 * keys.size();
      const bool original = std::any_of(original_.tracks.begin(), original_.tracks.end(),
                                        [&](const Track& track) { return track.times == keys; });
      if (!original) bytes += kTimeAccessorJsonBytes;
    }
    return bytes;
  }

  bool passes(const Check& c) const {
    return c.max_error <= tolerance_ && c.morph <= tolerance_ && (!angle_rad_ || c.angle_rad <= *angle_rad_);
  }

  Candidate unchanged() const {
    Candidate out;
    out.clip = original_;
    out.quantization.assign(original_.tracks.size(), Quantization::kNone);
    out.original = true;
    return out;
  }

 private:
  std::string clip_label() const { return original_.name.empty() ? "the animation" : "'" + original_.name + "'"; }

  // Track t prepared for the reductions of every attempt: built by the first, which also fixes
  // its quantisations (they depend on the track's path alone, not on the attempt).
  const PreparedTrack& prepared(std::size_t t, const std::vector<Quantization>& quantizations) const {
    if (prepared_.empty()) prepared_.resize(original_.tracks.size());
    if (!prepared_[t]) prepared_[t].emplace(original_.tracks[t], quantizations);
    return *prepared_[t];
  }

  Result<std::vector<float>> rest_weights(int node, int width) const {
    const Json& n = doc_.json["nodes"][node];
    const int mesh = n.is_object() && n.contains("mesh") && n["mesh"].is_number_unsigned() ? n["mesh"].get<int>() : -1;
    if (mesh < 0) return std::vector<float>(static_cast<std::size_t>(width), 0.0f);
    return morph_weights_at(doc_, rest_, node, mesh, static_cast<std::size_t>(width));
  }

  // Tracks that share key times in the original pay for one time accessor together. Each group is
  // tried on common subsets of its keys (every k-th key, seams and the last key kept): a track
  // that fits a subset stores only its values there; the subset (or none: every track on its own
  // times) that costs the fewest bytes wins.
  void share_times(std::vector<ReducedTrack>& reduced, const std::vector<ReductionOptions>& ro,
                   const std::vector<bool>& shareable) const {
    std::map<std::vector<float>, std::vector<std::size_t>> groups;
    // A track reduced to one key stays so: it costs one value (or nothing, when it is the rest value
    // and its channel goes), which no shared set of keys beats.
    for (std::size_t t = 0; t < reduced.size(); ++t)
      if (shareable[t] && original_.tracks[t].interpolation != Interpolation::kCubicSpline &&
          reduced[t].track.key_count() > 1)
        groups[original_.tracks[t].times].push_back(t);
    // Tracks with equal times share one accessor: each pays its part of the times and their JSON.
    std::map<std::vector<float>, std::size_t> sharing;
    for (const ReducedTrack& r : reduced) ++sharing[r.track.times];
    constexpr std::size_t kSteps[] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
    for (const auto& group : groups) {
      // Named references, not a structured binding: the lambda below captures them (clang before 16
      // cannot capture structured bindings).
      const std::vector<float>& times = group.first;
      const auto& members = group.second;
      if (members.size() < 2) continue;
      const std::size_t n = times.size();
      std::vector<bool> seam(n, false);
      for (std::size_t k = 0; k + 1 < n; ++k)
        if (static_cast<double>(times[k + 1]) - times[k] < kSeamGapS) seam[k] = seam[k + 1] = true;
      // A choice's bytes: the data (the shared keys' times once), and the JSON of every time
      // accessor it adds (the original's is reused, equal new times share one).
      const auto cost_of = [&](const std::vector<std::optional<ReducedTrack>>& choice) {
        std::size_t bytes = 0;
        std::set<std::vector<float>> new_times;
        for (std::size_t i = 0; i < members.size(); ++i) {
          const ReducedTrack& r = choice[i] ? *choice[i] : reduced[members[i]];
          bytes += track_bytes(r.track, r.quantization) - (choice[i] ? 4 * r.track.times.size() : 0);
          if (r.track.times != times) new_times.insert(r.track.times);
        }
        const auto shared = std::find_if(choice.begin(), choice.end(), [](const auto& c) { return c.has_value(); });
        if (shared != choice.end()) bytes += 4 * (*shared)->track.times.size();
        return bytes + kTimeAccessorJsonBytes * new_times.size();
      };
      std::vector<std::optional<ReducedTrack>> best(members.size());
      std::size_t best_cost = cost_of(best);
      for (const std::size_t step : kSteps) {
        if (step + 1 >= n && step > 1) break;
        std::vector<std::size_t> keep;
        for (std::size_t k = 0; k < n; ++k)
          if (k % step == 0 || seam[k] || k + 1 == n) keep.push_back(k);
        std::vector<std::optional<ReducedTrack>> choice(members.size());
        for (std::size_t i = 0; i < members.size(); ++i) {
          const ReducedTrack& own = reduced[members[i]];
          const std::size_t own_times =
              own.track.times == times
                  ? 0
                  : (4 * own.track.times.size() + kTimeAccessorJsonBytes) / sharing.at(own.track.times);
          const std::size_t own_bytes = own.track.values.size() * quantization_bytes(own.quantization) + own_times;
          auto shared = reduce_to_keys(*prepared_[members[i]], keep, ro[members[i]]);
          // Per track: its values on the shared keys against its own values and its part of their times.
          if (shared && track_bytes(shared->track, shared->quantization) - 4 * keep.size() < own_bytes)
            choice[i] = std::move(shared);
        }
        const std::size_t cost = cost_of(choice);
        if (cost < best_cost) {
          best_cost = cost;
          best = std::move(choice);
        }
      }
      for (std::size_t i = 0; i < members.size(); ++i)
        if (best[i]) reduced[members[i]] = std::move(*best[i]);
    }
  }

  // Adds slerp samples to the intervals of `reduced` that replace two or more original intervals
  // and turn more than kMaxKeyAngle_deg (an interval the input already had stays as it was), the
  // samples quantised as the track is stored so that the check sees what is written.
  static void space_for_lerp_players(const Track& original, ReducedTrack& reduced) {
    Track& track = reduced.track;
    if (track.interpolation != Interpolation::kLinear || track.kind != ValueKind::kQuaternion) return;
    std::vector<TimeSpan> merged;
    std::size_t k = 0;  // original keys are a superset of the kept ones (times are copied exactly)
    for (std::size_t i = 0; i + 1 < track.key_count(); ++i) {
      while (k < original.key_count() && original.times[k] <= track.times[i]) ++k;
      if (k < original.key_count() && original.times[k] < track.times[i + 1])
        merged.push_back({track.times[i], track.times[i + 1]});
    }
    if (merged.empty()) return;
    // Within kMaxKeysPerTrack: every added key splits an interval of the original's span at most
    // 180/34 times, and the reduced track has fewer keys than the original.
    if (!space_rotation_keys(track, merged, "anim-compress")) return;
    for (float& v : track.values) v = quantize_value(v, reduced.quantization);
  }

  // The measure and tolerance of one channel's track: factor * tolerance shared by the animated
  // nodes on the node's longest chain and by the node's own transform tracks.
  std::pair<ErrorMeasure, double> channel_budget(const Channel& c, double factor) const {
    const std::size_t j = static_cast<std::size_t>(c.node);
    ErrorMeasure m;
    if (c.path == TrackPath::kWeights) {
      m.metric = ValueMetric::kWeighted;
      const auto it = weight_reach_.find(c.node);
      if (it != weight_reach_.end()) m.weights = it->second;
      return {m, tolerance_ * std::min(factor, 1.0)};
    }
    const double share = factor * tolerance_ / (std::max(chains_[j], 1) * std::max(node_tracks_[j], 1));
    double tol = share;
    if (c.path == TrackPath::kTranslation) {
      m.scale = extent_.parent_scale[j];
    } else if (c.path == TrackPath::kRotation) {
      m.metric = ValueMetric::kAngle;
      m.scale = extent_.reach[j];
      if (angle_rad_) tol = std::min(tol, m.scale * factor * *angle_rad_ / std::max(chains_[j], 1));
    } else {
      m.scale = extent_.own_scale[j] > 0 ? extent_.reach[j] / extent_.own_scale[j] : 0.0;
    }
    return {m, tol};
  }

  bool drops_to_rest(const Channel& c, const Track& track, double tolerance, const ErrorMeasure& measure) const {
    if (track.key_count() != 1) return false;
    const Transform& rest = rest_.local[c.node];
    float value[4];
    switch (c.path) {
      case TrackPath::kTranslation:
        value[0] = rest.translation.x, value[1] = rest.translation.y, value[2] = rest.translation.z;
        break;
      case TrackPath::kRotation:
        value[0] = rest.rotation.x, value[1] = rest.rotation.y, value[2] = rest.rotation.z, value[3] = rest.rotation.w;
        break;
      case TrackPath::kScale:
        value[0] = rest.scale.x, value[1] = rest.scale.y, value[2] = rest.scale.z;
        break;
      case TrackPath::kWeights: {
        const auto it = rest_weights_.find(c.node);
        if (it == rest_weights_.end() || it->second.size() != static_cast<std::size_t>(track.width)) return false;
        return holds(original_.tracks[c.track], it->second.data(), tolerance, measure);
      }
      default:
        return false;
    }
    return holds(original_.tracks[c.track], value, tolerance, measure);
  }

  // Whether `value` stays within tolerance of every key of `original`.
  static bool holds(const Track& original, const float* value, double tolerance, const ErrorMeasure& measure) {
    for (std::size_t k = 0; k < original.key_count(); ++k)
      if (value_error(measure, value, original.key_value(k), original.width) > tolerance) return false;
    return true;
  }

  // The animation's first and last instants stay where they were: players take its duration from
  // them. When reduction left no track there, the first kept channel whose track reached them gets
  // its one key repeated at its original first and last key times (a dropped channel comes back so
  // only when no kept one reached them).
  void keep_span(Candidate& out, const std::vector<ReducedTrack>& reduced) const {
    const float start = original_.start_s(), end = original_.end_s();
    const auto covered = [&] {
      return !out.clip.tracks.empty() && out.clip.start_s() == start && out.clip.end_s() == end;
    };
    if (covered()) return;
    const auto present = [&](const Channel& c) {
      return std::any_of(out.clip.channels.begin(), out.clip.channels.end(),
                         [&](const Channel& k) { return k.node == c.node && k.path == c.path; });
    };
    // Channels still there first: a dropped one comes back only when no kept one reaches the ends.
    std::vector<Channel> order;
    for (const bool kept : {true, false})
      for (const Channel& c : original_.channels)
        if (present(c) == kept) order.push_back(c);
    for (const Channel& c : order) {
      const Track& original = original_.tracks[c.track];
      if (original.start_s() != start && original.end_s() != end) continue;
      Track span = reduced[c.track].track;
      if (span.key_count() == 1) {
        // A constant track held within tolerance: the same value at the original first and last key.
        span.times = {original.times.front(), original.times.back()};
        span.values.insert(span.values.end(), span.values.begin(), span.values.begin() + span.stride());
        if (original.times.size() == 1) span = reduced[c.track].track;
      }
      out.clip.channels.erase(std::remove_if(out.clip.channels.begin(), out.clip.channels.end(),
                                             [&](const Channel& k) { return k.node == c.node && k.path == c.path; }),
                              out.clip.channels.end());
      Channel kept = c;
      kept.track = static_cast<int>(out.clip.tracks.size());
      out.clip.tracks.push_back(std::move(span));
      out.quantization.push_back(reduced[c.track].quantization);
      out.clip.channels.push_back(kept);
      if (covered()) break;
    }
    // Tracks no channel uses any more (replaced above) are removed.
    std::vector<int> renumber(out.clip.tracks.size(), -1);
    Clip clip;
    clip.name = out.clip.name;
    std::vector<Quantization> quantization;
    for (Channel c : out.clip.channels) {
      if (renumber[c.track] < 0) {
        renumber[c.track] = static_cast<int>(clip.tracks.size());
        clip.tracks.push_back(out.clip.tracks[c.track]);
        quantization.push_back(out.quantization[c.track]);
      }
      c.track = renumber[c.track];
      clip.channels.push_back(c);
    }
    // Channel order as in the original (a restored channel was appended).
    std::stable_sort(clip.channels.begin(), clip.channels.end(),
                     [](const Channel& a, const Channel& b) { return a.source < b.source; });
    out.clip = std::move(clip);
    out.quantization = std::move(quantization);
  }

  // The original's side of the check at one instant: per moving node (moving_'s order) its world
  // matrix, that matrix's stretch and, with an angle tolerance, its world rotation; per morph weight
  // (weight_reach_'s order) the original's value as the check reads it.
  struct OriginalRow {
    const glm::mat4* world;
    const double* stretch;
    const glm::quat* rotation;  // null without an angle tolerance
    const double* weights;
  };

  // The weights a channel set on `node` in the pose; none when no channel did (a candidate whose
  // weights channel went back to the rest weights poses no weights at all).
  static std::span<const float> weights_in(const ScenePose& pose, int node) {
    const auto n = static_cast<std::size_t>(node);
    return n < pose.pose.weights.size() ? std::span<const float>(pose.pose.weights[n]) : std::span<const float>();
  }

  void record(const ScenePose& a, glm::mat4* world, double* stretch, glm::quat* rotation, double* weights) const {
    for (std::size_t k = 0; k < moving_.size(); ++k) {
      const glm::mat4& m = a.world[moving_[k]];
      world[k] = m;
      stretch[k] = distance_ > 0 ? spectral_norm(glm::dmat3(m)) : 0.0;
      if (rotation) rotation[k] = from_matrix(m).rotation;
    }
    for (const auto& [node, reach] : weight_reach_) {
      const std::span<const float> w = weights_in(a, node);
      const auto& rest = rest_weights_.at(node);
      for (std::size_t k = 0; k < reach.size(); ++k)
        *weights++ = k < w.size() ? w[k] : (k < rest.size() ? rest[k] : 0.0);
    }
  }

  // The candidate against the original at every checked instant (the original's side from the cache,
  // or recomputed past it), stopping at the first instant where it fails: a failing candidate's
  // figures are never reported, only that it fails.
  Check check(const Clip& candidate) const {
    Check out;
    ScenePoser poser(tree_, candidate);
    std::optional<ScenePoser> original;
    std::vector<glm::mat4> world;
    std::vector<double> stretch, weights;
    std::vector<glm::quat> rotation;
    if (cached_instants_ < instants_.size()) {
      original.emplace(tree_, original_);
      world.resize(moving_.size());
      stretch.resize(moving_.size());
      if (angle_rad_) rotation.resize(moving_.size());
      weights.resize(weight_count_);
    }
    for (std::size_t s = 0; s < instants_.size(); ++s) {
      const float t = instants_[s];
      OriginalRow a;
      if (s < cached_instants_) {
        const std::size_t m = s * moving_.size();
        a = {original_world_.data() + m, original_stretch_.data() + m,
             angle_rad_ ? original_rotation_.data() + m : nullptr, original_weights_.data() + s * weight_count_};
      } else {
        record(original->at(t), world.data(), stretch.data(), angle_rad_ ? rotation.data() : nullptr, weights.data());
        a = {world.data(), stretch.data(), angle_rad_ ? rotation.data() : nullptr, weights.data()};
      }
      const ScenePose& b = poser.at(t);
      for (std::size_t k = 0; k < moving_.size(); ++k) {
        const int i = moving_[k];
        // Equal matrices are no error (transform_error gives 0, or NaN for an infinite origin, which
        // the comparison below ignores alike), and they are common where a candidate kept a chain's keys.
        const double e =
            a.world[k] == b.world[i] ? 0.0 : transform_error(a.world[k], a.stretch[k], b.world[i], distance_);
        if (e > out.max_error) {
          out.max_error = e;
          out.node = i;
          out.time_s = t;
        }
        if (angle_rad_) {
          const glm::quat qa = a.rotation[k], qb = from_matrix(b.world[i]).rotation;
          const float va[4] = {qa.x, qa.y, qa.z, qa.w}, vb[4] = {qb.x, qb.y, qb.z, qb.w};
          out.angle_rad = std::max(out.angle_rad, value_error({ValueMetric::kAngle, 1.0, {}}, va, vb, 4));
        }
      }
      const double* x = a.weights;
      for (const auto& [node, reach] : weight_reach_) {
        const std::span<const float> wb = weights_in(b, node);
        const auto& rest = rest_weights_.at(node);
        double e = 0;
        for (std::size_t k = 0; k < reach.size(); ++k) {
          const double y = k < wb.size() ? wb[k] : (k < rest.size() ? rest[k] : 0.0);
          e += std::abs(*x++ - y) * reach[k];
        }
        if (e > out.morph) {
          out.morph = e;
          out.morph_node = node;
          out.morph_time_s = t;
        }
      }
      if (!passes(out)) break;
    }
    return out;
  }

  const Document& doc_;
  const NodeTree& tree_;
  const Clip& original_;
  double tolerance_, distance_;
  std::optional<double> angle_rad_;
  bool quantize_;
  std::size_t cache_bytes_;
  Pose rest_;
  std::vector<float> instants_;
  std::vector<bool> affected_;
  std::vector<int> moving_;  // the nodes checked: affected_ ones, in increasing order
  // The original's side of the check at the first cached_instants_ instants (OriginalRow's layout,
  // one row after another): at most cache_bytes_.
  std::size_t cached_instants_ = 0;
  std::size_t weight_count_ = 0;  // morph weights checked: the sum of weight_reach_'s sizes
  std::vector<glm::mat4> original_world_;
  std::vector<double> original_stretch_;
  std::vector<glm::quat> original_rotation_;
  std::vector<double> original_weights_;
  std::vector<int> node_tracks_;  // transform channels per node
  std::vector<int> chains_;
  HierarchyExtent extent_;
  std::map<int, std::vector<double>> weight_reach_;
  std::map<int, std::vector<float>> rest_weights_;
  double widest_factor_ = 1;
  bool lerp_players_ = true;
  mutable std::vector<std::optional<PreparedTrack>> prepared_;  // see prepared()
};

// The smallest passing candidate: the first-order split (factor 1), widened by bisection on a log
// scale towards the widest factor, or narrowed by halvings when factor 1 fails; the original when
// nothing passes.
Candidate best_candidate(const ClipCompressor& compressor) {
  Candidate first = compressor.build(1.0);
  if (!compressor.passes(first.check)) {
    double factor = 1.0;
    for (int i = 0; i < kNarrowingSteps; ++i) {
      factor *= 0.5;
      Candidate c = compressor.build(factor);
      if (compressor.passes(c.check)) return c;
    }
    return compressor.unchanged();
  }
  Candidate best = std::move(first);
  double pass = 1.0, fail = compressor.widest_factor();
  if (fail <= pass) return best;
  Candidate widest = compressor.build(fail);
  if (compressor.passes(widest.check)) return widest.bytes <= best.bytes ? std::move(widest) : std::move(best);
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double factor = std::sqrt(pass * fail);
    Candidate c = compressor.build(factor);
    if (compressor.passes(c.check)) {
      pass = factor;
      if (c.bytes <= best.bytes) best = std::move(c);
    } else {
      fail = factor;
    }
  }
  return best;
}

OutputStorage storage_of(Quantization q) {
  switch (q) {
    case Quantization::kSigned16:
      return OutputStorage::kSigned16;
    case Quantization::kUnsigned16:
      return OutputStorage::kUnsigned16;
    case Quantization::kUnsigned8:
      return OutputStorage::kUnsigned8;
    case Quantization::kSigned8:
      return OutputStorage::kSigned8;
    case Quantization::kNone:
      break;
  }
  return OutputStorage::kFloat;
}

std::size_t key_count(const Clip& clip) {
  std::size_t keys = 0;
  for (const Track& t : clip.tracks) keys += t.key_count();
  return keys;
}

}  // namespace

Result<CompressReport> compress(Document& doc, const CompressOptions& options) {
  ANIM_TRY(check_options(options));
  ANIM_TRY_ASSIGN(const std::vector<int> selected, select_animations(doc, options.animation));
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  CompressReport report;
  report.model_size = model_size(doc, tree);
  report.tolerance = options.tolerance.value_or(kDefaultCompressToleranceFraction * report.model_size);
  report.distance = options.distance.value_or(kDefaultCompressDistanceFraction * report.model_size);
  report.angle_tolerance_deg = options.angle_tolerance_deg;
  report.quantize = options.quantize;
  std::optional<double> angle_rad;
  if (options.angle_tolerance_deg) angle_rad = *options.angle_tolerance_deg * std::numbers::pi / 180.0;
  if (report.model_size > 0 && report.tolerance > report.model_size)
    report.warnings.push_back(make_warning("`tolerance` " + format_number(report.tolerance) +
                                           " is larger than the whole model (" + format_number(report.model_size) +
                                           ", the diagonal of the box around its nodes and meshes): it bounds "
                                           "nothing a viewer would see"));
  for (const int index : selected) {
    ANIM_TRY_ASSIGN(const Clip original, read_clip(doc, index));
    CompressedAnimation entry;
    entry.index = index;
    entry.name = original.name;
    entry.tracks_before = original.channels.size();
    entry.keys_before = key_count(original);
    entry.bytes_before = animation_data_bytes(doc, index);
    ClipCompressor compressor(doc, tree, original, report.tolerance, report.distance, angle_rad, options.quantize,
                              options.cache_bytes);
    compressor.set_lerp_players(options.lerp_players);
    ANIM_TRY(compressor.prepare());
    const Candidate best = best_candidate(compressor);
    entry.unchanged = best.original;
    if (!entry.unchanged) {
      std::vector<OutputStorage> storage;
      for (const Quantization q : best.quantization) storage.push_back(storage_of(q));
      write_clip(doc, index, best.clip, storage);
    }
    entry.tracks_after = best.clip.channels.size();
    entry.keys_after = key_count(best.clip);
    entry.bytes_after = animation_data_bytes(doc, index);
    entry.max_error = best.check.max_error;
    entry.max_error_node = best.check.node;
    entry.max_error_node_name = node_name(doc, best.check.node);
    entry.max_error_time_s = best.check.time_s;
    entry.max_angle_error_deg = best.check.angle_rad * 180.0 / std::numbers::pi;
    entry.max_morph_error = best.check.morph;
    entry.max_morph_error_node = best.check.morph_node;
    entry.max_morph_error_node_name = node_name(doc, best.check.morph_node);
    entry.max_morph_error_time_s = best.check.morph_time_s;
    entry.morph_weights = std::any_of(original.channels.begin(), original.channels.end(),
                                      [](const Channel& c) { return c.path == TrackPath::kWeights && c.node >= 0; });
    if (entry.unchanged)
      report.warnings.push_back(make_warning(
          "animation " + animation_label(doc, index) + " left as it was: no reduction stayed within the tolerance",
          "/animations/" + std::to_string(index)));
    report.max_error = std::max(report.max_error, entry.max_error);
    report.animations.push_back(std::move(entry));
  }
  return report;
}

std::string compress_report_json(const CompressReport& r) {
  Json j;
  j["model_size"] = r.model_size;
  j["tolerance"] = r.tolerance;
  j["distance"] = r.distance;
  j["angle_tolerance_deg"] = r.angle_tolerance_deg ? Json(*r.angle_tolerance_deg) : Json(nullptr);
  j["quantize"] = r.quantize;
  Json animations = Json::array();
  for (const CompressedAnimation& a : r.animations) {
    Json e;
    e["index"] = a.index;
    e["name"] = a.name;
    e["channels_before"] = a.tracks_before;
    e["channels_after"] = a.tracks_after;
    e["keys_before"] = a.keys_before;
    e["keys_after"] = a.keys_after;
    e["bytes_before"] = a.bytes_before;
    e["bytes_after"] = a.bytes_after;
    e["max_error"] = a.max_error;
    e["max_error_relative"] = r.model_size > 0 ? a.max_error / r.model_size : 0.0;
    e["max_error_node"] = a.max_error_node;
    e["max_error_node_name"] = a.max_error_node_name;
    e["max_error_time_s"] = a.max_error_time_s;
    if (r.angle_tolerance_deg) e["max_angle_error_deg"] = a.max_angle_error_deg;
    e["max_morph_error"] = a.max_morph_error;
    e["max_morph_error_relative"] = r.model_size > 0 ? a.max_morph_error / r.model_size : 0.0;
    e["max_morph_error_node"] = a.max_morph_error_node;
    e["max_morph_error_node_name"] = a.max_morph_error_node_name;
    e["max_morph_error_time_s"] = a.max_morph_error_time_s;
    e["unchanged"] = a.unchanged;
    animations.push_back(std::move(e));
  }
  j["animations"] = std::move(animations);
  j["max_error"] = r.max_error;
  if (r.input_file_bytes) j["input_file_bytes"] = *r.input_file_bytes;
  if (r.output_file_bytes) j["output_file_bytes"] = *r.output_file_bytes;
  Json warnings = Json::array();
  for (const Warning& w : r.warnings) warnings.push_back(w.message);
  j["warnings"] = std::move(warnings);
  return j.dump(2) + "\n";
}

}  // namespace anim
