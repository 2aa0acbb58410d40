// Keyframe sampling as glTF 2.0 Appendix C defines it, shared by sample_track and TrackCursor.
#include "libanim/track/track.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <type_traits>

#include "libanim/math/quat.h"
#include "libanim/track/hermite.h"

namespace anim {

float Clip::start_s() const {
  bool any = false;
  float start = 0.0f;
  for (const Track& track : tracks) {
    if (track.times.empty()) continue;
    start = any ? std::min(start, track.times.front()) : track.times.front();
    any = true;
  }
  return start;
}

float Clip::end_s() const {
  bool any = false;
  float end = 0.0f;
  for (const Track& track : tracks) {
    if (track.times.empty()) continue;
    end = any ? std::max(end, track.times.back()) : track.times.back();
    any = true;
  }
  return end;
}

namespace {

bool selected(const Channel& channel, const std::vector<bool>& nodes) {
  return channel.node >= 0 && static_cast<std::size_t>(channel.node) < nodes.size() && nodes[channel.node];
}

}  // namespace

Clip select_channels(const Clip& clip, const std::vector<bool>& nodes) {
  Clip part;
  part.name = clip.name;
  std::vector<int> copy_of(clip.tracks.size(), -1);
  for (const Channel& channel : clip.channels) {
    if (!selected(channel, nodes)) continue;
    int& copy = copy_of[channel.track];
    if (copy < 0) {
      copy = static_cast<int>(part.tracks.size());
      part.tracks.push_back(clip.tracks[channel.track]);
    }
    part.channels.push_back({copy, channel.node, channel.path, channel.source});
  }
  return part;
}

void merge_channels(Clip& clip, const Clip& part, const std::vector<bool>& nodes) {
  std::vector<bool> shared(clip.tracks.size(), false);  // used by a channel outside `nodes`
  for (const Channel& channel : clip.channels)
    if (!selected(channel, nodes)) shared[channel.track] = true;
  // select_channels numbered the copies in this same channel order.
  std::vector<int> edited(part.tracks.size(), -1);  // index in `clip` of each edited track
  std::size_t next = 0;
  for (Channel& channel : clip.channels) {
    if (!selected(channel, nodes)) continue;
    const int copy = part.channels[next++].track;
    if (edited[copy] < 0) {
      if (shared[channel.track]) {
        edited[copy] = static_cast<int>(clip.tracks.size());
        clip.tracks.push_back(part.tracks[copy]);
      } else {
        edited[copy] = channel.track;
        clip.tracks[channel.track] = part.tracks[copy];
      }
    }
    channel.track = edited[copy];
  }
}

namespace {

// Writes key k's value; quaternions are normalised so that every output is a unit rotation.
void copy_key(const Track& track, std::size_t k, float* out) {
  const float* v = track.key_value(k);
  // A loop, not memcpy: widths are 3 or 4, far below the size where a libc call pays off.
  for (int i = 0; i < track.width; ++i) out[i] = v[i];
  if (track.kind == ValueKind::kQuaternion) normalize_xyzw(out);
}

// Kept out of sample_segment: its register pressure would make every LINEAR call save registers.
[[gnu::noinline]] void sample_cubic(const Track& track, std::size_t k, float td, float u, float* out) {
  const std::size_t w = static_cast<std::size_t>(track.width);
  // Per key: [in-tangent a, value v, out-tangent b]; tangents are per second, hence * td.
  const float* key0 = track.values.data() + k * 3 * w;
  const float* v0 = key0 + w;
  const float* b0 = key0 + 2 * w;
  const float* a1 = key0 + 3 * w;
  const float* v1 = key0 + 4 * w;
  const HermiteWeights<float> h = hermite_weights(u, td);
  // Fixed trip counts for T/S and R let the compiler unroll; weights take any width.
  const auto blend = [&](auto width) {
    for (std::size_t i = 0; i < width; ++i) out[i] = h.v0 * v0[i] + h.b0 * b0[i] + h.v1 * v1[i] + h.a1 * a1[i];
  };
  if (w == 3) {
    blend(std::integral_constant<std::size_t, 3>{});
  } else if (w == 4) {
    blend(std::integral_constant<std::size_t, 4>{});
  } else {
    blend(w);
  }
  if (track.kind == ValueKind::kQuaternion) normalize_xyzw(out);
}

// Interpolates inside key interval k (times[k] <= t < times[k + 1]). Never inlined, so that
// sample_track and TrackCursor run the very same instructions and agree to the bit whatever the
// compiler does with floating-point contraction at each call site.
[[gnu::noinline]] void sample_segment(const Track& track, std::size_t k, float t, float* out) {
  const float t0 = track.times[k];
  const float td = track.times[k + 1] - t0;
  const float u = (t - t0) / td;
  const std::size_t w = static_cast<std::size_t>(track.width);
  switch (track.interpolation) {
    case Interpolation::kStep:
      copy_key(track, k, out);
      return;
    case Interpolation::kLinear: {
      const float* a = track.values.data() + k * w;
      const float* b = a + w;
      if (track.kind == ValueKind::kQuaternion) {
        slerp_shortest_xyzw(a, b, u, out);
        return;
      }
      if (w == 3) {  // translation and scale: let the compiler unroll the common case
        out[0] = a[0] + u * (b[0] - a[0]);
        out[1] = a[1] + u * (b[1] - a[1]);
        out[2] = a[2] + u * (b[2] - a[2]);
        return;
      }
      for (std::size_t i = 0; i < w; ++i) out[i] = a[i] + u * (b[i] - a[i]);
      return;
    }
    case Interpolation::kCubicSpline:
      sample_cubic(track, k, td, u, out);
      return;
  }
}

// Last k in [0, n - 2] with times[k] <= t, given times[0] <= t < times[n - 1]. Branch-free, so
// random times cost no mispredictions.
inline std::size_t find_segment(const float* times, std::size_t first, std::size_t count, float t) {
  const float* base = times + first;
  std::size_t len = count;
  while (len > 1) {
    const std::size_t half = len / 2;
    base = base[half] <= t ? base + half : base;
    len -= half;
  }
  return static_cast<std::size_t>(base - times);
}

}  // namespace

void sample_track(const Track& track, float t, std::span<float> out) {
  const std::size_t n = track.times.size();
  assert(n > 0 && track.width > 0 && out.size() >= static_cast<std::size_t>(track.width));
  const float* times = track.times.data();
  // `!(t > first)` also sends NaN to the first key rather than out of bounds.
  if (!(t > times[0])) return copy_key(track, 0, out.data());
  if (t >= times[n - 1]) return copy_key(track, n - 1, out.data());
  sample_segment(track, find_segment(times, 0, n - 1, t), t, out.data());
}

void TrackCursor::sample(float t, std::span<float> out) {
  const Track& track = *track_;
  const std::size_t n = track.times.size();
  assert(n > 0 && track.width > 0 && out.size() >= static_cast<std::size_t>(track.width));
  const float* times = track.times.data();
  if (!(t > times[0])) {
    key_ = 0;
    return copy_key(track, 0, out.data());
  }
  if (t >= times[n - 1]) {
    key_ = n >= 2 ? n - 2 : 0;  // the last interval, where the next increasing time will land
    return copy_key(track, n - 1, out.data());
  }
  // From here times[0] < t < times[n - 1], so n >= 2 and the answer lies in [0, n - 2].
  std::size_t k = key_ <= n - 2 ? key_ : 0;
  if (times[k] <= t) {
    if (t >= times[k + 1]) {
      // t >= times[k + 1] and t < times[n - 1] imply k + 2 <= n - 1.
      if (t < times[k + 2]) {
        k += 1;
      } else {
        k = find_segment(times, k + 2, n - 1 - (k + 2), t);
      }
    }
  } else {
    k = find_segment(times, 0, k, t);
  }
  key_ = k;
  sample_segment(track, k, t, out.data());
}

}  // namespace anim
