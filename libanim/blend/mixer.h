// The paper's run-time mixer as a function of time: layers (cycles and actions) with weights, fades,
// start times, speeds and joint masks, composed into one pose per instant.
//
// Semantics, for a layer at mixer time t (seconds):
// - local time u = (t - start) * speed. A cycle loops with the period of its clip's last key time
//   (clips start at time 0, keys before the first one hold it: the glTF and three.js convention), so
//   its clip time is u mod period; it is on from `start` until `end` (default: forever). An action
//   plays once: it is on while 0 <= u <= period (or until `end` if earlier), then switched off.
// - effective weight = weight * fade, fade = min(1, (t - start) / fade_in, (off - t) / fade_out),
//   where `off` is when the layer switches off (a cycle without `end` never fades out).
// - composition, per node and path, over the non-additive layers that animate it and are on:
//   the weighted average (translations, scales and morph weights component-wise; rotations summed
//   with hemisphere alignment to the first one, then normalised). When the total weight W is below 1
//   the result is blended toward the rest pose by 1 - W (three.js's rule), so a layer fading in on
//   a bone no other layer moves grows from the rest pose. A node or path no layer animates keeps
//   its rest value.
// - additive layers are applied afterwards, each scaled by its effective weight: translation and
//   scale deltas are added, rotation deltas multiply on the right (base * slerp(identity, delta, w)).
#pragma once

#include <optional>
#include <vector>

#include "libanim/blend/play_mode.h"
#include "libanim/sample/pose.h"
#include "libanim/track/track.h"

namespace anim {

struct MixLayer {
  const Clip* clip = nullptr;
  PlayMode mode = PlayMode::kCycle;
  double weight = 1.0;
  double start_s = 0.0;
  std::optional<double> end_s;  // switch-off time; default: never (cycle) or the clip's end (action)
  double fade_in_s = 0.0;
  double fade_out_s = 0.0;
  double speed = 1.0;
  bool additive = false;
  std::vector<bool> node_mask;  // per node: the layer applies there; empty = every node
};

// When the layer is switched off (infinity for a cycle without end).
double layer_off_time(const MixLayer& layer);
// Effective weight at mixer time t: 0 while the layer is off.
double layer_weight(const MixLayer& layer, double t);
// The clip time the layer samples at mixer time t (meaningful while it is on).
double layer_clip_time(const MixLayer& layer, double t);

// The mixed pose at mixer time t, starting from `rest` (one entry per node); returns the total
// non-additive weight over all layers (0 means every layer is off: the rest pose).
// Preconditions: every layer's clip is valid; channel nodes index rest.local.
double mix_pose(const std::vector<MixLayer>& layers, double t, const Pose& rest, Pose& out);

}  // namespace anim
