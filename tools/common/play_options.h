// The --mode and --weight options of every tool that writes an animation (see libanim/gltf/play_info.h).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/play_info.h"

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

}  // namespace anim::tools
