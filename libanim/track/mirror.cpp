// Time mirroring and cycle closing of single tracks.
#include "libanim/track/mirror.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace anim {
namespace {

float after(float t) { return std::nextafter(t, std::numeric_limits<float>::infinity()); }

float reflected(float t, float end) {
  return static_cast<float>(2.0 * static_cast<double>(end) - static_cast<double>(t));
}

}  // namespace

void mirror_time(Track& track, float end_s) {
  assert(std::isfinite(end_s) && end_s >= track.end_s());
  const std::size_t n = track.key_count();
  if (n < 2) return;
  const std::size_t w = static_cast<std::size_t>(track.width);
  const std::size_t stride = static_cast<std::size_t>(track.stride());
  std::vector<float> times = track.times;
  std::vector<float> values = track.values;
  const bool turning_key = track.times.back() == end_s;
  switch (track.interpolation) {
    case Interpolation::kStep:
      // Reflected key at 2D - t_j holds the value of the step that ended at t_j.
      for (std::size_t j = n - 1; j >= 1; --j) {
        float t = reflected(track.times[j], end_s);
        if (j == n - 1 && turning_key) t = after(end_s);
        if (!(t > times.back())) continue;
        times.push_back(t);
        const float* v = track.values.data() + (j - 1) * stride;
        values.insert(values.end(), v, v + w);
      }
      {
        const float t = reflected(track.times[0], end_s);
        if (t > times.back()) {
          times.push_back(t);
          values.insert(values.end(), track.values.begin(), track.values.begin() + static_cast<std::ptrdiff_t>(w));
        }
      }
      break;
    case Interpolation::kLinear:
    case Interpolation::kCubicSpline: {
      const bool cubic = track.interpolation == Interpolation::kCubicSpline;
      if (cubic) {
        // The turning key: the reversed curve leaves it with the negated arriving slope; a key before
        // D (the track ends early) is followed by a hold, so it leaves flat and the copy arrives flat.
        float* last = values.data() + (n - 1) * stride;
        for (std::size_t i = 0; i < w; ++i) last[2 * w + i] = turning_key ? -last[i] : 0.0f;
      }
      for (std::size_t j = n; j-- > 0;) {
        if (j == n - 1 && turning_key) continue;
        const float t = reflected(track.times[j], end_s);
        if (!(t > times.back())) continue;
        times.push_back(t);
        const float* e = values.data() + j * stride;
        if (!cubic) {
          values.insert(values.end(), e, e + w);
          continue;
        }
        std::vector<float> m(3 * w);
        for (std::size_t i = 0; i < w; ++i) {
          m[i] = -e[2 * w + i];
          m[w + i] = e[w + i];
          m[2 * w + i] = -e[i];
        }
        if (j == 0) std::fill(m.begin() + static_cast<std::ptrdiff_t>(2 * w), m.end(), 0.0f);  // hold after
        values.insert(values.end(), m.begin(), m.end());
      }
      break;
    }
  }
  track.times = std::move(times);
  track.values = std::move(values);
}

void close_cycle(Track& track, float end_s, double close_s) {
  assert(std::isfinite(end_s) && end_s >= track.end_s() && close_s > 0.0 && std::isfinite(close_s));
  const std::size_t n = track.key_count();
  if (n < 2) return;
  const std::size_t w = static_cast<std::size_t>(track.width);
  const std::size_t stride = static_cast<std::size_t>(track.stride());
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  const std::size_t value_at = cubic ? w : 0;
  std::vector<float> first(track.values.begin(), track.values.begin() + static_cast<std::ptrdiff_t>(stride));
  std::vector<float> last(track.values.end() - static_cast<std::ptrdiff_t>(stride), track.values.end());
  if (track.kind == ValueKind::kQuaternion) {
    float d = 0.0f;
    for (std::size_t i = 0; i < w; ++i) d += first[value_at + i] * last[value_at + i];
    if (d < 0.0f)
      for (float& x : first) x = -x;
  }
  if (track.times.back() < end_s) {
    // Hold the last value up to D, as the clip played it, before closing.
    std::vector<float> hold = last;
    if (cubic) {
      std::fill(track.values.end() - static_cast<std::ptrdiff_t>(w), track.values.end(), 0.0f);
      for (std::size_t i = 0; i < w; ++i) hold[i] = hold[2 * w + i] = 0.0f;
    }
    track.times.push_back(end_s);
    track.values.insert(track.values.end(), hold.begin(), hold.end());
  } else if (cubic) {
    float* e = track.values.data() + (n - 1) * stride;
    for (std::size_t i = 0; i < w; ++i) e[2 * w + i] = e[i];
  }
  const float t = static_cast<float>(static_cast<double>(end_s) + close_s);
  if (!(t > track.times.back())) return;  // close_s below float resolution at D: nothing to add
  if (cubic)
    for (std::size_t i = 0; i < w; ++i) first[i] = first[2 * w + i];
  track.times.push_back(t);
  track.values.insert(track.values.end(), first.begin(), first.end());
}

}  // namespace anim
