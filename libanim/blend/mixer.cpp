// Weighted, faded composition of cycles and actions into one pose per instant.
#include "libanim/blend/mixer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "libanim/math/quat.h"

namespace anim {
namespace {

float clip_period(const Clip& clip) { return clip.end_s(); }

struct Accumulator {
  glm::vec3 translation{0.0f};
  glm::vec4 rotation{0.0f};  // x, y, z, w summed
  glm::vec3 scale{0.0f};
  std::vector<float> weights;
  float w_translation = 0, w_rotation = 0, w_scale = 0, w_weights = 0;
};

}  // namespace

double layer_off_time(const MixLayer& layer) {
  double off = std::numeric_limits<double>::infinity();
  if (layer.mode == PlayMode::kAction) off = layer.start_s + clip_period(*layer.clip) / layer.speed;
  if (layer.end_s) off = std::min(off, *layer.end_s);
  return off;
}

double layer_weight(const MixLayer& layer, double t) {
  const double off = layer_off_time(layer);
  if (t < layer.start_s || t > off) return 0.0;
  double fade = 1.0;
  if (layer.fade_in_s > 0) fade = std::min(fade, (t - layer.start_s) / layer.fade_in_s);
  if (layer.fade_out_s > 0 && std::isfinite(off)) fade = std::min(fade, (off - t) / layer.fade_out_s);
  return layer.weight * std::clamp(fade, 0.0, 1.0);
}

double layer_clip_time(const MixLayer& layer, double t) {
  const double u = (t - layer.start_s) * layer.speed;
  const double period = clip_period(*layer.clip);
  if (layer.mode == PlayMode::kAction || period <= 0) return std::clamp(u, 0.0, std::max(period, 0.0));
  const double wrapped = std::fmod(u, period);
  return wrapped < 0 ? wrapped + period : wrapped;
}

namespace {

// Adds one non-additive layer's samples at clip time `time`, weighted by `wf`, into `acc`.
void accumulate_layer(const MixLayer& layer, float time, float wf, std::vector<Accumulator>& acc) {
  std::array<float, 4> v{};
  for (const Channel& c : layer.clip->channels) {
    if (c.node < 0 || (!layer.node_mask.empty() && !layer.node_mask[c.node])) continue;
    const Track& track = layer.clip->tracks[c.track];
    Accumulator& a = acc[c.node];
    switch (c.path) {
      case TrackPath::kTranslation:
        sample_track(track, time, std::span<float>(v.data(), 3));
        a.translation += wf * glm::vec3(v[0], v[1], v[2]);
        a.w_translation += wf;
        break;
      case TrackPath::kScale:
        sample_track(track, time, std::span<float>(v.data(), 3));
        a.scale += wf * glm::vec3(v[0], v[1], v[2]);
        a.w_scale += wf;
        break;
      case TrackPath::kRotation: {
        sample_track(track, time, std::span<float>(v.data(), 4));
        glm::vec4 q(v[0], v[1], v[2], v[3]);
        // q and -q are one rotation: sum them on the first contributor's hemisphere.
        if (a.w_rotation > 0 && glm::dot(q, a.rotation) < 0) q = -q;
        a.rotation += wf * q;
        a.w_rotation += wf;
        break;
      }
      case TrackPath::kWeights: {
        std::vector<float> m(track.width);
        sample_track(track, time, m);
        if (a.weights.size() < m.size()) a.weights.resize(m.size(), 0.0f);
        for (std::size_t k = 0; k < m.size(); ++k) a.weights[k] += wf * m[k];
        a.w_weights += wf;
        break;
      }
      default:
        break;
    }
  }
}

// The weighted averages of `a`, mixed with the rest value where the weights sum to less than 1.
void resolve_node(const Accumulator& a, const Transform& base, Transform& local, std::vector<float>& weights) {
  if (a.w_translation > 0) {
    const glm::vec3 avg = a.translation / a.w_translation;
    local.translation = a.w_translation < 1 ? glm::mix(base.translation, avg, a.w_translation) : avg;
  }
  if (a.w_scale > 0) {
    const glm::vec3 avg = a.scale / a.w_scale;
    local.scale = a.w_scale < 1 ? glm::mix(base.scale, avg, a.w_scale) : avg;
  }
  if (a.w_rotation > 0) {
    const glm::vec4 s = a.rotation / std::max(glm::length(a.rotation), 1e-30f);
    const glm::quat avg(s.w, s.x, s.y, s.z);
    local.rotation = a.w_rotation < 1 ? slerp_shortest(base.rotation, avg, a.w_rotation) : avg;
  }
  if (a.w_weights > 0) {
    std::vector<float> base_w = weights;
    base_w.resize(a.weights.size(), 0.0f);
    weights.resize(a.weights.size());
    for (std::size_t k = 0; k < a.weights.size(); ++k) {
      const float avg = a.weights[k] / a.w_weights;
      weights[k] = a.w_weights < 1 ? base_w[k] + (avg - base_w[k]) * a.w_weights : avg;
    }
  }
}

// Applies an additive layer on top of the mixed pose: translations and scales add, rotations
// multiply (each scaled by the layer's weight).
void apply_additive(const MixLayer& layer, float time, float wf, Pose& out) {
  std::array<float, 4> v{};
  for (const Channel& c : layer.clip->channels) {
    if (c.node < 0 || (!layer.node_mask.empty() && !layer.node_mask[c.node])) continue;
    const Track& track = layer.clip->tracks[c.track];
    Transform& local = out.local[c.node];
    if (c.path == TrackPath::kTranslation || c.path == TrackPath::kScale) {
      sample_track(track, time, std::span<float>(v.data(), 3));
      const glm::vec3 delta(v[0], v[1], v[2]);
      (c.path == TrackPath::kTranslation ? local.translation : local.scale) += wf * delta;
    } else if (c.path == TrackPath::kRotation) {
      sample_track(track, time, std::span<float>(v.data(), 4));
      const glm::quat delta(v[3], v[0], v[1], v[2]);
      local.rotation = glm::normalize(local.rotation * slerp_shortest(glm::quat(1, 0, 0, 0), delta, wf));
    }
  }
}

}  // namespace

double mix_pose(const std::vector<MixLayer>& layers, double t, const Pose& rest, Pose& out) {
  const std::size_t nodes = rest.local.size();
  out.local = rest.local;
  out.weights = rest.weights;
  out.weights.resize(nodes);
  std::vector<Accumulator> acc(nodes);
  double total = 0;
  for (const MixLayer& layer : layers) {
    const double w = layer.additive ? 0.0 : layer_weight(layer, t);
    if (w <= 0) continue;
    total += w;
    accumulate_layer(layer, static_cast<float>(layer_clip_time(layer, t)), static_cast<float>(w), acc);
  }
  for (std::size_t n = 0; n < nodes; ++n) resolve_node(acc[n], rest.local[n], out.local[n], out.weights[n]);
  for (const MixLayer& layer : layers) {
    const double w = layer.additive ? layer_weight(layer, t) : 0.0;
    if (w > 0) apply_additive(layer, static_cast<float>(layer_clip_time(layer, t)), static_cast<float>(w), out);
  }
  return total;
}

}  // namespace anim
