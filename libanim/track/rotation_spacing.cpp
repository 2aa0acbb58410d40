// Key spacing of rotation tracks so that nlerping players stay within kPlayerAgreement_deg of slerp.
#include "libanim/track/rotation_spacing.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <vector>

#include "libanim/core/limits.h"
#include "libanim/math/quat.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

bool spaceable(const Track& track) {
  return track.interpolation == Interpolation::kLinear && track.kind == ValueKind::kQuaternion && track.width == 4 &&
         track.key_count() >= 2;
}

bool inside(std::span<const TimeSpan> within, float a_s, float b_s) {
  for (const TimeSpan& span : within)
    if (a_s >= static_cast<float>(span.start_s) && b_s <= static_cast<float>(span.end_s)) return true;
  return false;
}

// Parts the interval (k, k+1) is cut into; 1 when it is narrow enough or not to be spaced.
std::size_t parts_of(const Track& track, std::size_t k, const std::span<const TimeSpan>* within, double max_rad) {
  if (within && !inside(*within, track.times[k], track.times[k + 1])) return 1;
  const double angle = quat_angle_rad(track.key_value(k), track.key_value(k + 1));
  if (!(angle > max_rad)) return 1;
  // angle <= pi, so at most ceil(pi / max) parts: no overflow for any max > 0 the caller passes.
  return static_cast<std::size_t>(std::ceil(angle / max_rad - 1e-12));
}

std::size_t count_keys(const Track& track, const std::span<const TimeSpan>* within, double max_rad) {
  if (!spaceable(track)) return track.key_count();
  std::size_t keys = 1;
  for (std::size_t k = 0; k + 1 < track.key_count(); ++k) keys += parts_of(track, k, within, max_rad);
  return keys;
}

Result<std::size_t> space(Track& track, const std::span<const TimeSpan>* within, const std::string& request,
                          double max_rad) {
  assert(max_rad > 0);
  if (!spaceable(track)) return std::size_t{0};
  const std::size_t keys = count_keys(track, within, max_rad);
  ANIM_TRY(check_key_budget(static_cast<double>(keys), static_cast<double>(keys),
                            request + ", spaced at most " + format_quantity(max_rad * 180.0 / std::numbers::pi, 4) +
                                " degrees apart for players that interpolate quaternion components",
                            ErrorCode::kUsage));
  const std::size_t old_keys = track.key_count();
  std::vector<float> times;
  std::vector<float> values;
  times.reserve(keys);
  values.reserve(keys * 4);
  // Appends a key on the hemisphere of the key before it.
  auto push = [&](float t, const float* q) {
    float sign = 1.0f;
    if (!values.empty()) {
      const float* p = &values[values.size() - 4];
      if (p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3] < 0.0f) sign = -1.0f;
    }
    times.push_back(t);
    for (int i = 0; i < 4; ++i) values.push_back(sign * q[i]);
  };
  float sample[4];
  for (std::size_t k = 0; k < old_keys; ++k) {
    push(track.times[k], track.key_value(k));
    if (k + 1 == old_keys) break;
    const std::size_t parts = parts_of(track, k, within, max_rad);
    const double a = track.times[k];
    const double b = track.times[k + 1];
    for (std::size_t j = 1; j < parts; ++j) {
      const auto t = static_cast<float>(a + (b - a) * static_cast<double>(j) / static_cast<double>(parts));
      if (!(t > times.back() && t < track.times[k + 1])) continue;  // no float time left in between
      sample_track(track, t, sample);
      push(t, sample);
    }
  }
  const std::size_t added = times.size() - old_keys;
  track.times = std::move(times);
  track.values = std::move(values);
  return added;
}

}  // namespace

double nlerp_max_deviation_rad(double theta_rad) {
  if (!(theta_rad > 1e-4)) return 0.0;  // below about 1e-15 rad: nothing float can show
  const double t4 = std::tan(theta_rad / 4);
  const double u = std::sqrt(std::max(0.0, 4 * t4 / theta_rad - 1));
  return 2 * std::atan(u) - theta_rad / 2 * u / t4;
}

std::size_t spaced_key_count(const Track& track, double max_key_angle_rad) {
  return count_keys(track, nullptr, max_key_angle_rad);
}

Result<std::size_t> space_rotation_keys(Track& track, const std::string& request, double max_key_angle_rad) {
  return space(track, nullptr, request, max_key_angle_rad);
}

Result<std::size_t> space_rotation_keys(Track& track, std::span<const TimeSpan> within, const std::string& request,
                                        double max_key_angle_rad) {
  return space(track, &within, request, max_key_angle_rad);
}

Result<std::size_t> space_rotation_keys(Clip& clip, const std::string& request, double max_key_angle_rad) {
  std::size_t added = 0;
  for (Track& track : clip.tracks) {
    ANIM_TRY_ASSIGN(const std::size_t n, space(track, nullptr, request, max_key_angle_rad));
    added += n;
  }
  return added;
}

}  // namespace anim
