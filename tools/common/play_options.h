// The --mode and --weight options of every tool that writes an animation (see libanim/gltf/play_info.h).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/play_info.h"
#include "tools/common/vocabulary.h"

namespace anim::tools {

struct PlayOptions {
  std::optional<PlayMode> mode;  // nullopt: the tool's default
  std::optional<double> weight;  // nullopt: default_weight(mode), 4 for an action, 1 for a cycle
  // Whether --mode or --weight was given (tools that keep an edited animation's own otherwise).
  bool given() const { return mode.has_value() || weight.has_value(); }
};

// Adds --mode cycle|action and --weight W (> 0); `default_mode` is shown in --help.
void add_play_options(CLI::App& app, PlayOptions& options, PlayMode default_mode);

// The PlayInfo the options ask for (kUsage error for a bad weight; a bad mode is refused by add_choice).
Result<PlayInfo> play_info_from(const PlayOptions& options, PlayMode default_mode);

// Adds --anim, --time (alias --at, its old name), --speed and --duration: the start pose and pace of a
// generated motion, bound to the options struct's `animation`, `at_s`, `speed_rad_per_s` and
// `duration_s` (fk-rotate, ik-solve). Their ToolInfo::field_flags take kMotionFieldFlags, the
// fields whose flag is not their name (`at_s` is --time).
// NOLINTNEXTLINE(readability-identifier-naming): a constant table, named as the style names constants.
inline const std::vector<std::pair<std::string, std::string>> kMotionFieldFlags = {
    {"animation", "--anim"}, {"at_s", "--time"}, {"speed_rad_per_s", "--speed"}, {"duration_s", "--duration"}};

template <typename MotionOptions>
void add_motion_options(CLI::App& app, MotionOptions& options, const char* time_help) {
  app.add_option("--anim", options.animation,
                 std::string("start from this animation's pose at --time (name or index); ") + kAnimDefaultRest);
  app.add_option("--time,--at", options.at_s, time_help);
  app.add_option("--speed", options.speed_rad_per_s, "angular speed in rad/s (> 0) that sets the duration")
      ->capture_default_str();
  app.add_option("--duration", options.duration_s, "duration in seconds (> 0), instead of --speed")
      ->default_str("from --speed");
}

}  // namespace anim::tools
