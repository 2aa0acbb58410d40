// Key-count estimates for frame grids and edits, and their refusal past the stated limits.
#include "libanim/track/frame_grid.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "libanim/core/limits.h"

namespace anim {

double grid_key_estimate(double duration_s, double fps) {
  const double frames = duration_s * fps;
  if (!(frames >= 0.0)) return std::numeric_limits<double>::infinity();
  return std::floor(frames) + 2.0;
}

std::vector<double> frame_times(double start_s, double end_s, double fps) {
  std::vector<double> times{start_s};
  if (!(end_s > start_s)) return times;
  const double estimate = grid_key_estimate(end_s - start_s, fps);
  if (estimate <= static_cast<double>(kMaxKeysPerTrack)) times.reserve(static_cast<std::size_t>(estimate));
  const double last_grid_s = end_s - kEndSnap_frames / fps;
  for (std::size_t i = 1;; ++i) {
    const double t = start_s + static_cast<double>(i) / fps;
    if (!(t < last_grid_s)) break;
    times.push_back(t);
  }
  times.push_back(end_s);
  return times;
}

std::vector<float> strictly_increasing_floats(const std::vector<double>& times) {
  std::vector<float> out;
  out.reserve(times.size());
  for (const double t : times) {
    const float tf = static_cast<float>(t);
    if (out.empty() || tf > out.back()) out.push_back(tf);
  }
  return out;
}

std::vector<float> frame_key_times(double start_s, double end_s, double fps) {
  return strictly_increasing_floats(frame_times(start_s, end_s, fps));
}

bool too_long_for_any_grid(double duration_s) {
  return !(grid_key_estimate(duration_s, 1.0) <= static_cast<double>(kMaxKeysPerTrack));
}

std::string format_quantity(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[48];
  if (std::fabs(x) < 1e7 && x == std::floor(x)) {
    std::snprintf(buffer, sizeof buffer, "%.0f", x);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  // printf writes "2e+09": drop the '+' and the exponent's leading zeros.
  const char* e = std::strchr(buffer, 'e');
  if (!e) return buffer;
  std::string text(buffer, static_cast<std::size_t>(e - buffer) + 1);
  const char* p = e + 1;
  if (*p == '-') text += '-';
  if (*p == '-' || *p == '+') ++p;
  while (p[0] == '0' && p[1] != '\0') ++p;
  text += p;
  return text;
}

Result<void> check_key_budget(double keys_per_track, double total_keys, const std::string& request, ErrorCode code,
                              const std::string& pointer) {
  if (!(keys_per_track <= static_cast<double>(kMaxKeysPerTrack)))
    return make_error(code,
                      request + " would write " + format_quantity(keys_per_track, 3) + " keys per track; at most " +
                          std::to_string(kMaxKeysPerTrack) + " (kMaxKeysPerTrack)",
                      pointer);
  if (!(total_keys <= static_cast<double>(kMaxTotalKeys)))
    return make_error(code,
                      request + " would write " + format_quantity(keys_per_track, 3) + " keys per track, " +
                          format_quantity(total_keys, 3) + " in all; at most " + std::to_string(kMaxTotalKeys) +
                          " (kMaxTotalKeys)",
                      pointer);
  return {};
}

Result<std::size_t> bounded_grid_keys(double duration_s, double fps, const std::string& request, ErrorCode code,
                                      const std::string& pointer) {
  const double keys = grid_key_estimate(duration_s, fps);
  ANIM_TRY(check_key_budget(keys, keys, request, code, pointer));
  return static_cast<std::size_t>(keys);  // in range: at most kMaxKeysPerTrack
}

Result<void> check_float_time(double t_s, const std::string& what, ErrorCode code, const std::string& pointer) {
  if (std::isfinite(t_s) && std::fabs(t_s) <= static_cast<double>(std::numeric_limits<float>::max())) return {};
  return make_error(code,
                    what + " is beyond the range of glTF key times (float32, at most " +
                        format_quantity(static_cast<double>(std::numeric_limits<float>::max()), 3) + " s)",
                    pointer);
}

}  // namespace anim
