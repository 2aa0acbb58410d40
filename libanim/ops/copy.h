// track-copy's operation: copy the tracks of some joints from one animation (of this file or another
// with joints of the same names) into another animation or into a new one.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/ops/common.h"
#include "libanim/track/track.h"

namespace anim {

struct CopyOptions {
  AnimationSource from;
  std::vector<std::string> joints{"*"};  // globs (* ? [abc]) on the source's node names, or node indices (node_names.h)
  std::string to;                        // copy into this existing animation ...
  std::string name;                      // ... or into a new animation of this name
  std::optional<PlayInfo> play;          // nullopt: `to` keeps its play info, a new one is an action (weight 4)
};

struct CopyReport {
  int animation = -1;  // the animation written
  int tracks = 0;      // channels copied
  std::vector<Warning> warnings;
};

// Copies every channel (with its track, keys unchanged) of the source animation whose node matches
// one of the globs; in --to mode it replaces the target's channels on the same node and path.
// Channels without a node (KHR_animation_pointer) are not copied (a warning says so).
// Errors (kUsage): neither or both of to/name; a glob that matches no node of the source; no
// matching joint animated by the source animation; an unknown animation. kBadInput: a copied joint
// whose name this document lacks (skeleton mismatch between files); malformed animation data.
Result<CopyReport> copy_tracks(Document& doc, const CopyOptions& options);

}  // namespace anim
