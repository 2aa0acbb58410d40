// anim-retime's operation: time-stretch, set the duration of, trim, or resample animations.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

struct RetimeOptions {
  std::string animation;              // name or index; empty: every animation
  std::optional<double> scale;        // t -> t * scale (pivot 0)
  std::optional<double> duration_s;   // scale so that end - start == duration_s
  std::optional<double> fps;          // resample every track onto start + i / fps
  std::optional<double> trim_from_s;  // keep [trim_from_s, trim_to_s], then start it at 0
  std::optional<double> trim_to_s;
  // Globs (* ? [abc]) on node names, or node indices (node_names.h), as track-copy's: only these
  // joints' tracks are edited, every other track (and channels without a node) stays as it is.
  // Empty: every track.
  std::vector<std::string> joints;
};

struct RetimeReport {
  struct Entry {
    std::string name;
    int index = -1;
    double duration_s = 0;
    bool resampled = false;
    double max_vector_error = 0;  // in the tracks' units (metres for translations)
    double max_rotation_error_rad = 0;
    std::size_t added_rotation_keys = 0;  // slerp samples the resampled rotations got (rotation_spacing.h)
  };
  std::vector<Entry> animations;
};

// Applies, to each selected animation and in this order: trim, then scale or duration, then fps
// (whose LINEAR rotations then get slerp samples wherever neighbouring keys turn more than
// kMaxKeyAngle_deg, for players that lerp quaternion components: track/rotation_spacing.h).
// With `joints`, the edits see only those joints' tracks, as if they were the whole animation:
// the trim range, the duration and the resampling grid are those of their keys. An animation with
// no track on those joints is left unchanged and not reported.
// Errors: kUsage for option values out of range (scale, duration and fps must be positive and finite;
// scale and duration exclusive; trim needs from < to), an unknown animation, a `joints` glob that
// matches no node, or no selected animation with a track on those joints; kBadInput for
// malformed animation data.
Result<RetimeReport> retime(Document& doc, const RetimeOptions& options);

}  // namespace anim
