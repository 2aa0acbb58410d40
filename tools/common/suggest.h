// The message for a mistyped option: which option was not understood, and the nearest one the tool has.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "libanim/core/edit_distance.h"

namespace anim::tools {

// The distance between names is libanim's (libanim/core/edit_distance.h), shared with the
// suggestions for animation names.
using anim::edit_distance;

// For CLI11's ExtrasError (`extras` = app.remaining()): "unknown option --scael (did you mean
// --scale?)" for the first extra that looks like an option ("--name", "--name=value", "-x"; not
// "-", "--" or a negative number), the suggestion being the nearest long or short name of any of
// `app`'s options (aliases included) when the distance is at most max(2, length / 3) of the typed
// name; "unknown option --frobnicate" when none is that near. nullopt when no extra looks like an
// option (a second input file, say): then CLI11's own message says it better.
std::optional<std::string> unknown_option_message(const CLI::App& app, const std::vector<std::string>& extras);

}  // namespace anim::tools
