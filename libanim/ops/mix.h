// anim-mix's operation: play layered animations (cycles and actions with weights, fades, start times,
// speeds and joint masks; see libanim/blend/mixer.h for the exact rules) and bake what a player
// would show into one new animation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"

namespace anim {

struct LayerSpec {
  std::string animation;  // name or index
  std::optional<PlayMode> mode = {};
  std::optional<double> weight = {};
  double start_s = 0;
  std::optional<double> end_s = {};
  double fade_in_s = 0;
  double fade_out_s = 0;
  double speed = 1;
  std::vector<std::string> joints = {};  // globs; empty: every joint
  bool additive = false;
};

// The keys of a layer with a number value ("weight", "start", "end", "fade_in", "fade_out",
// "speed"), and setting the field one names (any other key: nothing).
bool is_layer_number(const std::string& key);
void set_layer_number(LayerSpec& layer, const std::string& key, double value);

// kUsage when a weight is negative or not finite, a start not finite, a fade negative, a speed not
// positive, or the end not after the start; the message starts with `where` (the layer as its
// source names it: "layer 2", or the command line's text) and names the key.
Result<void> check_layer(const LayerSpec& layer, const std::string& where);

struct MixSpec {
  std::vector<LayerSpec> layers;
  double duration_s = 0;
  double fps = 30;
  std::string name = "mix";
};

// A mix spec as JSON (anim-mix's spec file): {"name", "duration", "fps", "layers": [{"animation", "mode", "weight",
// "start", "end", "fade_in", "fade_out", "speed", "joints" (string or array), "additive"}]}.
Result<MixSpec> parse_mix_spec(const Json& json);

struct MixReport {
  int animation = -1;                   // index of the new animation
  std::size_t keys = 0;                 // keys per baked track, before the rotation spacing below
  std::size_t added_rotation_keys = 0;  // slerp samples added over all rotation tracks (kMaxKeyAngle_deg)
  std::vector<Warning> warnings;        // e.g. times at which every layer has zero weight
};

// Appends the baked animation (named spec.name, marked with `play`) and returns what was done.
// Baked LINEAR rotations get slerp samples wherever neighbouring keys turn more than
// kMaxKeyAngle_deg, for players that lerp quaternion components (track/rotation_spacing.h).
// Errors: kUsage for an unknown animation, a joint glob matching nothing, a negative fade, a weight
// that is negative or not finite, a speed that is not positive, duration or fps not positive.
Result<MixReport> mix(Document& doc, const MixSpec& spec, const PlayInfo& play);

}  // namespace anim
