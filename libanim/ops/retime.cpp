// The document-level retime: read each selected clip, apply the clip edits, write it back.
#include "libanim/ops/retime.h"

#include <algorithm>
#include <cmath>

#include "libanim/gltf/animation_io.h"
#include "libanim/track/retime.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

Result<void> check_positive(const std::optional<double>& v, const char* option) {
  if (v && !(std::isfinite(*v) && *v > 0))
    return make_error(ErrorCode::kUsage, std::string(option) + " must be a positive finite number, not " + std::to_string(*v));
  return {};
}

Result<void> check_options(const RetimeOptions& o) {
  ANIM_TRY(check_positive(o.scale, "--scale"));
  ANIM_TRY(check_positive(o.duration_s, "--duration"));
  ANIM_TRY(check_positive(o.fps, "--fps"));
  if (o.scale && o.duration_s) return make_error(ErrorCode::kUsage, "--scale and --duration cannot be combined");
  if (o.trim_from_s.has_value() != o.trim_to_s.has_value())
    return make_error(ErrorCode::kUsage, "--trim needs both FROM and TO");
  if (o.trim_from_s && !(*o.trim_from_s < *o.trim_to_s))
    return make_error(ErrorCode::kUsage, "--trim FROM must be less than TO");
  if (o.trim_from_s && *o.trim_from_s < 0) return make_error(ErrorCode::kUsage, "--trim FROM cannot be negative");
  return {};
}

}  // namespace

Result<RetimeReport> retime(Document& doc, const RetimeOptions& options) {
  ANIM_TRY(check_options(options));
  auto selected = select_animations(doc, options.animation);
  if (!selected) return selected.error();
  RetimeReport report;
  for (const int index : *selected) {
    const std::string where = pointer_to("animations", index);
    auto clip = read_clip(doc, index);
    if (!clip) return clip.error();
    if (options.trim_from_s) {
      // The range is clamped to the clip (with --anim all, clips differ in length), but time FROM
      // still becomes time 0, so a clip starting after FROM keeps its lead-in.
      const double from = std::max(*options.trim_from_s, static_cast<double>(clip->start_s()));
      const double to = std::min(*options.trim_to_s, static_cast<double>(clip->end_s()));
      if (!(from < to))
        return make_error(ErrorCode::kUsage,
                          "--trim range does not overlap the animation's keys (" + std::to_string(clip->start_s()) +
                              " s to " + std::to_string(clip->end_s()) + " s)",
                          where);
      auto trimmed = trim(*clip, from, to);
      if (!trimmed) return make_error(trimmed.error().code, trimmed.error().message, where);
      if (from > *options.trim_from_s) shift_time(*clip, from - *options.trim_from_s);
    }
    if (options.scale) scale_time(*clip, *options.scale);
    if (options.duration_s) {
      auto set = set_duration(*clip, *options.duration_s);
      if (!set) return make_error(set.error().code, set.error().message, where);
    }
    RetimeReport::Entry entry;
    entry.name = clip->name;
    entry.index = index;
    if (options.fps) {
      const ResampleError error = resample(*clip, *options.fps);
      entry.resampled = true;
      entry.max_vector_error = error.max_vector_error;
      entry.max_rotation_error_rad = error.max_rotation_error_rad;
    }
    // Extreme factors can overflow float times or merge keys; never write such a clip.
    for (const Track& track : clip->tracks)
      if (auto valid = validate_track(track); !valid)
        return make_error(ErrorCode::kUsage, "the retimed keys are not valid glTF: " + valid.error().message, where);
    entry.duration_s = clip->duration_s();
    write_clip(doc, index, *clip);
    report.animations.push_back(entry);
  }
  return report;
}

}  // namespace anim
