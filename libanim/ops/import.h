// anim-import's operation: a motion file of another format (BVH today) into a new glTF document
// holding the skeleton as nodes and the motion as one animation.
// Invariants: the document is built through the glTF layer (nodes as JSON, keys through
// append_clip), so its bytes are made by gltf/ alone; lengths are in metres after the units rule.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/import/motion.h"

namespace anim {

// A skeleton taller than this, in a format whose units say nothing (BVH), is taken as centimetres.
inline constexpr double kCentimetreHeight = 10.0;

struct ImportOptions {
  std::string name;             // the animation's name; empty: `source_name`, else "motion"
  std::string source_name;      // what the input is called (its file name without extension)
  std::optional<double> fps;    // resample onto start + i / fps; unset: keys at the file's frames
  std::optional<double> scale;  // length factor (> 0); unset: 1, or 0.01 past kCentimetreHeight
  PlayInfo play;                // how a player plays the take: an action (weight 4) unless asked
};

struct ImportReport {
  std::vector<Warning> warnings;  // the units rule's choice
  std::string format;             // "BVH"
  std::size_t joints = 0;         // nodes made, End Sites included
  std::size_t frames = 0;         // the file's frames
  std::size_t keys = 0;           // keys per track written
  double frame_time_s = 0;
  double height = 0;  // rest_height in the file's units
  double scale = 1;   // the factor applied
};

// Builds `doc` (empty on entry) from the bytes of a motion file, its format told by the bytes.
// Errors: kUsage for `fps` or `scale` not positive and finite; the format's parse errors (kBadInput
// with "line N" as the pointer for BVH); kUnsupported for a format anim-import does not read.
Result<ImportReport> import_motion(Document& doc, std::span<const std::uint8_t> bytes, const ImportOptions& options);

// The document of any importer's result: node j is joint j (roots in the one scene), translations
// scaled by `scale`; one LINEAR animation `name` with a rotation track per rotating joint and a
// translation track per moving one, keys at k * frame_time_s or, with `fps`, resampled.
// Consumes the motion's keys. Returns the keys per track.
Result<std::size_t> motion_to_document(Document& doc, ImportedMotion&& motion, double scale, const std::string& name,
                                       std::optional<double> fps);

}  // namespace anim
