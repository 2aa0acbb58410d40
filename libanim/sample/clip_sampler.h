// Playing a clip: apply_clip's result at a run of times, for players that sample every frame.
// Each track keeps a cursor (its current key interval), and the key pair of every LINEAR or STEP
// translation, rotation and scale track is cached in groups of four tracks laid out as structures of
// arrays (ozz-animation's "sampling context"), so that a frame costs one vectorised lerp or slerp per
// four tracks and a track's keys are read again only when the time leaves its interval.
// Invariants: results equal apply_clip(clip, t, pose) bit for bit for every t (tests/sample); the
// clip outlives the sampler and its tracks are not modified while the sampler is in use (it keeps
// pointers into them).
#pragma once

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
  // What a lane holds over one stretch of time, precomputed per key interval at construction (plus
  // one entry before the first key and one after the last), so that moving on costs one copy. The
  // lane stays current while lo <= t < hi: the bounds encode sample_track's tests exactly ("t >
  // times[0]" is "t >= the next float after times[0]"), and NaN, which no bound admits, is located
  // again on every call.
  struct Vec3Entry {
    float lo, hi, t0, td;  // u = (t - t0) / td; t0 0 and td 1 where the entry holds one key
    int live;              // -1 where it interpolates; 0 where it holds a key (u is then masked to +0)
    float a[3];            // the first value
    float diff[3];         // b - a, as track.cpp computes it; -0 where it holds a key (a + +0 * -0 is a)
  };
  struct QuatEntry {
    float lo, hi, t0, td;
    int live;
    int linear;       // -1 where slerp becomes lerp (keys within kNlerpMinDot, or a held key)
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
  // Anything else (CUBICSPLINE, weights, unusual widths): apply_clip's own per-channel step.
  struct Other {
    TrackCursor cursor;
    int node;
    TrackPath path;
    int width;
  };

  // The entry found for one set of key times in the call numbered `stamp`.
  struct Timeline {
    float keys_per_s = 0.0f;  // (keys - 1) over the time from the first key to the last
    std::uint32_t entry = 0;
    std::uint64_t stamp = 0;
  };

  std::vector<Timeline> timelines_;
  std::uint64_t stamp_ = 0;
  std::vector<Vec3Entry> vec3_entries_;
  std::vector<QuatEntry> quat_entries_;
  std::vector<Vec3Group> vec3_;
  std::vector<QuatGroup> quat_;
  std::vector<Other> other_;
  bool has_weights_ = false;
  std::vector<float> wide_;
};

}  // namespace anim
