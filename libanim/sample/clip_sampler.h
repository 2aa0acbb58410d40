// Playing a clip: apply_clip's result at a run of times, for players that sample every frame.
// Tracks are interpolated four at a time on SIMD lanes from structures of arrays (ozz-animation's
// "sampling context"). Tracks that share their key times (glTF samplers often share one input
// accessor) are laid out, per key interval, as ready-made groups of four: a frame finds its interval
// once per set of key times and then reads each group's keys straight from that table, so moving on
// to the next key costs nothing per track. Tracks whose key times no other track of their kind has
// keep a cursor each in groups of four, their key pair copied into the group when the time leaves
// their interval.
// Invariants: results equal apply_clip(clip, t, pose) bit for bit for every t (tests/sample); the
// clip outlives the sampler and its tracks are not modified while the sampler is in use (it keeps
// pointers into them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "libanim/sample/pose.h"
#include "libanim/track/track.h"

namespace anim {

class ClipSampler {
  static constexpr float kInf = std::numeric_limits<float>::infinity();

 public:
  // Preconditions: as apply_clip's (valid tracks, channel nodes index the poses sampled into).
  explicit ClipSampler(const Clip& clip);

  // Same as apply_clip(clip, t, pose). Any order of times; increasing or nearby ones cost least.
  void sample(float t, Pose& pose);

 private:
  // What a track holds over one stretch of time, precomputed per key interval (entry e for
  // [times[e - 1], times[e]]), plus entry 0 before the first key and entry n after the last. The
  // entry stays current while lo <= t < hi: the bounds encode sample_track's tests exactly ("t >
  // times[0]" is "t >= the next float after times[0]"), and NaN, which no bound admits, is located
  // again on every call. u = (t - t0) / td, masked to +0 where the entry holds a key (live 0, t0 0,
  // td 1).
  struct TimeEntry {
    float lo, hi, t0, td;
    int live;  // -1 where it interpolates; 0 where it holds a key
  };
  // One set of equal key times, and the entry found for it in the call numbered `stamp`.
  struct Timeline {
    const float* times = nullptr;
    std::uint32_t count = 0;  // keys (entries: count + 1)
    float keys_per_s = 0.0f;  // (keys - 1) over the time from the first key to the last
    std::uint32_t entry = 0;
    std::uint64_t stamp = 0;
    std::size_t first = 0;  // its entry 0 in time_entries_ (sets' timelines only)
    float u = 0.0f;         // that entry's u and td at the call's time (sets' timelines only)
    float td = 1.0f;
  };
  // Rows of four lanes (one track per lane), one ready-made group of one key interval.
  template <int kRows>
  struct Rows {
    alignas(16) float row[kRows][4];
  };
  // The LINEAR or STEP translations and scales (Vec3Rows: a[3], b - a[3]), rotations (QuatRows:
  // a[4], b on a's hemisphere[4], the angle between them, -1 where slerp becomes lerp), and
  // CUBICSPLINE translations and scales (value, out-tangent, next value, next in-tangent: 3 rows
  // each) or rotations (4 rows each) that share one set of key times, four tracks per group. Where
  // an entry holds a key, the rows after the first value are -0 (a + u * -0 is a for u >= +0).
  using Vec3Rows = Rows<6>;
  using QuatRows = Rows<10>;
  using CubicVec3Rows = Rows<12>;
  using CubicQuatRows = Rows<16>;
  // Group g's rows for entry e are rows[first_rows + e * groups + g]: the groups of one interval lie
  // side by side, so a frame reads one run of memory.
  struct Set {
    std::uint32_t timeline = 0;
    std::uint32_t groups = 0;
    int last_lanes = 4;  // tracks in the last group (the rest of it is padding)
    bool step = false;   // STEP: u is +0 at every time
    std::size_t first_rows = 0;
    std::size_t first_target = 0;  // in targets_, four per group
  };

