// Time edits on tracks and clips: scaling, shifting, resampling onto a grid, trimming to a range.
#include "libanim/track/retime.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "libanim/core/limits.h"
#include "libanim/math/quat.h"
#include "libanim/track/hermite.h"

namespace anim {

namespace {

// Points measured inside every resampled interval.
constexpr int kErrorPointsPerInterval = 8;

// Shortest round-trip text in C locale; float overload so key times print as stored (0.1, not 0.10000000149).
template <typename T>
std::string format_s(T x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr) + " s";
}

float shifted(float t, double d) { return static_cast<float>(static_cast<double>(t) + d); }

bool is_cubic(const Track& track) { return track.interpolation == Interpolation::kCubicSpline; }

void accumulate_error(const Track& track, const float* original, const float* resampled, ResampleError& error) {
  if (track.kind == ValueKind::kQuaternion) {
    error.max_rotation_error_rad = std::max(error.max_rotation_error_rad, quat_angle_rad(original, resampled));
    return;
  }
  for (int i = 0; i < track.width; ++i)
    error.max_vector_error =
        std::max(error.max_vector_error, std::fabs(static_cast<double>(original[i]) - resampled[i]));
}

// Value of a CUBICSPLINE segment k at time t, and its derivative per second, in double.
void hermite_at(const Track& track, std::size_t k, double t, double* value, double* derivative) {
  const std::size_t w = static_cast<std::size_t>(track.width);
  const double t0 = track.times[k];
  const double td = static_cast<double>(track.times[k + 1]) - t0;
  const double s = (t - t0) / td;
  const HermiteWeights<double> h = hermite_weights(s, td);
  const HermiteWeights<double> d = hermite_derivative_weights(s, td);
  const float* key0 = track.values.data() + k * 3 * w;
  const float* v0 = key0 + w;
  const float* b0 = key0 + 2 * w;
  const float* a1 = key0 + 3 * w;
  const float* v1 = key0 + 4 * w;
  for (std::size_t i = 0; i < w; ++i) {
    value[i] = h.v0 * v0[i] + h.b0 * b0[i] + h.v1 * v1[i] + h.a1 * a1[i];
    derivative[i] = d.v0 * v0[i] + d.b0 * b0[i] + d.v1 * v1[i] + d.a1 * a1[i];
  }
}

// The stored element (stride floats) of a new key at time t inside segment k:
// times[k] < t < times[k + 1].
void boundary_element(const Track& track, std::size_t k, float t, std::vector<float>& element) {
  const std::size_t w = static_cast<std::size_t>(track.width);
  switch (track.interpolation) {
    case Interpolation::kStep: {
      const float* v = track.key_value(k);
      std::copy(v, v + w, element.begin());
      return;
    }
    case Interpolation::kLinear:
      sample_track(track, t, element);
      return;
    case Interpolation::kCubicSpline: {
      std::vector<double> value(w);
      std::vector<double> derivative(w);
      hermite_at(track, k, t, value.data(), derivative.data());
      if (track.kind == ValueKind::kQuaternion) {
        // glTF wants unit rotation values: store q = p/|p| and the derivative of the normalised
        // curve, q' = (p' - q (q . p')) / |p|.
        double len2 = 0.0;
        for (std::size_t i = 0; i < w; ++i) len2 += value[i] * value[i];
        const double len = std::sqrt(len2);
        if (len > 0.0) {
          double radial = 0.0;
          for (std::size_t i = 0; i < w; ++i) {
            value[i] /= len;
            radial += value[i] * derivative[i];
          }
          for (std::size_t i = 0; i < w; ++i) derivative[i] = (derivative[i] - value[i] * radial) / len;
        }
      }
      for (std::size_t i = 0; i < w; ++i) {
        element[i] = static_cast<float>(derivative[i]);
        element[w + i] = static_cast<float>(value[i]);
        element[2 * w + i] = static_cast<float>(derivative[i]);
      }
      return;
    }
  }
}

void copy_element(const Track& track, std::size_t k, std::vector<float>& element) {
  const std::size_t stride = static_cast<std::size_t>(track.stride());
  const float* begin = track.values.data() + k * stride;
  std::copy(begin, begin + stride, element.begin());
}

// A key whose curve is flat on the side of `which`: its tangent there becomes 0.
enum class Side { kIn, kOut };
void zero_tangent(const Track& track, Side which, std::vector<float>& element) {
  if (!is_cubic(track)) return;
  const std::size_t w = static_cast<std::size_t>(track.width);
  const std::size_t offset = which == Side::kIn ? 0 : 2 * w;
  std::fill(element.begin() + static_cast<std::ptrdiff_t>(offset),
            element.begin() + static_cast<std::ptrdiff_t>(offset + w), 0.0f);
}

// Appends keys in time order; should two times round onto one float, the later key wins.
struct KeyWriter {
  std::size_t stride;
  std::vector<float> times;
  std::vector<float> values;

