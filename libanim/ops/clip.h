// anim-clip's operation: cut one long animation (a take) into named clips, each starting at 0 s and
// marked cycle or action, and find the best loop in a stretch of it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/blend/play_mode.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// One clip to cut: the take over [from_s, to_s], named `name`, played as `mode`.
struct ClipSpec {
  std::string name;
  double from_s = 0;
  double to_s = 0;
  PlayMode mode = PlayMode::kAction;
};

// "NAME=FROM:TO[,cycle|action]" (the last '=' splits, so a name may hold '='). kUsage naming `option`
// (a field, in backquotes, or a file line) and what is wrong.
Result<ClipSpec> parse_clip_spec(const std::string& text, const std::string& option);

// A clip list: one "name,from,to[,mode]" per line; blank lines skipped; a first line whose second
// field is not a number is a header. kUsage "line N: ..." for a bad line.
Result<std::vector<ClipSpec>> parse_clip_list(const std::string& text);

inline constexpr double kDefaultLoopFps = 30.0;  // the grid find_loop compares poses on
inline constexpr double kDefaultMinLoopS = 0.5;  // shortest cycle find_loop considers
inline constexpr double kMaxLoopPairs = 2e7;     // pose comparisons find_loop may make

struct ClipOptions {
  std::string animation;        // the take: name or index; empty: the file's only animation
  std::vector<ClipSpec> clips;  // cut as given (they may overlap)
  bool keep_take = false;       // keep the take after its clips (else it is removed)
  // Search this range for the best loop, cut there as a cycle named find_loop->name and close it.
  std::optional<ClipSpec> find_loop;
  double loop_fps = kDefaultLoopFps;     // > 0: the search grid
  double min_loop_s = kDefaultMinLoopS;  // > 0: shortest cycle searched
};

struct ClipReport {
  struct Entry {
    std::string name;
    int index = -1;  // in the output document
    double from_s = 0;
    double to_s = 0;
    PlayMode mode = PlayMode::kAction;
  };
  std::vector<Entry> clips;  // in the order cut; the loop last
  struct Loop {
    double from_s = 0;
    double to_s = 0;
    double period_s = 0;
    double seam_distance = 0;  // pose distance at the seam (pose_distance, file units)
  };
  std::optional<Loop> loop;
  std::vector<Warning> warnings;
};

// Appends one animation per clip: the take trimmed to its range (track/retime.h's trim: keys added at
// the cut points, the keys inside kept), shifted to start at 0 s, with the play info of its mode and
// default weight. find_loop samples the take's poses on a grid at loop_fps over its range, picks the
// frames whose poses match best (sample/loop_match.h), cuts the clip there and closes it with
// track/mirror.h's closing keys over the last frame step; the hips' (the topmost animated node's)
// ground travel over the cycle is kept on its closing key, so a travelling cycle still travels.
// Errors (kUsage): no clip and no find_loop; an empty name, a name used twice (or by an animation the
// output keeps); a range not finite, empty (from >= to) or outside the take; loop_fps or min_loop_s not
// positive; a find_loop range shorter than min_loop_s plus two frames, or one whose search would pass
// kMaxLoopPairs; an unknown take. kBadInput for malformed animation data.
Result<ClipReport> cut_clips(Document& doc, const ClipOptions& options);

}  // namespace anim