  // Tracks on key times of their own: what one holds over an entry, as in TimeEntry plus its values.
  struct Vec3Entry {
    float lo, hi, t0, td;
    int live;
    float a[3];     // the first value
    float diff[3];  // b - a, as track.cpp computes it; -0 where it holds a key (a + +0 * -0 is a)
  };
  struct QuatEntry {
    float lo, hi, t0, td;
    int live;
    int linear;       // -1 where slerp becomes lerp (keys within kNlerpMinDot of quat.h, or a held key)
    float angle;      // between a and b_near
    float a[4];       // x, y, z, w as stored
    float b_near[4];  // b on a's hemisphere; -0 where the entry holds a key
  };
  // One track in a group: its entries and which one the group holds.
  struct Lane {
    const float* times = nullptr;  // the track's key times; null for the padding lanes of a last group
    std::uint32_t count = 0;       // keys (entries: count + 1)
    std::uint32_t entry = 0;
    std::size_t first = 0;       // index of its entry 0 in the sampler's table
    std::uint32_t timeline = 0;  // its key times' index in timelines_
    int node = -1;
    glm::vec3 Transform::*member = &Transform::translation;  // T or S (vector groups)
  };
  // Four T or S tracks (or four rotations), one float per lane in each array: entries of four lanes
  // as structures of arrays, loaded as lanes::V4. The initial values are those of a padding lane:
  // always current, holding 0 (or the identity rotation).
  struct Vec3Group {
    alignas(16) float lo[4] = {-kInf, -kInf, -kInf, -kInf};
    alignas(16) float hi[4] = {kInf, kInf, kInf, kInf};
    alignas(16) float t0[4] = {};
    alignas(16) float td[4] = {1, 1, 1, 1};
    alignas(16) int live[4] = {};
    alignas(16) float a[3][4] = {};
    alignas(16) float diff[3][4] = {
        {-0.0f, -0.0f, -0.0f, -0.0f}, {-0.0f, -0.0f, -0.0f, -0.0f}, {-0.0f, -0.0f, -0.0f, -0.0f}};
    Lane lane[4];
  };
  struct QuatGroup {
    alignas(16) float lo[4] = {-kInf, -kInf, -kInf, -kInf};
    alignas(16) float hi[4] = {kInf, kInf, kInf, kInf};
    alignas(16) float t0[4] = {};
    alignas(16) float td[4] = {1, 1, 1, 1};
    alignas(16) int live[4] = {};
    alignas(16) int linear[4] = {-1, -1, -1, -1};
    alignas(16) float angle[4] = {};
    alignas(16) float a[4][4] = {{}, {}, {}, {1, 1, 1, 1}};
    alignas(16) float b_near[4][4] = {{-0.0f, -0.0f, -0.0f, -0.0f},
                                      {-0.0f, -0.0f, -0.0f, -0.0f},
                                      {-0.0f, -0.0f, -0.0f, -0.0f},
                                      {-0.0f, -0.0f, -0.0f, -0.0f}};
    Lane lane[4];
  };
  // Anything else (CUBICSPLINE on times of its own, weights, unusual widths): apply_clip's own
  // per-channel step.
  struct Other {
    TrackCursor cursor;
    int node;
    TrackPath path;
    int width;
  };

  struct Builder;  // the constructor's steps (clip_sampler.cpp)

  // sample's steps.
  void locate_sets(float t);
  template <class RowsT, class Body>
  void for_each_group(const Set& set, const std::vector<RowsT>& rows, Body body) const;
  void sample_linear_sets(char* base);
  void sample_cubic_sets(char* base);
  void sample_own_times(float t, Pose& pose);
  void sample_others(float t, Pose& pose);

  std::vector<Timeline> timelines_;
  std::uint64_t stamp_ = 0;
  // Sets.
  std::vector<std::uint32_t> set_timelines_;  // the timelines sets use, found at every call
  std::vector<TimeEntry> time_entries_;
  std::vector<Set> vec3_sets_, quat_sets_, cubic_vec3_sets_, cubic_quat_sets_;
  std::vector<Vec3Rows> vec3_rows_;
  std::vector<QuatRows> quat_rows_;
  std::vector<CubicVec3Rows> cubic_vec3_rows_;
  std::vector<CubicQuatRows> cubic_quat_rows_;
  std::vector<std::size_t> targets_;  // per lane: the byte offset of its value in pose.local's data
  std::size_t nodes_needed_ = 0;      // 1 + the largest node a set writes
  // Tracks on key times of their own.
  std::vector<Vec3Entry> vec3_entries_;
  std::vector<QuatEntry> quat_entries_;
  std::vector<Vec3Group> vec3_;
  std::vector<QuatGroup> quat_;
  std::vector<Other> other_;
  bool has_weights_ = false;
  std::vector<float> wide_;
};

}  // namespace anim
