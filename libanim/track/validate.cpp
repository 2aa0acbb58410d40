// Track invariant checks, with messages that say which key is wrong and why.
#include "libanim/track/validate.h"

#include <charconv>
#include <cmath>
#include <string>

namespace anim {

namespace {

// Shortest round-trip text, independent of the locale.
std::string format_float(float x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

std::string key_prefix(std::size_t k) { return "key " + std::to_string(k) + ": "; }

}  // namespace

Result<void> validate_track(const Track& track) {
  if (track.width <= 0) return bad_input_error("width " + std::to_string(track.width) + " is not positive");
  const std::size_t n = track.times.size();
  if (n == 0) return bad_input_error("the track has no keys");
  for (std::size_t k = 0; k < n; ++k) {
    const float t = track.times[k];
    if (!std::isfinite(t)) return bad_input_error(key_prefix(k) + "time " + format_float(t) + " is not finite");
    if (k > 0 && !(t > track.times[k - 1]))
      return bad_input_error(key_prefix(k) + "time " + format_float(t) + " is not greater than the previous " +
                             format_float(track.times[k - 1]));
  }
  if (track.kind == ValueKind::kQuaternion && track.width != 4)
    return bad_input_error("a rotation track has width " + std::to_string(track.width) + ", not 4");
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  const std::size_t width = static_cast<std::size_t>(track.width);
  const std::size_t stride = (cubic ? 3 : 1) * width;
  if (track.values.size() != n * stride)
    return bad_input_error("expected " + std::to_string(n * stride) + " values (" + std::to_string(n) + " keys x " +
                           (cubic ? "3 elements x " : "") + std::to_string(width) + " floats), got " +
                           std::to_string(track.values.size()));
  for (std::size_t i = 0; i < track.values.size(); ++i) {
    const float v = track.values[i];
    if (std::isfinite(v)) continue;
    const std::size_t k = i / stride;
    const std::size_t element = (i % stride) / width;
    const char* what = !cubic ? "value" : element == 0 ? "in-tangent" : element == 1 ? "value" : "out-tangent";
    return bad_input_error(key_prefix(k) + "component " + std::to_string(i % width) + " of the " + what + " is " +
                           format_float(v));
  }
  return {};
}

}  // namespace anim
