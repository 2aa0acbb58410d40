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
  // One track in a group: where its keys are, what it animates and which interval the group holds.
  struct Lane {
    const Track* track = nullptr;  // null for the padding lanes of a group's last slots
    int node = -1;
    glm::vec3 Transform::*member = &Transform::translation;  // T or S (vector groups)
    std::uint32_t key = 0;                                   // the cached interval (or held key)
  };
  // Four T or S tracks (3 floats each), one float per lane in each array (loaded as lanes::V4).
  // Lane i is current while lo[i] <= t < hi[i].
  struct Vec3Group {
    alignas(16) float lo[4], hi[4], t0[4], td[4];
    alignas(16) int live[4];       // -1 where the lane interpolates; 0 where it holds one key
    alignas(16) float a[3][4];     // the interval's first value, per component
    alignas(16) float diff[3][4];  // b - a (-0 where the lane holds a key: a + u * -0 is a, to the bit)
    Lane lane[4];
  };
  // Four rotation tracks (x, y, z, w).
  struct QuatGroup {
    alignas(16) float lo[4] = {-kInf, -kInf, -kInf, -kInf};
    alignas(16) float hi[4] = {kInf, kInf, kInf, kInf};
    alignas(16) float t0[4] = {};
    alignas(16) float td[4] = {1, 1, 1, 1};
    alignas(16) int live[4] = {};
    alignas(16) float a[4][4] = {{}, {}, {}, {1, 1, 1, 1}};
    alignas(16) float b[4][4] = {{}, {}, {}, {1, 1, 1, 1}};
    // From a and b, refreshed after a lane changed: b on a's hemisphere (-0 where the lane holds a
    // key), the angle between them, and where slerp degenerates to lerp.
    alignas(16) float b_near[4][4], angle[4];
    alignas(16) int linear[4];
    Lane lane[4];
  };
  // Anything else (CUBICSPLINE, weights, unusual widths): apply_clip's own per-channel step.
  struct Other {
    TrackCursor cursor;
    int node;
    TrackPath path;
    int width;
  };

  template <class Group>
  static const float* place(Group& g, int i, float t, bool& interpolates);
  void load_vec3(Vec3Group& g, int i, float t);
  void load_quat(QuatGroup& g, int i, float t);
  static void refresh(QuatGroup& g);

  std::vector<Vec3Group> vec3_;
  std::vector<QuatGroup> quat_;
  std::vector<Other> other_;
  bool has_weights_ = false;
  std::vector<float> wide_;
};

}  // namespace anim
