// --mode/--weight parsing shared by the tools that write animations.
#include "tools/common/play_options.h"

#include <cmath>

#include "tools/common/tool.h"

namespace anim::tools {

void add_play_options(CLI::App& app, PlayOptions& options, PlayMode default_mode) {
  add_choice(app, "--mode", options.mode, {{"cycle", PlayMode::kCycle}, {"action", PlayMode::kAction}},
             std::string("cycle (loops) or action (plays once); default ") + play_mode_name(default_mode) +
                 "; stored in the animation's extras.anim_tools");
  app.add_option("--weight", options.weight,
                 "blend weight W > 0 that anim-mix gives this animation; default 4 for an action, 1 for a cycle "
                 "(actions outweigh cycles)");
}

Result<PlayInfo> play_info_from(const PlayOptions& options, PlayMode default_mode) {
  PlayInfo info;
  info.mode = options.mode.value_or(default_mode);
  info.weight = options.weight.value_or(default_weight(info.mode));
  if (!std::isfinite(info.weight) || info.weight <= 0) return usage_error("--weight must be a positive number");
  return info;
}

}  // namespace anim::tools