  void push(float time, const std::vector<float>& element) {
    if (!times.empty() && !(time > times.back())) {
      times.pop_back();
      values.resize(values.size() - stride);
    }
    times.push_back(time);
    values.insert(values.end(), element.begin(), element.end());
  }
};

// from < to, both floats like the key times. See trim() for the rules.
void trim_track(Track& track, float from, float to) {
  const std::size_t n = track.key_count();
  const std::size_t stride = static_cast<std::size_t>(track.stride());
  const double shift = -static_cast<double>(from);
  const std::vector<float>& times = track.times;
  std::vector<float> element(stride);

  if (n == 1 || times.back() <= from || times.front() >= to) {
    copy_element(track, times.back() <= from ? n - 1 : 0, element);
    zero_tangent(track, Side::kIn, element);
    zero_tangent(track, Side::kOut, element);
    track.times.assign(1, 0.0f);
    track.values = element;
    return;
  }

  KeyWriter writer{stride, {}, {}};
  // The first key at or after `from`; it exists because times.back() > from.
  std::size_t i = static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), from) - times.begin());
  if (times[i] == from) {
    copy_element(track, i, element);
    writer.push(0.0f, element);
    ++i;
  } else if (i == 0) {
    copy_element(track, 0, element);
    zero_tangent(track, Side::kIn, element);
    zero_tangent(track, Side::kOut, element);
    writer.push(0.0f, element);
  } else {
    boundary_element(track, i - 1, from, element);
    writer.push(0.0f, element);
  }
  for (; i < n && times[i] < to; ++i) {
    copy_element(track, i, element);
    // i == 0 here only when a held key was added before it: the segment between must stay flat.
    if (i == 0) zero_tangent(track, Side::kIn, element);
    if (i == n - 1) zero_tangent(track, Side::kOut, element);  // a held key follows (to > times[n-1])
    writer.push(shifted(times[i], shift), element);
  }
  const float to_shifted = shifted(to, shift);
  if (i < n && times[i] == to) {
    copy_element(track, i, element);
  } else if (i == n) {
    copy_element(track, n - 1, element);
    zero_tangent(track, Side::kIn, element);
    zero_tangent(track, Side::kOut, element);
  } else {
    boundary_element(track, i - 1, to, element);
  }
  writer.push(to_shifted, element);

  track.times = std::move(writer.times);
  track.values = std::move(writer.values);
}

}  // namespace

void scale_time(Track& track, double k) {
  assert(k > 0.0 && std::isfinite(k));
  for (float& t : track.times) t = static_cast<float>(static_cast<double>(t) * k);
  if (!is_cubic(track)) return;
  const std::size_t w = static_cast<std::size_t>(track.width);
  for (std::size_t key = 0; key < track.key_count(); ++key) {
    float* element = track.values.data() + key * 3 * w;
    for (std::size_t i = 0; i < w; ++i) {
      element[i] = static_cast<float>(static_cast<double>(element[i]) / k);
      element[2 * w + i] = static_cast<float>(static_cast<double>(element[2 * w + i]) / k);
    }
  }
}

void scale_time(Clip& clip, double k) {
  for (Track& track : clip.tracks) scale_time(track, k);
}

void shift_time(Track& track, double d) {
  for (float& t : track.times) t = shifted(t, d);
}

void shift_time(Clip& clip, double d) {
  for (Track& track : clip.tracks) shift_time(track, d);
}

Result<void> set_duration(Clip& clip, double duration_s) {
  if (!std::isfinite(duration_s) || !(duration_s > 0.0))
    return usage_error("duration " + format_s(duration_s) + " is not positive and finite");
  const double start = clip.start_s();
  const double end = clip.end_s();
  if (!(end > start))
    return make_error(ErrorCode::kUnsupported,
                      "the clip has zero duration, so no time scale gives it a duration of " + format_s(duration_s));
  const double k = duration_s / (end - start);
  // Compared in double: a double beyond float range has no float value to test.
  if (!(std::fabs(start * k) <= std::numeric_limits<float>::max()) ||
      !(std::fabs(end * k) <= std::numeric_limits<float>::max()))
    return usage_error("a duration of " + format_s(duration_s) + " takes the key times beyond float range");
  scale_time(clip, k);
  return {};
}

