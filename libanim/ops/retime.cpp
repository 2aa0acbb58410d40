// The document-level retime: read each selected clip, apply the clip edits, write it back.
#include "libanim/ops/retime.h"

#include <algorithm>
#include <cmath>

#include "libanim/gltf/animation_io.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/retime.h"
#include "libanim/track/rotation_spacing.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

Result<void> check_positive(const std::optional<double>& v, const char* field) {
  if (v && !(std::isfinite(*v) && *v > 0))
    return usage_error(std::string("`") + field + "` must be a positive finite number, not " + std::to_string(*v));
  return {};
}

Result<void> check_options(const RetimeOptions& o) {
  ANIM_TRY(check_positive(o.scale, "scale"));
  ANIM_TRY(check_positive(o.duration_s, "duration_s"));
  ANIM_TRY(check_positive(o.fps, "fps"));
  if (o.scale && o.duration_s) return usage_error("`scale` and `duration_s` cannot be combined");
  if (o.trim_from_s.has_value() != o.trim_to_s.has_value())
    return usage_error("`trim_from_s` and `trim_to_s` go together");
  if (o.trim_from_s && !(*o.trim_from_s < *o.trim_to_s))
    return usage_error("`trim_from_s` must be less than `trim_to_s`");
  if (o.trim_from_s && *o.trim_from_s < 0) return usage_error("`trim_from_s` cannot be negative");
  return {};
}

// Extreme factors can overflow float times or merge keys; never resample or write such a clip.
Result<void> check_retimed(const Clip& clip, const std::string& where) {
  for (const Track& track : clip.tracks)
    if (auto valid = validate_track(track); !valid)
      return usage_error("the retimed keys are not valid glTF: " + valid.error().message, where);
  return {};
}

// Keeps [trim_from_s, trim_to_s] of the clip and starts it at 0 s. The range is clamped to the clip
// (with every animation selected, clips differ in length), but time FROM still becomes time 0, so
// a clip starting after FROM keeps its lead-in.
Result<void> trim_clip(Clip& clip, const RetimeOptions& options, const std::string& where) {
  const double from = std::max(*options.trim_from_s, static_cast<double>(clip.start_s()));
  const double to = std::min(*options.trim_to_s, static_cast<double>(clip.end_s()));
  if (!(from < to))
    return make_error(ErrorCode::kUsage,
                      "the range `trim_from_s` to `trim_to_s` does not overlap the animation's keys (" +
                          std::to_string(clip.start_s()) + " s to " + std::to_string(clip.end_s()) + " s)",
                      where);
  auto trimmed = trim(clip, from, to);
  if (!trimmed) return make_error(trimmed.error().code, trimmed.error().message, where);
  if (from > *options.trim_from_s) shift_time(clip, from - *options.trim_from_s);
  return {};
}

}  // namespace

namespace {

// Scales the clip's key times by `scale`.
Result<void> scale_clip(Clip& clip, double scale, const std::string& where) {
  // Key times are float32 in glTF: refuse a factor that takes the last key beyond that range
  // before scaling (the first key is not later than the last, and times are not negative).
  const double last = static_cast<double>(clip.end_s()) * scale;
  ANIM_TRY(check_float_time(last,
                            "`scale` " + format_quantity(scale) + " takes the last key (at " +
                                format_quantity(clip.end_s()) + " s) to " + format_quantity(last, 3) + " s, which",
                            ErrorCode::kUsage, where));
  scale_time(clip, scale);
  return {};
}

// Resamples the clip onto the `fps` grid, within the key budget (`total_keys` counts the keys of
// every selected animation so far), and records the resampling error in `entry`.
Result<void> resample_clip(Clip& clip, double fps, double input_duration, double& total_keys, const std::string& where,
                           RetimeReport::Entry& entry) {
  // Resampling starts from valid keys: extreme factors can merge them.
  ANIM_TRY(check_retimed(clip, where));
  // The grid is estimated before anything is allocated, per track and over every selected
  // animation. A clip that the input made too long for any grid of one key per second is the
  // input's fault (unsupported), else the options' (usage).
  const double duration = static_cast<double>(clip.end_s()) - clip.start_s();
  const double keys = resample_key_estimate(clip, fps);
  for (const Track& track : clip.tracks) total_keys += track.key_count() > 0 ? keys : 0.0;
  ANIM_TRY(check_key_budget(
      keys, total_keys, "`fps` " + format_quantity(fps) + " over " + format_quantity(duration) + " s",
      too_long_for_any_grid(duration) && too_long_for_any_grid(input_duration) ? ErrorCode::kUnsupported
                                                                               : ErrorCode::kUsage,
      where));
  auto error = resample(clip, fps);
  if (!error) return make_error(error.error().code, error.error().message, where);
  // The grid's rotation keys get slerp samples where neighbours turn more than kMaxKeyAngle_deg
  // (a low --fps), for players that lerp quaternion components (docs/players.md); the curve, and
  // so the error above, stays the same.
  ANIM_TRY_ASSIGN(entry.added_rotation_keys, space_rotation_keys(clip, "`fps` " + format_quantity(fps) + " over " +
                                                                           format_quantity(duration) + " s"));
  entry.resampled = true;
  entry.max_vector_error = error->max_vector_error;
  entry.max_rotation_error_rad = error->max_rotation_error_rad;
  return {};
}

}  // namespace

Result<RetimeReport> retime(Document& doc, const RetimeOptions& options) {
  ANIM_TRY(check_options(options));
  ANIM_TRY_ASSIGN(const std::vector<int> selected, select_animations(doc, options.animation));
  std::vector<bool> joints;  // the nodes whose tracks are edited (empty: every track)
  if (!options.joints.empty()) {
    ANIM_TRY_ASSIGN(auto matched, match_joints(doc, options.joints, "`joints`"));
    joints = std::move(matched);
  }
  RetimeReport report;
  double total_keys = 0;  // resampled keys over every selected animation so far
  for (const int index : selected) {
    const std::string where = pointer_to("animations", index);
    ANIM_TRY_ASSIGN(Clip whole, read_clip(doc, index));
    std::optional<Clip> part;  // with `joints`: their tracks, edited as one clip
    if (!joints.empty()) {
      part = select_channels(whole, joints);
      if (part->channels.empty()) continue;
    }
    Clip* clip = part ? &*part : &whole;
    const double input_duration = clip->duration_s();
    if (options.trim_from_s) ANIM_TRY(trim_clip(*clip, options, where));
    if (options.scale) ANIM_TRY(scale_clip(*clip, *options.scale, where));
    if (options.duration_s) {
      auto set = set_duration(*clip, *options.duration_s);
      if (!set) return make_error(set.error().code, set.error().message, where);
    }
    RetimeReport::Entry entry;
    entry.name = clip->name;
    entry.index = index;
    if (options.fps) ANIM_TRY(resample_clip(*clip, *options.fps, input_duration, total_keys, where, entry));
    ANIM_TRY(check_retimed(*clip, where));
    if (part) merge_channels(whole, *part, joints);
    entry.duration_s = whole.duration_s();
    write_clip(doc, index, whole);
    report.animations.push_back(entry);
  }
  if (!joints.empty() && report.animations.empty())
    return usage_error("no " + std::string(options.animation.empty() ? "animation" : "selected animation") +
                       " has a track on the nodes that `joints` matches");
  return report;
}

}  // namespace anim
