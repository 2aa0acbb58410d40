// The document-level cut: trim copies of the take into named clips, and the loop search and close.
#include "libanim/ops/clip.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/object_refs.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/ops/common.h"
#include "libanim/sample/loop_match.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/mirror.h"
#include "libanim/track/retime.h"
#include "libanim/track/rotation_spacing.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

// A number in a clip spec: decimal only (no hex, inf or nan), finite.
std::optional<double> parse_seconds(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789.-+eE") != std::string::npos) return std::nullopt;
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double value = 0;
  in >> value;
  if (!in || in.peek() != std::char_traits<char>::eof() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

Result<PlayMode> parse_mode(const std::string& text, const std::string& option) {
  const auto mode = parse_play_mode(text);
  if (!mode) return usage_error(option + ": the mode must be cycle or action, not '" + text + "'");
  return *mode;
}

Result<ClipSpec> spec_from_fields(const std::string& name, const std::string& from, const std::string& to,
                                  const std::string* mode, const std::string& option) {
  ClipSpec spec;
  spec.name = name;
  if (spec.name.empty()) return usage_error(option + ": the clip has no name");
  const auto from_s = parse_seconds(from);
  if (!from_s) return usage_error(option + ": FROM must be a finite number of seconds, not '" + from + "'");
  const auto to_s = parse_seconds(to);
  if (!to_s) return usage_error(option + ": TO must be a finite number of seconds, not '" + to + "'");
  spec.from_s = *from_s;
  spec.to_s = *to_s;
  if (mode) {
    ANIM_TRY_ASSIGN(spec.mode, parse_mode(*mode, option));
  }
  return spec;
}

std::string range_text(const ClipSpec& spec) {
  return "'" + spec.name + "' (" + format_seconds(spec.from_s) + " to " + format_seconds(spec.to_s) + ")";
}

// The range must be a non-empty part of the take's keys; times compared as the float key times are.
Result<void> check_range(const ClipSpec& spec, const Clip& take, const std::string& field, const std::string& where) {
  if (!(spec.from_s < spec.to_s))
    return usage_error("`" + field + "` " + range_text(spec) + " is empty: FROM must be less than TO", where);
  const float from = static_cast<float>(spec.from_s), to = static_cast<float>(spec.to_s);
  if (from < take.start_s() || to > take.end_s())
    return usage_error("`" + field + "` " + range_text(spec) + " is outside the take (" +
                           format_seconds(take.start_s()) + " to " + format_seconds(take.end_s()) + ")",
                       where);
  if (!(from < to))
    return usage_error("`" + field + "` " + range_text(spec) + " is shorter than float key times can tell", where);
  return {};
}

// The take trimmed to the spec's range, starting at 0 s; sources kept so write_clip keeps each
// sampler's and channel's other properties (pointer targets, extras).
Result<Clip> cut(const Clip& take, const ClipSpec& spec, const std::string& where) {
  Clip clip = take;
  clip.name = spec.name;
  auto done = trim(clip, spec.from_s, spec.to_s);
  if (!done) return make_error(done.error().code, done.error().message, where);
  return clip;
}

// Appends a copy of the take's animation object (its extras and channel targets) and writes the clip into it.
int append_cut(Document& doc, int take, const Clip& clip, PlayMode mode) {
  Json copy = doc.json["animations"][take];
  doc.json["animations"].push_back(std::move(copy));
  const int index = static_cast<int>(doc.json["animations"].size() - 1);
  write_clip(doc, index, clip);
  write_play_info(doc, index, PlayInfo{mode, default_weight(mode)});
  return index;
}

struct LoopCut {
  Clip clip;
  ClipReport::Loop loop;
};

// Samples the take on the search grid, finds the best pair of frames and closes the cycle between them.
Result<LoopCut> find_and_close_loop(const Document& doc, const NodeTree& tree, const Clip& take,
                                    const ClipOptions& options, const std::string& where) {
  const ClipSpec& spec = *options.find_loop;
  const double step_s = 1.0 / options.loop_fps;
  const double span_s = spec.to_s - spec.from_s;
  ANIM_TRY_ASSIGN(const std::size_t frames, bounded_grid_keys(span_s, options.loop_fps,
                                                              "`loop_fps` " + format_quantity(options.loop_fps) +
                                                                  " over " + format_quantity(span_s) + " s",
                                                              ErrorCode::kUsage, where));
  const double min_frames = std::ceil(options.min_loop_s * options.loop_fps - 1e-9);
  if (static_cast<double>(frames) < min_frames + 2)
    return usage_error("`find_loop` " + range_text(spec) + " is too short to hold a cycle of at least `min_loop_s` " +
                           format_seconds(options.min_loop_s) + " and the frame after it",
                       where);
  const double pairs = static_cast<double>(frames) * static_cast<double>(frames) / 2.0;
  if (pairs > kMaxLoopPairs)
    return usage_error("`find_loop` over " + format_quantity(span_s) + " s at `loop_fps` " +
                           format_quantity(options.loop_fps) + " would compare " + format_quantity(pairs, 3) +
                           " pairs of poses; at most " + format_quantity(kMaxLoopPairs) + " (kMaxLoopPairs)",
                       where);
  const int hips = clip_hips(tree, take);
  if (hips < 0) return usage_error("`find_loop`: the take moves no node by translation, so it has no hips", where);
  ScenePoser poser(tree, take);
  const std::vector<int>& joints = poser.moving();
  std::vector<PoseFeatures> features;
  features.reserve(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    const ScenePose& scene = poser.at(static_cast<float>(spec.from_s + static_cast<double>(f) * step_s));
    const glm::vec3 origin(scene.world[hips][3]);
    PoseFeatures frame;
    frame.reserve(joints.size());
    for (const int j : joints) frame.push_back(glm::vec3(scene.world[j][3]) - origin);
    features.push_back(std::move(frame));
  }
  const double size = model_size(doc, tree);
  const LoopMatch match = find_loop(features, static_cast<std::size_t>(min_frames), 1e-6 * size);
  LoopCut out;
  out.loop.from_s = spec.from_s + static_cast<double>(match.from) * step_s;
  out.loop.to_s = spec.from_s + static_cast<double>(match.to) * step_s;
  out.loop.period_s = out.loop.to_s - out.loop.from_s;
  out.loop.seam_distance = match.distance;
  // The cycle plays [from, to - step] of the take, then blends back to its first pose over one step.
  ClipSpec kept = spec;
  kept.from_s = out.loop.from_s;
  kept.to_s = out.loop.to_s - step_s;
  ANIM_TRY_ASSIGN(out.clip, cut(take, kept, where));
  // The cycle's end before its closing step: the cut's last key (float rounding can put it an ulp
  // past the difference of the two cut times).
  const float end_s = std::max(static_cast<float>(kept.to_s - kept.from_s), out.clip.end_s());
  // The hips' travel over one cycle, along the ground: their closing key arrives there, not back home.
  Pose pose = rest_pose(tree);
  apply_clip(take, static_cast<float>(out.loop.from_s), pose);
  const glm::vec3 start = pose.local[hips].translation;
  const glm::vec3 up = up_in_parent_frame(tree, pose, hips);
  apply_clip(take, static_cast<float>(out.loop.to_s), pose);
  glm::vec3 travel = pose.local[hips].translation - start;
  travel -= glm::dot(travel, up) * up;
  std::vector<TimeSpan> seam = {{static_cast<double>(end_s), static_cast<double>(end_s) + step_s}};
  for (Track& track : out.clip.tracks) {
    if (track.key_count() < 2) continue;
    close_cycle(track, end_s, step_s);
    ANIM_TRY(space_rotation_keys(track, seam, "`find_loop`"));
  }
  for (const Channel& c : out.clip.channels) {
    if (c.node != hips || c.path != TrackPath::kTranslation) continue;
    Track& track = out.clip.tracks[static_cast<std::size_t>(c.track)];
    if (track.key_count() < 2) continue;
    const std::size_t last = track.key_count() - 1;
    float* value = track.values.data() + last * track.stride() +
                   (track.interpolation == Interpolation::kCubicSpline ? track.width : 0);
    for (int k = 0; k < 3; ++k) value[k] += travel[k];
  }
  for (const Track& track : out.clip.tracks)
    if (auto valid = validate_track(track); !valid)
      return internal_error("the closed loop's keys are not valid: " + valid.error().message, where);
  return out;
}

}  // namespace

Result<ClipSpec> parse_clip_spec(const std::string& text, const std::string& option) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos)
    return usage_error(option + ": expected NAME=FROM:TO[,cycle|action], not '" + text + "'");
  const std::string name = text.substr(0, eq);
  std::string rest = text.substr(eq + 1);
  std::optional<std::string> mode;
  if (const auto comma = rest.find(','); comma != std::string::npos) {
    mode = rest.substr(comma + 1);
    rest = rest.substr(0, comma);
  }
  const auto colon = rest.find(':');
  if (colon == std::string::npos)
    return usage_error(option + ": expected NAME=FROM:TO[,cycle|action], not '" + text + "'");
  return spec_from_fields(name, rest.substr(0, colon), rest.substr(colon + 1), mode ? &*mode : nullptr, option);
}

