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

// Where time t falls in a track: a key interval to interpolate, or one key to hold. The lane stays
// current while lo <= t < hi; the bounds encode sample_track's tests exactly ("t > times[0]" is
// "t >= the next float after times[0]"), and NaN, which no bound admits, is located again each time.
struct Place {
  bool interpolates;
  std::uint32_t key;
  float lo, hi;
};

// The next float above a finite x (std::nextafter(x, inf), without the library call: this runs per key).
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

Place locate(const Track& track, std::size_t previous, float t) {
  const std::size_t n = track.times.size();
  assert(n > 0);
  const float* times = track.times.data();
  const float after_first = next_up(times[0]);
  if (!(t > times[0])) return {false, 0, -kInf, n == 1 ? kInf : after_first};
  if (t >= times[n - 1]) return {false, static_cast<std::uint32_t>(n - 1), n == 1 ? -kInf : times[n - 1], kInf};
  // times[0] < t < times[n - 1]: n >= 2 and the interval is in [0, n - 2]; try the next one first.
  std::size_t k = previous <= n - 2 ? previous : 0;
  if (times[k] <= t) {
    if (t >= times[k + 1]) k = t < times[k + 2] ? k + 1 : find_segment(times, k + 2, n - 1 - (k + 2), t);
  } else {
    k = find_segment(times, 0, k, t);
  }
  return {track.interpolation != Interpolation::kStep, static_cast<std::uint32_t>(k), k == 0 ? after_first : times[k],
          times[k + 1]};
}

// The lanes of a vector fully current at t.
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
  for (std::size_t i = 0; i < clip.channels.size(); ++i) {
    const Channel& c = clip.channels[i];
    if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
    if (last[{c.node, c.path}] != i) continue;
    const Track& track = clip.tracks[c.track];
    const Lane lane{&track, c.node, c.path == TrackPath::kScale ? &Transform::scale : &Transform::translation, 0};
    if (grouped_vec3(track, c.path)) {
      add_lane(vec3_, vec3_used, lane);
    } else if (grouped_quat(track, c.path)) {
      add_lane(quat_, quat_used, lane);
    } else {
      other_.push_back({TrackCursor(track), c.node, c.path, track.width});
      if (c.path == TrackPath::kWeights) has_weights_ = true;
    }
  }
  for (QuatGroup& g : quat_) refresh(g);
}

// Moves lane i of a group to time t's interval: its bounds, its u = (t - t0) / td (t0 0 and td 1
// where it holds a key, u then masked to 0) and, returned, its first key value.
template <class Group>
const float* ClipSampler::place(Group& g, int i, float t, bool& interpolates) {
  Lane& lane = g.lane[i];
  const Track& track = *lane.track;
  const Place p = locate(track, lane.key, t);
  lane.key = p.key;
  interpolates = p.interpolates;
  g.lo[i] = p.lo;
  g.hi[i] = p.hi;
  g.t0[i] = p.interpolates ? track.times[p.key] : 0.0f;
  g.td[i] = p.interpolates ? track.times[p.key + 1] - g.t0[i] : 1.0f;
  g.live[i] = p.interpolates ? -1 : 0;
  return track.key_value(p.key);
}

void ClipSampler::load_vec3(Vec3Group& g, int i, float t) {
  bool interpolates;
  const float* a = place(g, i, t, interpolates);
  for (int c = 0; c < 3; ++c) {
    g.a[c][i] = a[c];
    g.diff[c][i] = interpolates ? a[c + 3] - a[c] : -0.0f;
  }
}

void ClipSampler::load_quat(QuatGroup& g, int i, float t) {
  bool interpolates;
  const float* a = place(g, i, t, interpolates);
  const float* b = interpolates ? a + 4 : a;
  for (int c = 0; c < 4; ++c) {
    g.a[c][i] = a[c];
    g.b[c][i] = b[c];
  }
}

// track.cpp's slerp_shortest_xyzw up to the weights, for all four lanes.
void ClipSampler::refresh(QuatGroup& g) {
  V4 a[4], b[4];
  for (int c = 0; c < 4; ++c) {
    a[c] = lanes::load(g.a[c]);
    b[c] = lanes::load(g.b[c]);
  }
  const M4 live = lanes::load(g.live);
  V4 d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const M4 negative = d < lanes::splat(0.0f);
  d = lanes::select(negative, -d, d);
  lanes::store(g.linear, (d > lanes::splat(kNlerpMinDot)) | ~live);
  lanes::store(g.angle, lanes::acos_unit(d));
  // sign * w1 * b equals w1 * (sign * b) exactly (negation is exact), so the sign goes on b here. A
  // lane holding a key gets -0: its w1 is +0 and a + (+0 * -0) is a, to the bit.
  for (int c = 0; c < 4; ++c)
    lanes::store(g.b_near[c], lanes::select(live, lanes::select(negative, -b[c], b[c]), lanes::splat(-0.0f)));
}

void ClipSampler::sample(float t, Pose& pose) {
  const V4 tt = lanes::splat(t);
  for (Vec3Group& g : vec3_) {
    const int current = current_bits(g.lo, g.hi, tt);
    if (current != 0xF)
      for (int i = 0; i < 4; ++i)
        if (!(current & (1 << i)) && g.lane[i].track) load_vec3(g, i, t);
    const V4 u = lanes::keep(lanes::load(g.live), (tt - lanes::load(g.t0)) / lanes::load(g.td));
    alignas(16) float out[3][4];
    for (int c = 0; c < 3; ++c) lanes::store(out[c], lanes::load(g.a[c]) + u * lanes::load(g.diff[c]));
    for (int i = 0; i < 4; ++i) {
      const Lane& lane = g.lane[i];
      if (!lane.track) break;
      assert(static_cast<std::size_t>(lane.node) < pose.local.size());
      pose.local[lane.node].*lane.member = glm::vec3(out[0][i], out[1][i], out[2][i]);
    }
  }
  for (QuatGroup& g : quat_) {
    const int current = current_bits(g.lo, g.hi, tt);
    if (current != 0xF) {
      for (int i = 0; i < 4; ++i)
        if (!(current & (1 << i)) && g.lane[i].track) load_quat(g, i, t);
      refresh(g);
    }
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
      if (!lane.track) break;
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
