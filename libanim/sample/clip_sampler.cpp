// ClipSampler: sets of tracks on shared key times read as ready-made SIMD groups per key interval,
// other tracks through per-track cursors and groups of cached key pairs, computing apply_clip's
// formulas (libanim/track/track.cpp, libanim/math/quat.h, libanim/track/hermite.h) lane by lane with the same IEEE
// operations in the same order.
#include "libanim/sample/clip_sampler.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>
#include <type_traits>
#include <utility>

#include "libanim/math/lanes.h"
#include "libanim/math/quat.h"
#include "libanim/track/hermite.h"

// Rotations are stored into the pose as x, y, z, w, GLM's default order.
#if defined(GLM_FORCE_QUAT_DATA_WXYZ)
#error "ClipSampler writes glm::quat as x, y, z, w"
#endif

namespace anim {
namespace {

using lanes::M4;
using lanes::V4;

constexpr float kInf = std::numeric_limits<float>::infinity();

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

// Bounds of entry e of key times times[0 .. n) (see the header).
void entry_bounds(const float* times, std::size_t n, std::size_t e, float& lo, float& hi) {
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

// Bounds and u's terms of entry e: t0 0, td 1 and live 0 where the entry holds a key.
template <class Entry>
void time_entry(const float* times, std::size_t n, std::size_t e, bool held, Entry& entry) {
  entry_bounds(times, n, e, entry.lo, entry.hi);
  entry.t0 = held ? 0.0f : times[e - 1];
  entry.td = held ? 1.0f : times[e] - times[e - 1];
  entry.live = held ? 0 : -1;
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

// normalize_xyzw (libanim/math/quat.h) on four quaternions (components in q[0..3]): zero or NaN ones become the
// identity.
inline void normalize_lanes(V4 q[4]) {
  const V4 len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  const M4 ok = len2 > lanes::splat(0.0f);
  const V4 inv = 1.0f / lanes::sqrt_lanes(len2);
  for (int c = 0; c < 4; ++c) q[c] = lanes::select(ok, q[c] * inv, lanes::splat(c == 3 ? 1.0f : 0.0f));
}

// slerp_shortest_xyzw (libanim/math/quat.h) on four lanes, b already on a's hemisphere (sign * w1 *
// b equals w1 * (sign * b) exactly: negation is exact), with the arc and the lerp choice precomputed.
inline void slerp_lanes(V4 u, V4 arc, M4 linear, const float (*a)[4], const float (*b)[4], V4 q[4]) {
  V4 w0, w1;
  slerp_weights(u, arc, w0, w1);
  w0 = lanes::select(linear, 1.0f - u, w0);
  w1 = lanes::select(linear, u, w1);
  for (int c = 0; c < 4; ++c) q[c] = w0 * lanes::load(a[c]) + w1 * lanes::load(b[c]);
  normalize_lanes(q);
}

// Lane i's components (x, y, z, w) from four rows of lanes: a 4x4 transpose.
inline void transpose(V4 x, V4 y, V4 z, V4 w, V4 out[4]) {
  const V4 xy01 = __builtin_shufflevector(x, y, 0, 4, 1, 5);
  const V4 xy23 = __builtin_shufflevector(x, y, 2, 6, 3, 7);
  const V4 zw01 = __builtin_shufflevector(z, w, 0, 4, 1, 5);
  const V4 zw23 = __builtin_shufflevector(z, w, 2, 6, 3, 7);
  out[0] = __builtin_shufflevector(xy01, zw01, 0, 1, 4, 5);
  out[1] = __builtin_shufflevector(xy01, zw01, 2, 3, 6, 7);
  out[2] = __builtin_shufflevector(xy23, zw23, 0, 1, 4, 5);
  out[3] = __builtin_shufflevector(xy23, zw23, 2, 3, 6, 7);
}

// Writes each of a group's `lanes` translations or scales (x, y, z in v[0..2]) at its target (a
// byte offset into the pose's transforms): x and y as one 8-byte store, z as one 4-byte store. A
// full group is written without a loop, so its lanes stay in registers.
typedef float V2 __attribute__((vector_size(8)));
inline void store_xy(char* p, V2 xy) { std::memcpy(p, &xy, sizeof xy); }
inline void store_z(char* p, float z) { std::memcpy(p + 2 * sizeof(float), &z, sizeof z); }
inline void scatter_vec3(char* base, const std::size_t* target, int lanes, const V4 v[3]) {
  const V4 xy01 = __builtin_shufflevector(v[0], v[1], 0, 4, 1, 5);
  const V4 xy23 = __builtin_shufflevector(v[0], v[1], 2, 6, 3, 7);
  const V2 xy[4] = {__builtin_shufflevector(xy01, xy01, 0, 1), __builtin_shufflevector(xy01, xy01, 2, 3),
                    __builtin_shufflevector(xy23, xy23, 0, 1), __builtin_shufflevector(xy23, xy23, 2, 3)};
  if (lanes == 4) {
    char* const p[4] = {base + target[0], base + target[1], base + target[2], base + target[3]};
    store_xy(p[0], xy[0]);
    store_z(p[0], v[2][0]);
    store_xy(p[1], xy[1]);
    store_z(p[1], v[2][1]);
    store_xy(p[2], xy[2]);
    store_z(p[2], v[2][2]);
    store_xy(p[3], xy[3]);
    store_z(p[3], v[2][3]);
    return;
  }
  for (int i = 0; i < lanes; ++i) {
    store_xy(base + target[i], xy[i]);
    store_z(base + target[i], v[2][i]);
  }
}

// The same for rotations (x, y, z, w in q[0..3]): a 4x4 transpose, then one 16-byte store each.
inline void scatter_quat(char* base, const std::size_t* target, int lanes, const V4 q[4]) {
  V4 out[4];
  transpose(q[0], q[1], q[2], q[3], out);
  if (lanes == 4) {
    char* const p[4] = {base + target[0], base + target[1], base + target[2], base + target[3]};
    std::memcpy(p[0], &out[0], sizeof out[0]);
    std::memcpy(p[1], &out[1], sizeof out[1]);
    std::memcpy(p[2], &out[2], sizeof out[2]);
    std::memcpy(p[3], &out[3], sizeof out[3]);
    return;
  }
  for (int i = 0; i < lanes; ++i) std::memcpy(base + target[i], &out[i], sizeof out[i]);
}

bool grouped_vec3(const Track& track, TrackPath path) {
  return (path == TrackPath::kTranslation || path == TrackPath::kScale) && track.kind == ValueKind::kVector &&
         track.width == 3 && track.interpolation != Interpolation::kCubicSpline;
}

bool grouped_quat(const Track& track, TrackPath path) {
  return path == TrackPath::kRotation && track.kind == ValueKind::kQuaternion && track.width == 4 &&
         track.interpolation != Interpolation::kCubicSpline;
}

// What a set holds: which tracks can share a set and how its rows are laid out.
enum class SetKind { kVec3, kQuat, kCubicVec3, kCubicQuat, kNone };

SetKind set_kind(const Track& track, TrackPath path) {
  if (grouped_vec3(track, path)) return SetKind::kVec3;
  if (grouped_quat(track, path)) return SetKind::kQuat;
  if (track.interpolation != Interpolation::kCubicSpline) return SetKind::kNone;
  if ((path == TrackPath::kTranslation || path == TrackPath::kScale) && track.kind == ValueKind::kVector &&
      track.width == 3)
    return SetKind::kCubicVec3;
  if (path == TrackPath::kRotation && track.kind == ValueKind::kQuaternion && track.width == 4)
    return SetKind::kCubicQuat;
  return SetKind::kNone;
}

// The byte offset of node `node`'s translation, rotation or scale in an array of transforms.
std::size_t target_of(int node, TrackPath path) {
  const Transform probe;
  const char* field = path == TrackPath::kTranslation ? reinterpret_cast<const char*>(&probe.translation)
                      : path == TrackPath::kRotation  ? reinterpret_cast<const char*>(&probe.rotation)
                                                      : reinterpret_cast<const char*>(&probe.scale);
  return static_cast<std::size_t>(node) * sizeof(Transform) +
         static_cast<std::size_t>(field - reinterpret_cast<const char*>(&probe));
}

// Rows of one set's group for one entry: a lane per track (nullptr for padding), `fill` writes the
// lane's floats for entry e (one per row).
template <class RowsT, class Fill>
void add_rows(std::vector<RowsT>& rows, const Track* const lane[4], std::size_t e, const float* padding, Fill fill) {
  constexpr int kRows = static_cast<int>(std::extent_v<decltype(RowsT::row)>);
  RowsT& r = rows.emplace_back();
  for (int i = 0; i < 4; ++i) {
    float v[kRows];
    if (lane[i])
      fill(*lane[i], e, v);
    else
      std::memcpy(v, padding, sizeof v);
    for (int k = 0; k < kRows; ++k) r.row[k][i] = v[k];
  }
}

// A LINEAR or STEP vector's entry: a, then b - a (-0 where it holds a key).
void vec3_entry(const Track& track, std::size_t e, float* v) {
  const std::ptrdiff_t held = held_key(track, e);
  const float* a = held >= 0 ? track.key_value(static_cast<std::size_t>(held)) : track.key_value(e - 1);
  for (int k = 0; k < 3; ++k) {
    v[k] = a[k];
    v[3 + k] = held >= 0 ? -0.0f : a[k + 3] - a[k];
  }
}

// A LINEAR or STEP rotation's entry: a, b on a's hemisphere (-0 where it holds a key), the angle,
// the lerp choice as mask bits: slerp_shortest_xyzw up to its weights.
void quat_entry(const Track& track, std::size_t e, float* v) {
  const std::ptrdiff_t held = held_key(track, e);
  const float* a = held >= 0 ? track.key_value(static_cast<std::size_t>(held)) : track.key_value(e - 1);
  for (int k = 0; k < 4; ++k) v[k] = a[k];
  if (held >= 0) {
    for (int k = 0; k < 4; ++k) v[4 + k] = -0.0f;
    v[8] = 0.0f;
    v[9] = std::bit_cast<float>(-1);
    return;
  }
  const float* b = a + 4;
  float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const bool negative = d < 0.0f;
  if (negative) d = -d;
  for (int k = 0; k < 4; ++k) v[4 + k] = negative ? -b[k] : b[k];
  v[8] = slerp_arc(d);
  v[9] = std::bit_cast<float>(slerp_is_lerp(d) ? -1 : 0);
}

// A CUBICSPLINE entry of width W: value, out-tangent, next value, next in-tangent (sample_cubic's
// v0, b0, v1, a1); where it holds a key, that key's value and -0.
template <int W>
void cubic_entry(const Track& track, std::size_t e, float* v) {
  const std::size_t n = track.times.size();
  const bool held = e == 0 || e == n;
  const float* key0 = track.values.data() + (held ? (e == 0 ? 0 : n - 1) : e - 1) * 3 * W;
  for (int k = 0; k < W; ++k) {
    v[k] = key0[W + k];
    v[W + k] = held ? -0.0f : key0[2 * W + k];
    v[2 * W + k] = held ? -0.0f : key0[4 * W + k];
    v[3 * W + k] = held ? -0.0f : key0[3 * W + k];
  }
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

// The constructor's steps: pick the channels sampled, lay out the sets of tracks on shared key
// times, then give the other tracks lanes of their own (or a cursor).
struct ClipSampler::Builder {
  // A channel sampled, and which of them can share a set: same kind, same key times, STEP apart
  // from LINEAR.
  struct Pick {
    const Channel* channel;
    const Track* track;
    SetKind kind;
    std::uint32_t timeline;
  };
  using SetKey = std::tuple<SetKind, std::uint32_t, bool>;

  explicit Builder(ClipSampler& sampler) : s(sampler) {}

  ClipSampler& s;
  // Tracks with equal key times (glTF samplers often share one input accessor) share one search.
  // Equal compares -0 and +0 alike, as does every bound an entry index depends on.
  std::map<std::vector<float>, std::uint32_t> timeline_of;
  std::vector<Pick> picks;
  std::map<SetKey, std::vector<std::size_t>> candidates;
  std::vector<bool> in_set;

  std::uint32_t timeline_for(const Track& track) {
    const auto [it, added] = timeline_of.try_emplace(track.times, static_cast<std::uint32_t>(s.timelines_.size()));
    if (added) {
      const std::size_t n = track.times.size();
      const float span_s = n >= 2 ? track.times[n - 1] - track.times[0] : 0.0f;
      Timeline& timeline = s.timelines_.emplace_back();
      timeline.times = track.times.data();
      timeline.count = static_cast<std::uint32_t>(n);
      timeline.keys_per_s = span_s > 0.0f ? static_cast<float>(n - 1) / span_s : 0.0f;
      timeline.first = std::numeric_limits<std::size_t>::max();  // no entries until a set needs them
    }
    return it->second;
  }

  // The channels sampled, in order: apply_clip lets the last channel on a node's path win, so only
  // that one is kept.
  void pick_channels(const Clip& clip) {
    std::map<std::pair<int, TrackPath>, std::size_t> last;
    for (std::size_t i = 0; i < clip.channels.size(); ++i) {
      const Channel& c = clip.channels[i];
      if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
      last[{c.node, c.path}] = i;
    }
    for (std::size_t i = 0; i < clip.channels.size(); ++i) {
      const Channel& c = clip.channels[i];
      if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
      if (last[{c.node, c.path}] != i) continue;
      const Track& track = clip.tracks[c.track];
      const SetKind kind = set_kind(track, c.path);
      const std::uint32_t timeline = kind == SetKind::kNone ? 0 : timeline_for(track);
      if (kind != SetKind::kNone)
        candidates[{kind, timeline, track.interpolation == Interpolation::kStep}].push_back(picks.size());
      picks.push_back({&c, &track, kind, timeline});
    }
    in_set.assign(picks.size(), false);
  }

  // Sets of two or more tracks; a last group of one track would be three quarters padding, so a
  // remainder of one goes with the tracks on times of their own.
  void add_sets() {
    for (const auto& [key, members] : candidates) {
      const std::size_t shared = members.size() - (members.size() % 4 == 1 ? 1 : 0);
      if (shared < 2) continue;
      add_set(key, members, shared);
      for (std::size_t m = 0; m < shared; ++m) in_set[members[m]] = true;
    }
  }

  // The first `shared` members as one set: its key times' entries (once per timeline), its targets
  // and its rows.
  void add_set(const SetKey& key, const std::vector<std::size_t>& members, std::size_t shared) {
    const auto [kind, timeline_index, step] = key;
    Timeline& timeline = s.timelines_[timeline_index];
    const std::size_t n = timeline.count;
    if (timeline.first == std::numeric_limits<std::size_t>::max()) {
      timeline.first = s.time_entries_.size();
      for (std::size_t e = 0; e <= n; ++e)
        time_entry(timeline.times, n, e, e == 0 || e == n, s.time_entries_.emplace_back());
      s.set_timelines_.push_back(timeline_index);
    }
    Set set;
    set.timeline = timeline_index;
    set.groups = static_cast<std::uint32_t>((shared + 3) / 4);
    set.last_lanes = static_cast<int>(shared - 4 * (set.groups - 1));
    set.step = step;
    set.first_target = s.targets_.size();
    for (std::size_t m = 0; m < 4 * std::size_t{set.groups}; ++m) {
      const Channel* c = m < shared ? picks[members[m]].channel : nullptr;
      s.targets_.push_back(c ? target_of(c->node, c->path) : 0);
      if (c) s.nodes_needed_ = std::max(s.nodes_needed_, static_cast<std::size_t>(c->node) + 1);
    }
    add_rows_of(kind, set, members, shared, n);
  }

  // The set's rows, entry-major: all groups of entry 0, then of entry 1, ...; padding lanes hold 0
  // (or the identity rotation), -0 in the rows after the first value.
  void add_rows_of(SetKind kind, Set& set, const std::vector<std::size_t>& members, std::size_t shared, std::size_t n) {
    const auto fill_rows = [&](auto& rows, const float* padding, auto fill) {
      set.first_rows = rows.size();
      for (std::size_t e = 0; e <= n; ++e)
        for (std::size_t g = 0; g < set.groups; ++g) {
          const Track* lane[4];
          for (std::size_t i = 0; i < 4; ++i) lane[i] = 4 * g + i < shared ? picks[members[4 * g + i]].track : nullptr;
          add_rows(rows, lane, e, padding, fill);
        }
    };
    static constexpr float kVec3Padding[6] = {0, 0, 0, -0.0f, -0.0f, -0.0f};
    static const float kQuatPadding[10] = {0, 0, 0, 1, -0.0f, -0.0f, -0.0f, -0.0f, 0, std::bit_cast<float>(-1)};
    static constexpr float kCubicVec3Padding[12] = {0,     0,     0,     -0.0f, -0.0f, -0.0f,
                                                    -0.0f, -0.0f, -0.0f, -0.0f, -0.0f, -0.0f};
    static constexpr float kCubicQuatPadding[16] = {0,     0,     0,     1,     -0.0f, -0.0f, -0.0f, -0.0f,
                                                    -0.0f, -0.0f, -0.0f, -0.0f, -0.0f, -0.0f, -0.0f, -0.0f};
    switch (kind) {
      case SetKind::kVec3:
        fill_rows(s.vec3_rows_, kVec3Padding, vec3_entry);
        s.vec3_sets_.push_back(set);
        break;
      case SetKind::kQuat:
        fill_rows(s.quat_rows_, kQuatPadding, quat_entry);
        s.quat_sets_.push_back(set);
        break;
      case SetKind::kCubicVec3:
        fill_rows(s.cubic_vec3_rows_, kCubicVec3Padding, cubic_entry<3>);
        s.cubic_vec3_sets_.push_back(set);
        break;
      case SetKind::kCubicQuat:
        fill_rows(s.cubic_quat_rows_, kCubicQuatPadding, cubic_entry<4>);
        s.cubic_quat_sets_.push_back(set);
        break;
      case SetKind::kNone:
        break;
    }
  }

  // The rest: LINEAR and STEP tracks in groups of four with a cursor each, anything else on its own.
  void add_own_tracks() {
    int vec3_used = 4, quat_used = 4;
    for (std::size_t p = 0; p < picks.size(); ++p)
      if (!in_set[p]) add_own_track(picks[p], vec3_used, quat_used);
  }

  // Opens a group (of padding lanes) when the last one is full; a lo above every time makes the
  // first sample load the new lane.
  template <class Groups>
  static void add_lane(Groups& groups, int& used, const Lane& lane) {
    if (used == 4) {
      groups.emplace_back();
      used = 0;
    }
    groups.back().lane[used] = lane;
    groups.back().lo[used++] = kInf;
  }

  void add_own_track(const Pick& pick, int& vec3_used, int& quat_used) {
    const Channel& c = *pick.channel;
    const Track& track = *pick.track;
    const std::size_t n = track.times.size();
    Lane lane{.times = track.times.data(),
              .count = static_cast<std::uint32_t>(n),
              .timeline = pick.timeline,
              .node = c.node,
              .member = c.path == TrackPath::kScale ? &Transform::scale : &Transform::translation};
    // Entries of the track alone: its own bounds, u's terms and values (through a set's row layout).
    const auto add_entries = [&](auto& entries, auto fill, auto unpack) {
      lane.first = entries.size();
      for (std::size_t e = 0; e <= n; ++e) {
        auto& entry = entries.emplace_back();
        time_entry(track.times.data(), n, e, held_key(track, e) >= 0, entry);
        float v[10];
        fill(track, e, v);
        unpack(v, entry);
      }
    };
    if (pick.kind == SetKind::kVec3) {
      add_entries(s.vec3_entries_, vec3_entry, [](const float* v, Vec3Entry& entry) {
        std::memcpy(entry.a, v, sizeof entry.a);
        std::memcpy(entry.diff, v + 3, sizeof entry.diff);
      });
      add_lane(s.vec3_, vec3_used, lane);
    } else if (pick.kind == SetKind::kQuat) {
      add_entries(s.quat_entries_, quat_entry, [](const float* v, QuatEntry& entry) {
        std::memcpy(entry.a, v, sizeof entry.a);
        std::memcpy(entry.b_near, v + 4, sizeof entry.b_near);
        entry.angle = v[8];
        entry.linear = std::bit_cast<int>(v[9]);
      });
      add_lane(s.quat_, quat_used, lane);
    } else {
      s.other_.push_back({TrackCursor(track), c.node, c.path, track.width});
      if (c.path == TrackPath::kWeights) s.has_weights_ = true;
    }
  }
};

ClipSampler::ClipSampler(const Clip& clip) {
  Builder build(*this);
  build.pick_channels(clip);
  build.add_sets();
  build.add_own_tracks();
}

void ClipSampler::sample(float t, Pose& pose) {
  ++stamp_;
  locate_sets(t);
  assert(nodes_needed_ <= pose.local.size());
  char* const base = reinterpret_cast<char*>(pose.local.data());
  sample_linear_sets(base);
  sample_cubic_sets(base);
  sample_own_times(t, pose);
  sample_others(t, pose);
}

// Each set's key times: the interval of t (the same entry or the next, else a search) and its u.
void ClipSampler::locate_sets(float t) {
  for (const std::uint32_t index : set_timelines_) {
    Timeline& timeline = timelines_[index];
    const TimeEntry* entries = time_entries_.data() + timeline.first;
    std::uint32_t e = timeline.entry;
    if (!(entries[e].lo <= t && t < entries[e].hi)) {
      ++e;
      if (!(e <= timeline.count && entries[e].lo <= t && t < entries[e].hi))
        e = static_cast<std::uint32_t>(locate(timeline.times, timeline.count, timeline.keys_per_s, t));
    }
    const TimeEntry& entry = entries[e];
    timeline.entry = e;
    timeline.stamp = stamp_;
    timeline.u = entry.live ? (t - entry.t0) / entry.td : 0.0f;
    timeline.td = entry.td;
  }
}

// The lanes of group g of a set at its entry, and the tracks of that group.
template <class RowsT, class Body>
inline void ClipSampler::for_each_group(const Set& set, const std::vector<RowsT>& rows, Body body) const {
  const Timeline& timeline = timelines_[set.timeline];
  const RowsT* r = rows.data() + set.first_rows + std::size_t{timeline.entry} * set.groups;
  const std::size_t* target = targets_.data() + set.first_target;
  for (std::uint32_t g = 0; g + 1 < set.groups; ++g, ++r, target += 4) body(r->row, target, 4);
  body(r->row, target, set.last_lanes);
}

// The LINEAR and STEP sets: a + u * (b - a) for vectors, slerp for rotations.
void ClipSampler::sample_linear_sets(char* base) {
  for (const Set& set : vec3_sets_) {
    const V4 u = lanes::splat(set.step ? 0.0f : timelines_[set.timeline].u);
    for_each_group(set, vec3_rows_, [&](const float(*row)[4], const std::size_t* target, int n) {
      V4 v[3];
      for (int c = 0; c < 3; ++c) v[c] = lanes::load(row[c]) + u * lanes::load(row[3 + c]);
      scatter_vec3(base, target, n, v);
    });
  }
  for (const Set& set : quat_sets_) {
    const V4 u = lanes::splat(set.step ? 0.0f : timelines_[set.timeline].u);
    for_each_group(set, quat_rows_, [&](const float(*row)[4], const std::size_t* target, int n) {
      M4 linear;
      std::memcpy(&linear, row[9], sizeof linear);
      V4 q[4];
      slerp_lanes(u, lanes::load(row[8]), linear, row, row + 4, q);
      scatter_quat(base, target, n, q);
    });
  }
}

// The CUBICSPLINE sets: the Hermite weights (libanim/track/hermite.h), the same for every track on
// a set's key times, times each group's rows.
void ClipSampler::sample_cubic_sets(char* base) {
  const auto hermite = [&](const Set& set, V4 h[4]) {
    const HermiteWeights<float> w = hermite_weights(timelines_[set.timeline].u, timelines_[set.timeline].td);
    h[0] = lanes::splat(w.v0);
    h[1] = lanes::splat(w.b0);
    h[2] = lanes::splat(w.v1);
    h[3] = lanes::splat(w.a1);
  };
  for (const Set& set : cubic_vec3_sets_) {
    V4 h[4];
    hermite(set, h);
    for_each_group(set, cubic_vec3_rows_, [&](const float(*row)[4], const std::size_t* target, int n) {
      V4 v[3];
      for (int c = 0; c < 3; ++c)
        v[c] = h[0] * lanes::load(row[c]) + h[1] * lanes::load(row[3 + c]) + h[2] * lanes::load(row[6 + c]) +
               h[3] * lanes::load(row[9 + c]);
      scatter_vec3(base, target, n, v);
    });
  }
  for (const Set& set : cubic_quat_sets_) {
    V4 h[4];
    hermite(set, h);
    for_each_group(set, cubic_quat_rows_, [&](const float(*row)[4], const std::size_t* target, int n) {
      V4 q[4];
      for (int c = 0; c < 4; ++c)
        q[c] = h[0] * lanes::load(row[c]) + h[1] * lanes::load(row[4 + c]) + h[2] * lanes::load(row[8 + c]) +
               h[3] * lanes::load(row[12 + c]);
      normalize_lanes(q);
      scatter_quat(base, target, n, q);
    });
  }
}

// Tracks on times of their own, in groups of four cached entries.
void ClipSampler::sample_own_times(float t, Pose& pose) {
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
    V4 q[4];
    slerp_lanes(u, lanes::load(g.angle), lanes::load(g.linear), g.a, g.b_near, q);
    alignas(16) float out[4][4];
    for (int c = 0; c < 4; ++c) lanes::store(out[c], q[c]);
    for (int i = 0; i < 4; ++i) {
      const Lane& lane = g.lane[i];
      if (!lane.times) break;
      assert(static_cast<std::size_t>(lane.node) < pose.local.size());
      pose.local[lane.node].rotation = glm::quat(out[3][i], out[0][i], out[1][i], out[2][i]);
    }
  }
}

// Anything else: apply_clip's own per-channel step through a cursor.
void ClipSampler::sample_others(float t, Pose& pose) {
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
