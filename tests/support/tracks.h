// Test helpers that build tracks: from given keys, and random ones with fixed seeds.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "libanim/track/track.h"

namespace anim {

inline Track make(Interpolation i, ValueKind kind, int width, std::vector<float> times, std::vector<float> values) {
  Track t;
  t.interpolation = i;
  t.kind = kind;
  t.width = width;
  t.times = std::move(times);
  t.values = std::move(values);
  return t;
}

// The track's value at `time`.
inline std::vector<float> at(const Track& t, double time) {
  std::vector<float> out(static_cast<std::size_t>(t.width));
  sample_track(t, static_cast<float>(time), out);
  return out;
}

// Keys from first_s with random gaps of 0.05-0.3 s; values change by at most 0.1 from key to key
// (quaternions renormalised); CUBICSPLINE tangents in [-0.5, 0.5].
inline Track random_track(std::mt19937& rng, Interpolation i, ValueKind kind, int keys, float first_s = 0.0f) {
  std::uniform_real_distribution<float> gap(0.05f, 0.3f), step(-0.1f, 0.1f), tangent(-0.5f, 0.5f);
  const int w = kind == ValueKind::kQuaternion ? 4 : 3;
  Track t = make(i, kind, w, {}, {});
  std::vector<float> v(static_cast<std::size_t>(w), 0.0f);
  v.back() = 1.0f;
  float time = first_s;
  for (int k = 0; k < keys; ++k) {
    t.times.push_back(time);
    time += gap(rng);
    for (float& c : v) c += step(rng);
    if (kind == ValueKind::kQuaternion) {
      float len = 0.0f;
      for (float c : v) len += c * c;
      for (float& c : v) c /= std::sqrt(len);
    }
    if (i == Interpolation::kCubicSpline)
      for (int c = 0; c < w; ++c) t.values.push_back(tangent(rng));
    t.values.insert(t.values.end(), v.begin(), v.end());
    if (i == Interpolation::kCubicSpline)
      for (int c = 0; c < w; ++c) t.values.push_back(tangent(rng));
  }
  return t;
}

}  // namespace anim
