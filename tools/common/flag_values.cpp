// Option-value parsers shared by the tools (see flag_values.h).
#include "tools/common/flag_values.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace anim::tools {
bool is_decimal(const std::string& text, bool integer) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    return i - from;
  };
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (integer) return mantissa > 0 && i == text.size();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

Result<double> parse_number(const std::string& text, const std::string& option) {
  if (text.empty()) return usage_error(option + ": the value is empty; give a decimal number");
  if (!is_decimal(text, false)) return usage_error(option + ": '" + text + "' is not a decimal number");
  const double v = std::strtod(text.c_str(), nullptr);  // C locale: run_tool sets it
  if (!std::isfinite(v)) return usage_error(option + ": '" + text + "' is out of the range of a double");
  return v;
}

Result<std::vector<double>> parse_numbers(const std::string& text, std::size_t count, const std::string& option) {
  const auto refuse = [&] {
    return usage_error(option + ": '" + text + "' is not " + std::to_string(count) +
                       " finite numbers separated by commas");
  };
  std::vector<double> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    auto v = parse_number(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin), option);
    if (!v) return refuse();
    out.push_back(*v);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (out.size() != count) return refuse();
  return out;
}

Result<glm::vec3> parse_vec3(const std::string& text, const std::string& option) {
  ANIM_TRY_ASSIGN(const std::vector<double> v, parse_numbers(text, 3, option));
  for (const double x : v)
    if (std::fabs(x) > std::numeric_limits<float>::max()) return usage_error(option + " must be within float range");
  return glm::vec3(v[0], v[1], v[2]);
}

Result<TimeRange> parse_time_range(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return usage_error(option + " takes FROM:TO, not '" + text + "'");
  ANIM_TRY_ASSIGN(const double from, parse_number(text.substr(0, colon), option + " FROM"));
  ANIM_TRY_ASSIGN(const double to, parse_number(text.substr(colon + 1), option + " TO"));
  return TimeRange{from, to};
}

Result<JointSeconds> parse_joint_seconds(const std::string& text, const std::string& option) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0) return usage_error(option + " takes JOINT=SECONDS, not '" + text + "'");
  ANIM_TRY_ASSIGN(const double seconds, parse_number(text.substr(eq + 1), option + " " + text.substr(0, eq)));
  return JointSeconds{text.substr(0, eq), seconds};
}

FileAnimation parse_file_animation(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) return {text, ""};
  const std::string path = text.substr(0, colon);
  const auto ends_with = [&path](const std::string& ext) {
    return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (!ends_with(".glb") && !ends_with(".gltf")) return {text, ""};
  return {path, text.substr(colon + 1)};
}

Result<PairRule> parse_pair_rule(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size() || text.find('=', eq + 1) != std::string::npos)
    return usage_error("--pair takes LEFT=RIGHT (for example 'L_*=R_*'), not '" + text + "'");
  PairRule rule{text.substr(0, eq), text.substr(eq + 1)};
  if (std::count(rule.left.begin(), rule.left.end(), '*') != std::count(rule.right.begin(), rule.right.end(), '*'))
    return usage_error("--pair '" + text + "': both sides need the same number of '*'");
  if (rule.left == rule.right) return usage_error("--pair '" + text + "': the sides are equal");
  return rule;
}

Result<std::pair<std::string, std::string>> parse_rename(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    return usage_error(option + " takes OLD=NEW, not '" + text + "'");
  return std::make_pair(text.substr(0, eq), text.substr(eq + 1));
}

namespace {

// The comma-separated parts of a layer's text.
std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const auto comma = text.find(',', begin);
    parts.push_back(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) return parts;
    begin = comma + 1;
  }
}

}  // namespace

Result<LayerSpec> parse_layer_spec(const std::string& text) {
  LayerSpec spec;
  const std::vector<std::string> parts = split_commas(text);
  std::string head = parts[0];
  if (const auto colon = head.rfind(':'); colon != std::string::npos) {
    const auto mode = parse_play_mode(head.substr(colon + 1));
    if (!mode)
      return usage_error("--layer " + text + ": mode must be cycle or action, not '" + head.substr(colon + 1) + "'");
    spec.mode = mode;
    head = head.substr(0, colon);
  }
  if (head.empty()) return usage_error("--layer " + text + ": no animation name");
  spec.animation = head;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const auto eq = p.find('=');
    const std::string key = p.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : p.substr(eq + 1);
    if (key == "additive" && eq == std::string::npos) {
      spec.additive = true;
    } else if (eq == std::string::npos) {
      return usage_error("--layer " + text + ": '" + p + "' is not KEY=VALUE");
    } else if (key == "joints") {
      if (value.empty()) return usage_error("--layer " + text + ": joints needs a pattern");
      spec.joints.push_back(value);
    } else if (key == "mode") {
      const auto mode = parse_play_mode(value);
      if (!mode) return usage_error("--layer " + text + ": mode must be cycle or action, not '" + value + "'");
      spec.mode = mode;
    } else {
      // The command line spells fade_in and fade_out with '-'.
      std::string field = key;
      std::replace(field.begin(), field.end(), '-', '_');
      if (key.find('_') != std::string::npos || !is_layer_number(field))
        return usage_error("--layer " + text + ": unknown key '" + key +
                           "' (weight, start, end, fade-in, fade-out, speed, joints, additive, mode)");
      ANIM_TRY_ASSIGN(const double v, parse_number(value, "--layer " + key));
      set_layer_number(spec, field, v);
    }
  }
  ANIM_TRY(check_layer(spec, "--layer " + text));
  return spec;
}

Result<int> parse_count_or_auto(const std::string& text, const std::string& option) {
  if (text == "auto") return 0;
  auto n = parse_number(text, option);
  // Range first: converting a double beyond int's range is undefined.
  if (!n || *n < 1 || *n > INT_MAX || *n != std::floor(*n))
    return usage_error(option + " must be a whole number >= 1 or auto, not '" + text + "'");
  return static_cast<int>(*n);
}

}  // namespace anim::tools
