// How an animation is meant to be played (the paper's cycles and actions), stored in the glTF
// animation's extras under one documented schema that every anim-tools program reads and writes:
//
//   "extras": { "anim_tools": { "mode": "cycle" | "action", "weight": <number > 0> } }
//
// A cycle loops (after its end it continues from its first key); an action plays once and then
// stops. Other keys of "extras" and of "anim_tools" are kept.
#pragma once

#include <optional>

#include "libanim/blend/play_mode.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

struct PlayInfo {
  PlayMode mode = PlayMode::kAction;
  double weight = kDefaultActionWeight;  // default_weight(mode); set both when making a cycle
};

inline constexpr const char* kPlayInfoKey = "anim_tools";

// The play info of animation `index`; nullopt when the animation has none. A stored mode without a
// weight gets default_weight(mode). kBadInput (with the JSON pointer) when the schema is present but
// malformed (unknown mode, weight not a positive number).
Result<std::optional<PlayInfo>> read_play_info(const Document& doc, int index);

// Writes the play info into animation `index`'s extras.
void write_play_info(Document& doc, int index, const PlayInfo& info);

const char* play_mode_name(PlayMode mode);
// "cycle" / "action"; nullopt for anything else.
std::optional<PlayMode> parse_play_mode(const std::string& text);

}  // namespace anim
