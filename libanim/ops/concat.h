// track-concat's operation: one animation that plays A, then B, then C (or their keys interleaved).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/ops/common.h"
#include "libanim/track/concat.h"

namespace anim {

enum class ConcatMode { kAppend, kInterleave };

// Messages name the fields in backquotes; two more words name options the fields hold: `then_file`
// for a part of `then` read from another document, `interleave` for mode kInterleave.
struct ConcatOptions {
  std::string animation;              // A: name or index; empty: the file's only animation
  std::vector<AnimationSource> then;  // B, C, ... (this file or others, joints matched by name)
  ConcatMode mode = ConcatMode::kAppend;
  double gap_s = 0.0;              // kAppend: seconds between one part's end and the next's start
  Prefer prefer = Prefer::kLater;  // kInterleave: which key stays at equal times
  std::string name;                // empty: replace A; else append a new animation
  std::optional<PlayInfo> play;    // nullopt: an action of weight 1
  // Globs (* ? [abc]) on node names, or node indices (node_names.h), as track-copy's: only these
  // joints' tracks are joined; every other track of the result is A's, unchanged. Empty: all.
  std::vector<std::string> joints;
};

struct ConcatReport {
  int animation = -1;
  double duration_s = 0.0;
  std::vector<Warning> warnings;
};

// kAppend: part i+1's keys are shifted by (end of part i) + gap - (start of part i+1), so each part
// starts where the one before ended (for animations starting at 0: by A's duration, plus the gap).
// Every joint and path animated by any part gets one track (see concat_tracks): inside a part's
// span it plays that part's track, or holds its last value so far, or its rest pose (the node's own
// transform; for weights the node's or mesh's weights) before any part moved it. The result lasts
// the sum of the durations plus the gaps.
// kInterleave: the keys of all parts on one timeline (see interleave_tracks), no shift.
// LINEAR rotations get slerp samples wherever an interval this makes (kAppend: a seam from one
// part's end to the next one's start; kInterleave: any) turns more than kMaxKeyAngle_deg, for
// players that lerp quaternion components (track/rotation_spacing.h, docs/players.md).
// Channels without a node (KHR_animation_pointer) are kept from A when A is replaced, and dropped
// (with a warning) otherwise.
// With `joints`, each part is only its tracks on those joints (its span is theirs, so part i+1
// follows the end of part i's tracks on them); A's other channels are kept as they are (in a new
// animation too, except channels without a node: dropped with a warning), the joined tracks take
// the place of A's channels on the joints, and joints A does not animate come last.
// Errors (kUsage): no `then`; a negative or non-finite gap, or a gap with kInterleave; an unknown
// animation; result key times beyond float range; a `joints` glob that matches no node, or no part
// with a track on those joints. kBadInput: skeleton mismatch with another file;
// weights tracks of different widths on one node; malformed animation data.
Result<ConcatReport> concat(Document& doc, const ConcatOptions& options);

}  // namespace anim
