// Parsers of the option values the tools share: numbers, X,Y,Z lists, FROM:TO ranges, JOINT=S,
// FILE[:ANIM], LEFT=RIGHT pair rules and anim-mix's layers. Every rejection is kUsage and names the option.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "libanim/core/result.h"
#include "libanim/ops/mix.h"
#include "libanim/track/left_right.h"

namespace anim::tools {

// Whether `text` is a decimal number as parse_number reads it; `integer`: [+-]digits only. (The
// same grammar checks every numeric option CLI11 converts: see run_tool.)
bool is_decimal(const std::string& text, bool integer);

// One finite decimal number, [+-]digits[.digits][e[+-]digits] (or .digits), nothing else. Empty
// text, hex (0x10), inf, nan, spaces and values that overflow a double are refused.
Result<double> parse_number(const std::string& text, const std::string& option);

// Exactly `count` comma-separated finite numbers ("X,Y,Z").
Result<std::vector<double>> parse_numbers(const std::string& text, std::size_t count, const std::string& option);

// "X,Y,Z" with every component within float range (a position or an axis).
Result<glm::vec3> parse_vec3(const std::string& text, const std::string& option);

// "FROM:TO" in seconds; each side a number (FROM and TO named in the message).
struct TimeRange {
  double from_s = 0;
  double to_s = 0;
};
Result<TimeRange> parse_time_range(const std::string& text, const std::string& option);

// "JOINT=S": a joint name or glob and a number of seconds; the last '=' splits, so a name may hold '='.
struct JointSeconds {
  std::string joint;
  double seconds = 0;
};
Result<JointSeconds> parse_joint_seconds(const std::string& text, const std::string& option);

// "FILE[:ANIM]": the text after the last ':' names an animation when the text before it ends in
// .glb or .gltf ("fox.glb:Run"); otherwise the whole text is the file ("c:fox.glb", "fox.glb").
struct FileAnimation {
  std::string path;
  std::string animation;  // empty: the file's only animation
};
FileAnimation parse_file_animation(const std::string& text);

// "LEFT=RIGHT" (for example 'L_*=R_*'): refused when there is no '=', a side is empty, the sides
// differ in their number of '*', or the sides are equal. Errors name --pair.
Result<PairRule> parse_pair_rule(const std::string& text);

// "OLD=NEW" (--rename-anim, --rename-node): split at the first '='; refused when there is none or a
// side is empty. Errors name `option`.
Result<std::pair<std::string, std::string>> parse_rename(const std::string& text, const std::string& option);

// --layer "NAME[:cycle|action][,weight=W][,start=S][,end=S][,fade-in=S][,fade-out=S][,speed=K]
// [,joints=GLOB][,additive]" (mode=cycle|action also sets the mode); numbers as parse_number reads
// them, the layer checked by check_layer. Errors name --layer and the offending key.
Result<LayerSpec> parse_layer_spec(const std::string& text);

// "N" (a whole number >= 1) or "auto" (0).
Result<int> parse_count_or_auto(const std::string& text, const std::string& option);

}  // namespace anim::tools
