// The paper's two ways of playing an animation (cycles and actions) and their default weights: maths
// vocabulary the mixer needs, kept out of the glTF layer (gltf/play_info.h stores it in extras).
#pragma once

namespace anim {

// A cycle loops (after its end it continues from its first key); an action plays once and then stops.
enum class PlayMode { kCycle, kAction };

// Actions outweigh cycles (the paper, section 4.4): an action that names no weight gets this one, so
// that an action started over cycles of weight 1 is clearly seen. Every writer of play info (the ops
// that generate an animation, the tools' --weight default) and anim-mix's reading use it.
inline constexpr double kDefaultActionWeight = 4.0;
inline constexpr double kDefaultCycleWeight = 1.0;

// The weight an animation of `mode` gets when none is given.
constexpr double default_weight(PlayMode mode) {
  return mode == PlayMode::kAction ? kDefaultActionWeight : kDefaultCycleWeight;
}

}  // namespace anim