Result<std::vector<ClipSpec>> parse_clip_list(const std::string& text) {
  std::vector<ClipSpec> specs;
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    if (trimmed(line).empty()) continue;
    std::vector<std::string> fields;
    std::size_t at = 0;
    while (true) {
      const auto comma = line.find(',', at);
      fields.push_back(trimmed(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at)));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    const std::string where = "line " + std::to_string(number);
    const bool header = first && fields.size() >= 2 && !parse_seconds(fields[1]);
    first = false;
    if (header) continue;
    if (fields.size() < 3 || fields.size() > 4)
      return usage_error(where + ": expected name,from,to[,mode], not '" + trimmed(line) + "'");
    ANIM_TRY_ASSIGN(ClipSpec spec, spec_from_fields(fields[0], fields[1], fields[2],
                                                    fields.size() == 4 ? &fields[3] : nullptr, where));
    specs.push_back(std::move(spec));
  }
  return specs;
}

Result<ClipReport> cut_clips(Document& doc, const ClipOptions& options) {
  if (options.clips.empty() && !options.find_loop) return usage_error("nothing to cut: give `clips` or `find_loop`");
  if (!(std::isfinite(options.loop_fps) && options.loop_fps > 0))
    return usage_error("`loop_fps` must be a positive finite number, not " + format_quantity(options.loop_fps));
  if (!(std::isfinite(options.min_loop_s) && options.min_loop_s > 0))
    return usage_error("`min_loop_s` must be a positive finite number of seconds, not " +
                       format_quantity(options.min_loop_s));
  ANIM_TRY_ASSIGN(const int take_index, resolve_animation(doc, options.animation, "`animation`"));
  const std::string where = pointer_to("animations", static_cast<std::size_t>(take_index));
  ANIM_TRY_ASSIGN(const Clip take, read_clip(doc, take_index));
  std::vector<ClipSpec> all = options.clips;
  if (options.find_loop) all.push_back(*options.find_loop);
  // Names: each once, and none an animation the output keeps.
  std::set<std::string> names;
  const std::size_t animations = count_of(doc.json, "animations");
  for (std::size_t a = 0; a < animations; ++a)
    if (static_cast<int>(a) != take_index || options.keep_take)
      names.insert(doc.json["animations"][a].value("name", std::string()));
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string field = options.find_loop && i + 1 == all.size() ? "find_loop" : "clips";
    if (all[i].name.empty()) return usage_error("`" + field + "`: a clip has no name");
    if (!names.insert(all[i].name).second)
      return usage_error("`" + field + "`: the name '" + all[i].name + "' is used twice", where);
    ANIM_TRY(check_range(all[i], take, field, where));
  }
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  ClipReport report;
  // Everything is computed before the document changes, so a refusal leaves it as it was.
  std::vector<Clip> cuts;
  for (const ClipSpec& spec : options.clips) {
    ANIM_TRY_ASSIGN(Clip clip, cut(take, spec, where));
    cuts.push_back(std::move(clip));
  }
  std::optional<LoopCut> loop;
  if (options.find_loop) {
    ANIM_TRY_ASSIGN(LoopCut found, find_and_close_loop(doc, tree, take, options, where));
    loop = std::move(found);
  }
  const int removed = options.keep_take ? -1 : take_index;
  auto output_index = [&](int index) { return removed >= 0 && index > removed ? index - 1 : index; };
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    const ClipSpec& spec = options.clips[i];
    const int index = append_cut(doc, take_index, cuts[i], spec.mode);
    report.clips.push_back({spec.name, output_index(index), spec.from_s, spec.to_s, spec.mode});
  }
  if (loop) {
    const int index = append_cut(doc, take_index, loop->clip, PlayMode::kCycle);
    report.clips.push_back(
        {options.find_loop->name, output_index(index), loop->loop.from_s, loop->loop.to_s, PlayMode::kCycle});
    report.loop = loop->loop;
  }
  if (removed >= 0) {
    std::vector<bool> drop(count_of(doc.json, "animations"), false);
    drop[static_cast<std::size_t>(removed)] = true;
    ANIM_TRY(remove_objects(doc.json, ObjectKind::kAnimation, drop));
  }
  return report;
}

}  // namespace anim
