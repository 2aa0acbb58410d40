// Numbers in messages, formatted one way everywhere ("0.5 s").
#pragma once

#include <cstdio>
#include <string>

namespace anim {

// A duration or time for an error or report message: six significant digits and the unit.
inline std::string format_seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", v);
  return buf;
}

// Any other number for a message: six significant digits.
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace anim