ResampleError resample(Track& track, double fps, double start_s, double end_s) {
  assert(fps > 0.0 && std::isfinite(fps) && std::isfinite(start_s) && std::isfinite(end_s) && start_s <= end_s);
  assert(track.key_count() > 0);
  const Track original = track;
  const std::size_t w = static_cast<std::size_t>(track.width);

  assert(grid_key_estimate(end_s - start_s, fps) <= static_cast<double>(kMaxKeysPerTrack));
  std::vector<float> times = frame_key_times(start_s, end_s, fps);
  std::vector<float> values(times.size() * w);
  TrackCursor source(original);
  for (std::size_t k = 0; k < times.size(); ++k) source.sample(times[k], std::span(values.data() + k * w, w));
  track.times = std::move(times);
  track.values = std::move(values);
  if (track.interpolation == Interpolation::kCubicSpline) track.interpolation = Interpolation::kLinear;

  ResampleError error;
  std::vector<float> a(w);
  std::vector<float> b(w);
  const float first = track.times.front();
  const float last = track.times.back();
  TrackCursor original_at_keys(original);
  TrackCursor resampled_at_keys(track);
  for (const float t : original.times) {
    if (t < first || t > last) continue;
    original_at_keys.sample(t, a);
    resampled_at_keys.sample(t, b);
    accumulate_error(track, a.data(), b.data(), error);
  }
  TrackCursor original_inside(original);
  TrackCursor resampled_inside(track);
  for (std::size_t k = 0; k + 1 < track.key_count(); ++k) {
    const double t0 = track.times[k];
    const double td = static_cast<double>(track.times[k + 1]) - t0;
    for (int j = 1; j <= kErrorPointsPerInterval; ++j) {
      const float t = static_cast<float>(t0 + td * j / (kErrorPointsPerInterval + 1));
      original_inside.sample(t, a);
      resampled_inside.sample(t, b);
      accumulate_error(track, a.data(), b.data(), error);
    }
  }
  return error;
}

double resample_key_estimate(const Clip& clip, double fps) {
  return grid_key_estimate(static_cast<double>(clip.end_s()) - clip.start_s(), fps);
}

Result<ResampleError> resample(Clip& clip, double fps) {
  const double start = clip.start_s();
  const double end = clip.end_s();
  const double keys = resample_key_estimate(clip, fps);
  double tracks = 0;
  for (const Track& track : clip.tracks) tracks += track.key_count() > 0 ? 1 : 0;
  ANIM_TRY(check_key_budget(
      keys, keys * tracks,
      "resampling at " + format_quantity(fps) + " keys per second over " + format_quantity(end - start) + " s",
      too_long_for_any_grid(end - start) ? ErrorCode::kUnsupported : ErrorCode::kUsage));
  ResampleError total;
  for (Track& track : clip.tracks) {
    if (track.key_count() == 0) continue;
    const ResampleError e = resample(track, fps, start, end);
    total.max_vector_error = std::max(total.max_vector_error, e.max_vector_error);
    total.max_rotation_error_rad = std::max(total.max_rotation_error_rad, e.max_rotation_error_rad);
  }
  return total;
}

Result<void> trim(Clip& clip, double from_s, double to_s) {
  // Checked before the conversion: a double beyond float range has no float value.
  const auto in_float_range = [](double x) { return std::fabs(x) <= std::numeric_limits<float>::max(); };
  if (!in_float_range(from_s) || !in_float_range(to_s))
    return make_error(ErrorCode::kUsage, "trim range [" + format_s(from_s) + ", " + format_s(to_s) + "] is not finite");
  const float from = static_cast<float>(from_s);
  const float to = static_cast<float>(to_s);
  if (!std::isfinite(from) || !std::isfinite(to))
    return make_error(ErrorCode::kUsage, "trim range [" + format_s(from_s) + ", " + format_s(to_s) + "] is not finite");
  if (!(from < to))
    return make_error(ErrorCode::kUsage,
                      "trim range start " + format_s(from_s) + " is not before its end " + format_s(to_s));
  const float start = clip.start_s();
  const float end = clip.end_s();
  if (from < start || to > end)
    return usage_error("trim range [" + format_s(from_s) + ", " + format_s(to_s) + "] is not inside the clip's [" +
                       format_s(start) + ", " + format_s(end) + "]");
  for (Track& track : clip.tracks)
    if (track.key_count() > 0) trim_track(track, from, to);
  return {};
}

}  // namespace anim
