// anim-offset's operation: shift whole animations, or the tracks of some joints, in time.
#pragma once

#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

struct JointOffset {
  std::string pattern;  // a joint (node) name or a glob: * ? [abc]; or a node index (node_names.h)
  double offset_s = 0;
};

struct OffsetOptions {
  std::string animation;            // name or index; empty: every animation
  double by_s = 0;                  // shift of every track
  std::vector<JointOffset> joints;  // extra shift of the tracks of matching joints; the first match wins
};

struct OffsetReport {
  std::vector<Warning> warnings;  // e.g. a pattern that matches joints with no track here
};

// Shifts key times: t -> t + by_s + (offset of the track's joint). Before its first key and after its
// last a track holds its end values (glTF's rule), so a joint shifted later holds its first pose
// meanwhile. A sampler shared by joints with different offsets is split.
// Errors (kUsage): a pattern that matches no node; a shift that would make a key time negative, take
// it beyond float range, or merge keys that float times can no longer keep apart; an unknown animation. kBadInput for
// malformed animation data.
Result<OffsetReport> offset(Document& doc, const OffsetOptions& options);

}  // namespace anim
