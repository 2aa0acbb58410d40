// ClipSampler: per-track cursors and SIMD groups of cached key pairs, computing apply_clip's formulas
// (libanim/track/track.cpp) lane by lane with the same IEEE operations in the same order.
#include "libanim/sample/clip_sampler.h"

#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>

#include "libanim/math/lanes.h"

namespace anim {
namespace {

using lanes::M4;
using lanes::V4;

constexpr float kInf = std::numeric_limits<float>::infinity();
// track.cpp's kNlerpMinDot: above it slerp is replaced by normalised lerp.
constexpr float kNlerpMinDot = 0.9999f;

// The next float above a finite x (std::nextafter(x, inf), without the library call).
inline float next_up(float x) {
  if (x == 0.0f) return std::numeric_limits<float>::denorm_min();
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  return std::bit_cast<float>(x > 0.0f ? bits + 1 : bits - 1);
}

// Last k in [first, first + count) with times[k] <= t, given times[first] <= t: a binary search by
// powers of two whose steps compile to conditional moves (seeks cost no mispredictions).
std::size_t find_segment(const float* times, std::size_t first, std::size_t count, float t) {
  std::size_t k = first;
  for (std::size_t step = std::bit_floor(count); step > 0; step >>= 1)
    k = k + step < first + count && times[k + step] <= t ? k + step : k;
  return k;
}

// The entry sample_track's branches pick at t: 0 before the first key (or at it, or NaN), n after
// the last, k + 1 for the interval [times[k], times[k + 1]). The search starts where evenly spaced
// keys would put t (keys_per_s: (n - 1) over the clip's key span), which is the interval itself or
// a neighbour for baked clips; only the comparisons decide.
std::size_t locate(const float* times, std::size_t n, float keys_per_s, float t) {
  assert(n > 0);
  if (!(t > times[0])) return 0;
  if (t >= times[n - 1]) return n;
  // times[0] < t < times[n - 1]: n >= 2 and the interval is in [0, n - 2].
  const float guess = (t - times[0]) * keys_per_s;
  std::size_t k = guess < static_cast<float>(n - 2) ? static_cast<std::size_t>(guess) : n - 2;
  if (times[k] <= t) {
    if (t >= times[k + 1]) k = t < times[k + 2] ? k + 1 : find_segment(times, k + 2, n - 1 - (k + 2), t);
  } else {
    k = k >= 1 && times[k - 1] <= t ? k - 1 : find_segment(times, 0, k, t);
  }
  return k + 1;
}

// Bounds of entry e of a track with n keys (see the header).
void entry_bounds(const Track& track, std::size_t e, float& lo, float& hi) {
  const std::size_t n = track.times.size();
  const float* times = track.times.data();
  const float after_first = next_up(times[0]);
  if (n == 1) {
    lo = -kInf;
    hi = kInf;
  } else if (e == 0) {
    lo = -kInf;
    hi = after_first;
  } else if (e == n) {
    lo = times[n - 1];
    hi = kInf;
  } else {
    lo = e == 1 ? after_first : times[e - 1];
    hi = times[e];
  }
}

// The key an entry holds, or -1 when it interpolates keys e - 1 and e.
std::ptrdiff_t held_key(const Track& track, std::size_t e) {
  const std::size_t n = track.times.size();
  if (e == 0) return 0;
  if (e == n) return static_cast<std::ptrdiff_t>(n - 1);
  return track.interpolation == Interpolation::kStep ? static_cast<std::ptrdiff_t>(e - 1) : -1;
}

inline int current_bits(const float* lo, const float* hi, V4 t) {
  return lanes::bits((lanes::load(lo) <= t) & (t < lanes::load(hi)));
}

// track.cpp's normalize4 on four quaternions (components in q[0..3]): zero or NaN ones become the identity.
inline void normalize_lanes(V4 q[4]) {
  const V4 len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  const M4 ok = len2 > lanes::splat(0.0f);
  const V4 inv = 1.0f / lanes::sqrt_lanes(len2);
  for (int c = 0; c < 4; ++c) q[c] = lanes::select(ok, q[c] * inv, lanes::splat(c == 3 ? 1.0f : 0.0f));
}

bool grouped_vec3(const Track& track, TrackPath path) {
  return (path == TrackPath::kTranslation || path == TrackPath::kScale) && track.kind == ValueKind::kVector &&
         track.width == 3 && track.interpolation != Interpolation::kCubicSpline;
}

bool grouped_quat(const Track& track, TrackPath path) {
  return path == TrackPath::kRotation && track.kind == ValueKind::kQuaternion && track.width == 4 &&
         track.interpolation != Interpolation::kCubicSpline;
}

// Moves lane i of a group to entry e: one float per field into the structures of arrays.
template <class Group, class Entry>
inline void load(Group& g, int i, const Entry& entry) {
  g.lo[i] = entry.lo;
  g.hi[i] = entry.hi;
  g.t0[i] = entry.t0;
  g.td[i] = entry.td;
  g.live[i] = entry.live;
  if constexpr (requires { entry.b_near; }) {  // a rotation
    g.linear[i] = entry.linear;
    g.angle[i] = entry.angle;
    for (int c = 0; c < 4; ++c) {
      g.a[c][i] = entry.a[c];
      g.b_near[c][i] = entry.b_near[c];
    }
  } else {
    for (int c = 0; c < 3; ++c) {
      g.a[c][i] = entry.a[c];
      g.diff[c][i] = entry.diff[c];
    }
  }
}

// Brings every lane of a group that t left onto its entry: the next one first (playback), else a
// search, done once per call for all the tracks that share their key times.
template <class Group, class Entry, class Timeline>
inline void update(Group& g, const std::vector<Entry>& entries, std::vector<Timeline>& timelines, std::uint64_t stamp,
                   float t, V4 tt) {
  const int current = current_bits(g.lo, g.hi, tt);
  if (current == 0xF) return;
  for (int i = 0; i < 4; ++i) {
    if (current & (1 << i)) continue;
    auto& lane = g.lane[i];
    if (!lane.times) continue;
    const Entry* table = entries.data() + lane.first;
    std::size_t e = lane.entry + 1;
    if (!(e <= lane.count && table[e].lo <= t && t < table[e].hi)) {
      Timeline& timeline = timelines[lane.timeline];
      if (timeline.stamp != stamp) {
        timeline.entry = static_cast<std::uint32_t>(locate(lane.times, lane.count, timeline.keys_per_s, t));
        timeline.stamp = stamp;
      }
      e = timeline.entry;
    }
    lane.entry = static_cast<std::uint32_t>(e);
    load(g, i, table[e]);
  }
}

}  // namespace

ClipSampler::ClipSampler(const Clip& clip) {
  // apply_clip lets the last channel on a node's path win; keep only that one.
  std::map<std::pair<int, TrackPath>, std::size_t> last;
  for (std::size_t i = 0; i < clip.channels.size(); ++i) {
    const Channel& c = clip.channels[i];
    if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
    last[{c.node, c.path}] = i;
  }
  // Opens a group (of padding lanes) when the last one is full; a lo above every time makes the
  // first sample load the new lane.
  const auto add_lane = [](auto& groups, int& used, const Lane& lane) {
    if (used == 4) {
      groups.emplace_back();
      used = 0;
    }
    groups.back().lane[used] = lane;
    groups.back().lo[used++] = kInf;
  };
  int vec3_used = 4, quat_used = 4;
  // Tracks with equal key times (glTF samplers often share one input accessor) share one search.
  // Equal compares -0 and +0 alike, as does every bound an entry index depends on.
  std::map<std::vector<float>, std::uint32_t> timeline_of;
  for (std::size_t i = 0; i < clip.channels.size(); ++i) {
    const Channel& c = clip.channels[i];
    if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
    if (last[{c.node, c.path}] != i) continue;
    const Track& track = clip.tracks[c.track];
    const std::size_t n = track.times.size();
    Lane lane{.times = track.times.data(),
              .count = static_cast<std::uint32_t>(n),
              .node = c.node,
              .member = c.path == TrackPath::kScale ? &Transform::scale : &Transform::translation};
    if (grouped_vec3(track, c.path) || grouped_quat(track, c.path)) {
      const auto [it, added] = timeline_of.try_emplace(track.times, static_cast<std::uint32_t>(timelines_.size()));
      if (added) {
        const float span_s = n >= 2 ? track.times[n - 1] - track.times[0] : 0.0f;
        timelines_.push_back({span_s > 0.0f ? static_cast<float>(n - 1) / span_s : 0.0f});
      }
      lane.timeline = it->second;
    }
    if (grouped_vec3(track, c.path)) {
      lane.first = vec3_entries_.size();
      for (std::size_t e = 0; e <= n; ++e) {
        Vec3Entry& entry = vec3_entries_.emplace_back();
        entry_bounds(track, e, entry.lo, entry.hi);
        const std::ptrdiff_t held = held_key(track, e);
        const float* a = held >= 0 ? track.key_value(static_cast<std::size_t>(held)) : track.key_value(e - 1);
        entry.t0 = held >= 0 ? 0.0f : track.times[e - 1];
        entry.td = held >= 0 ? 1.0f : track.times[e] - track.times[e - 1];
        entry.live = held >= 0 ? 0 : -1;
        for (int k = 0; k < 3; ++k) {
          entry.a[k] = a[k];
          entry.diff[k] = held >= 0 ? -0.0f : a[k + 3] - a[k];
        }
      }
      add_lane(vec3_, vec3_used, lane);
    } else if (grouped_quat(track, c.path)) {
      lane.first = quat_entries_.size();
      for (std::size_t e = 0; e <= n; ++e) {
        QuatEntry& entry = quat_entries_.emplace_back();
        entry_bounds(track, e, entry.lo, entry.hi);
        const std::ptrdiff_t held = held_key(track, e);
        const float* a = held >= 0 ? track.key_value(static_cast<std::size_t>(held)) : track.key_value(e - 1);
        const float* b = a + 4;
        entry.t0 = held >= 0 ? 0.0f : track.times[e - 1];
        entry.td = held >= 0 ? 1.0f : track.times[e] - track.times[e - 1];
        entry.live = held >= 0 ? 0 : -1;
        for (int k = 0; k < 4; ++k) entry.a[k] = a[k];
        if (held >= 0) {
          entry.linear = -1;
          entry.angle = 0.0f;
          for (int k = 0; k < 4; ++k) entry.b_near[k] = -0.0f;
          continue;
        }
        // track.cpp's slerp_shortest_xyzw up to its weights. sign * w1 * b equals w1 * (sign * b)
        // exactly (negation is exact), so the sign goes on b here.
        float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
        const bool negative = d < 0.0f;
        if (negative) d = -d;
        entry.linear = d > kNlerpMinDot ? -1 : 0;
        entry.angle = lanes::acos_unit(d);
        for (int k = 0; k < 4; ++k) entry.b_near[k] = negative ? -b[k] : b[k];
      }
      add_lane(quat_, quat_used, lane);
    } else {
      other_.push_back({TrackCursor(track), c.node, c.path, track.width});
      if (c.path == TrackPath::kWeights) has_weights_ = true;
    }
  }
}

void ClipSampler::sample(float t, Pose& pose) {
  ++stamp_;
  const V4 tt = lanes::splat(t);
  for (Vec3Group& g : vec3_) {
    update(g, vec3_entries_, timelines_, stamp_, t, tt);
    const V4 u = lanes::keep(lanes::load(g.live), (tt - lanes::load(g.t0)) / lanes::load(g.td));
    alignas(16) float out[3][4];
    for (int c = 0; c < 3; ++c) lanes::store(out[c], lanes::load(g.a[c]) + u * lanes::load(g.diff[c]));
    for (int i = 0; i < 4; ++i) {
      const Lane& lane = g.lane[i];
      if (!lane.times) break;
      assert(static_cast<std::size_t>(lane.node) < pose.local.size());
      pose.local[lane.node].*lane.member = glm::vec3(out[0][i], out[1][i], out[2][i]);
    }
  }
  for (QuatGroup& g : quat_) {
    update(g, quat_entries_, timelines_, stamp_, t, tt);
    const V4 u = lanes::keep(lanes::load(g.live), (tt - lanes::load(g.t0)) / lanes::load(g.td));
    const V4 one_minus_u = 1.0f - u;
    const V4 angle = lanes::load(g.angle);
    const M4 linear = lanes::load(g.linear);
    const V4 w0 = lanes::select(linear, one_minus_u, lanes::sin_half_pi(one_minus_u * angle));
    const V4 w1 = lanes::select(linear, u, lanes::sin_half_pi(u * angle));
    V4 q[4];
    for (int c = 0; c < 4; ++c) q[c] = w0 * lanes::load(g.a[c]) + w1 * lanes::load(g.b_near[c]);
    normalize_lanes(q);
    alignas(16) float out[4][4];
    for (int c = 0; c < 4; ++c) lanes::store(out[c], q[c]);
    for (int i = 0; i < 4; ++i) {
      const Lane& lane = g.lane[i];
      if (!lane.times) break;
      assert(static_cast<std::size_t>(lane.node) < pose.local.size());
      pose.local[lane.node].rotation = glm::quat(out[3][i], out[0][i], out[1][i], out[2][i]);
    }
  }
  if (has_weights_ && pose.weights.size() < pose.local.size()) pose.weights.resize(pose.local.size());
  float v[4];
  for (Other& o : other_) {
    assert(static_cast<std::size_t>(o.node) < pose.local.size());
    Transform& local = pose.local[o.node];
    switch (o.path) {
      case TrackPath::kTranslation:
        o.cursor.sample(t, std::span<float>(v, 3));
        local.translation = glm::vec3(v[0], v[1], v[2]);
        break;
      case TrackPath::kRotation:
        o.cursor.sample(t, std::span<float>(v, 4));
        local.rotation = glm::quat(v[3], v[0], v[1], v[2]);
        break;
      case TrackPath::kScale:
        o.cursor.sample(t, std::span<float>(v, 3));
        local.scale = glm::vec3(v[0], v[1], v[2]);
        break;
      case TrackPath::kWeights:
        wide_.resize(static_cast<std::size_t>(o.width));
        o.cursor.sample(t, wide_);
        pose.weights[o.node] = wide_;
        break;
      default:
        break;
    }
  }
}

}  // namespace anim
