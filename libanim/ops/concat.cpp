// The document-level concat: gather every part's tracks per joint and path, join them, write one clip.
#include "libanim/ops/concat.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/rotation_spacing.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

// The value a node has when no animation moves it, as a track element of `width` floats.
std::vector<float> rest_value(const Document& doc, const NodeTree& tree, int node, TrackPath path, int width) {
  const Transform& t = tree.local[node];
  switch (path) {
    case TrackPath::kTranslation:
      return {t.translation.x, t.translation.y, t.translation.z};
    case TrackPath::kRotation:
      return {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
    case TrackPath::kScale:
      return {t.scale.x, t.scale.y, t.scale.z};
    default:
      break;
  }
  // Morph weights: the node's, else its mesh's, else zero (glTF's defaults).
  std::vector<float> w(static_cast<std::size_t>(width), 0.0f);
  const Json& n = doc.json["nodes"][node];
  const Json* source = nullptr;
  if (n.contains("weights") && n["weights"].is_array()) {
    source = &n["weights"];
  } else if (n.contains("mesh") && n["mesh"].is_number_integer()) {
    const auto mesh = n["mesh"].get<long long>();
    if (mesh >= 0 && static_cast<std::size_t>(mesh) < count_of(doc.json, "meshes")) {
      const Json& m = doc.json["meshes"][mesh];
      if (m.contains("weights") && m["weights"].is_array()) source = &m["weights"];
    }
  }
  if (source && source->size() == w.size())
    for (std::size_t i = 0; i < w.size(); ++i)
      if ((*source)[i].is_number()) w[i] = (*source)[i].get<float>();
  return w;
}

struct Part {
  Clip clip;
  std::string label;  // for messages
};

double key_count(const Clip& clip) {
  double keys = 0;
  for (const Track& t : clip.tracks) keys += static_cast<double>(t.key_count());
  return keys;
}

// Keys concat_tracks or interleave_tracks may write for one target, at most: each appended part
// adds a key at each end of its span, and a STEP track joined to a smoother one doubles its keys
// (see convert_interpolation).
double joined_key_estimate(const std::vector<Part>& parts, const std::vector<int>& channels) {
  bool all_step = true;
  for (std::size_t p = 0; p < parts.size(); ++p)
    if (channels[p] >= 0)
      all_step = all_step &&
                 parts[p].clip.tracks[parts[p].clip.channels[channels[p]].track].interpolation == Interpolation::kStep;
  double keys = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    keys += 2;
    if (channels[p] < 0) continue;
    const Track& t = parts[p].clip.tracks[parts[p].clip.channels[channels[p]].track];
    const double factor = t.interpolation == Interpolation::kStep && !all_step ? 2.0 : 1.0;
    keys += factor * static_cast<double>(t.key_count());
  }
  return keys;
}

// The result with `joints`: A's channels in A's order, those on the joints replaced by the joined
// tracks (`joined`: one channel per joint and path, in order of first appearance), the joined ones
// A lacks appended. In a new animation A's tracks lose their sources (they index A's samplers), so
// A's channels without a node, which need their source's JSON, are dropped with a warning.
Clip keep_unjoined(const Clip& a, Clip joined, const std::vector<bool>& joints, bool in_place,
                   const std::string& a_label, std::vector<Warning>& warnings) {
  Clip out;
  out.name = joined.name;
  std::map<std::pair<int, TrackPath>, std::size_t> joined_of;  // target -> channel of `joined`
  for (std::size_t c = 0; c < joined.channels.size(); ++c)
    joined_of.emplace(std::pair{joined.channels[c].node, joined.channels[c].path}, c);
  std::vector<bool> placed(joined.channels.size(), false);
  std::vector<int> copy_of(a.tracks.size(), -1);  // A's track -> its index in `out`
  auto add_joined = [&](std::size_t c) {
    placed[c] = true;
    Channel channel = joined.channels[c];
    out.tracks.push_back(std::move(joined.tracks[channel.track]));
    channel.track = static_cast<int>(out.tracks.size() - 1);
    out.channels.push_back(channel);
  };
  bool warned = false;
  for (const Channel& ch : a.channels) {
    const bool on_joint = ch.node >= 0 && static_cast<std::size_t>(ch.node) < joints.size() && joints[ch.node];
    if (on_joint) {
      const auto it = joined_of.find({ch.node, ch.path});
      if (it != joined_of.end() && !placed[it->second]) add_joined(it->second);
      continue;
    }
    if (!in_place && (ch.node < 0 || ch.path == TrackPath::kPointer || ch.path == TrackPath::kOther)) {
      if (!warned)
        warnings.push_back(
            make_warning("animation " + a_label +
                         ": a channel without a joint (KHR_animation_pointer) is not copied into the new animation"));
      warned = true;
      continue;
    }
    int& copy = copy_of[ch.track];
    if (copy < 0) {
      copy = static_cast<int>(out.tracks.size());
      out.tracks.push_back(a.tracks[ch.track]);
      if (!in_place) out.tracks.back().source = -1;
    }
    out.channels.push_back({copy, ch.node, ch.path, in_place ? ch.source : -1});
  }
  for (std::size_t c = 0; c < joined.channels.size(); ++c)
    if (!placed[c]) add_joined(c);
  return out;
}

Result<void> check_options(const ConcatOptions& options) {
  if (options.then.empty()) return usage_error("nothing to concatenate: give `then` B or `then_file` FILE[:ANIM]");
  if (!std::isfinite(options.gap_s) || options.gap_s < 0)
    return usage_error("`gap_s` must be a finite number of seconds >= 0");
  if (options.mode == ConcatMode::kInterleave && options.gap_s != 0)
    return usage_error("`gap_s` applies to appending in time, not to `interleave`");
  return {};
}

// The parts A, B, C... as read (with `joints`: their tracks on those joints), and A whole.
struct Parts {
  std::vector<Part> parts;
  Clip a_whole;  // with `joints`: A as read, for the tracks that are not joined
};

Result<Parts> read_parts(const Document& doc, const ConcatOptions& options, int a_index,
                         const std::vector<bool>& joints, std::vector<Warning>& warnings) {
  Parts out;
  double part_keys = 0;  // keys held by the parts so far: repeating a part must not copy without bound
  ANIM_TRY_ASSIGN(Clip a, read_clip(doc, a_index));
  part_keys += key_count(a);
  if (!joints.empty()) {
    out.a_whole = std::move(a);
    a = select_channels(out.a_whole, joints);
  }
  out.parts.push_back({std::move(a), animation_label(doc, a_index)});
  for (const AnimationSource& source : options.then) {
    auto clip = read_source_clip(doc, source, source.document ? "`then_file` " + source.label : "`then`", warnings);
    if (!clip) return clip.error();
    part_keys += key_count(clip->first);
    ANIM_TRY(check_key_budget(
        0, part_keys, std::to_string(out.parts.size() + 1) + " parts (" + format_quantity(part_keys, 3) + " keys)",
        ErrorCode::kUsage));
    Part part{joints.empty() ? std::move(clip->first) : select_channels(clip->first, joints), ""};
    if (!source.document) {
      part.label = animation_label(doc, clip->second);
      for (Track& t : part.clip.tracks) t.source = -1;
      for (Channel& c : part.clip.channels) c.source = -1;
    } else {
      part.label = source.label + " " + animation_label(*source.document, clip->second);
    }
    out.parts.push_back(std::move(part));
  }
  return out;
}

// Every (node, path) in order of first appearance, with each part's channel on it (-1: none).
using Target = std::pair<int, TrackPath>;
struct Targets {
  std::vector<Target> order;
  std::map<Target, std::vector<int>> channel_of;
};

// The parts' targets. Channels without a joint are A's, kept in `out` when A is replaced, and dropped
// with a warning otherwise.
Targets gather_targets(const std::vector<Part>& parts, bool in_place, Clip& out, std::vector<Warning>& warnings) {
  Targets targets;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const Clip& clip = parts[p].clip;
    for (std::size_t c = 0; c < clip.channels.size(); ++c) {
      const Channel& ch = clip.channels[c];
      if (ch.node < 0 || ch.path == TrackPath::kPointer || ch.path == TrackPath::kOther) {
        if (p == 0 && in_place) {
          out.tracks.push_back(clip.tracks[ch.track]);
          out.channels.push_back({static_cast<int>(out.tracks.size() - 1), ch.node, ch.path, ch.source});
        } else {
          warnings.push_back(make_warning("animation " + parts[p].label +
                                          ": a channel without a joint (KHR_animation_pointer) is not concatenated"));
        }
        continue;
      }
      const Target key{ch.node, ch.path};
      auto [it, inserted] = targets.channel_of.try_emplace(key, std::vector<int>(parts.size(), -1));
      if (inserted) targets.order.push_back(key);
      if (it->second[p] < 0) it->second[p] = static_cast<int>(c);
    }
  }
  return targets;
}

// Spans of the parts on the result's timeline, and the shift of each part's keys (kAppend).
struct Timeline {
  std::vector<double> shift, start, end;
};

Timeline part_spans(const std::vector<Part>& parts, const ConcatOptions& options) {
  Timeline line{std::vector<double>(parts.size(), 0.0), std::vector<double>(parts.size()),
                std::vector<double>(parts.size())};
  line.start[0] = parts[0].clip.start_s();
  line.end[0] = parts[0].clip.end_s();
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const Clip& clip = parts[p].clip;
    line.start[p] = options.mode == ConcatMode::kAppend ? line.end[p - 1] + options.gap_s : clip.start_s();
    line.shift[p] = options.mode == ConcatMode::kAppend ? line.start[p] - clip.start_s() : 0.0;
    line.end[p] = line.start[p] + (static_cast<double>(clip.end_s()) - clip.start_s());
  }
  return line;
}

// glTF key times are float32: spans beyond that range, or shifts so large that float32 cannot tell
// a part's keys apart (which would merge them silently), are refused before anything is joined.
Result<void> check_times(const std::vector<Part>& parts, const Timeline& line, const ConcatOptions& options,
                         const std::string& where) {
  // The input is to blame when its own durations (without the gaps) already overflow.
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const bool input = !std::isfinite(line.end[p] - options.gap_s * static_cast<double>(p)) ||
                       std::fabs(line.end[p] - options.gap_s * static_cast<double>(p)) >
                           static_cast<double>(std::numeric_limits<float>::max());
    ANIM_TRY(check_float_time(line.end[p],
                              "the end of part " + std::to_string(p + 1) + " (" + parts[p].label + ") at " +
                                  format_quantity(line.end[p], 3) + " s" +
                                  (input ? "" : " (with `gap_s` " + format_quantity(options.gap_s) + " s)"),
                              input ? ErrorCode::kUnsupported : ErrorCode::kUsage, input ? where : std::string()));
  }
  for (std::size_t p = 1; p < parts.size(); ++p) {
    if (line.shift[p] == 0.0) continue;
    for (const Track& t : parts[p].clip.tracks)
      for (std::size_t k = 1; k < t.key_count(); ++k)
        if (!(static_cast<float>(t.times[k] + line.shift[p]) > static_cast<float>(t.times[k - 1] + line.shift[p])))
          return make_error(options.gap_s > 0 ? ErrorCode::kUsage : ErrorCode::kUnsupported,
                            "part " + std::to_string(p + 1) + " (" + parts[p].label + ") starts at " +
                                format_quantity(line.start[p], 3) +
                                " s, where float32 key times cannot keep its keys " + format_quantity(t.times[k - 1]) +
                                " s and " + format_quantity(t.times[k]) + " s apart",
                            options.gap_s > 0 ? std::string() : where);
  }
  return {};
}

// The keys every target will have, estimated before any is joined.
Result<void> check_joined_keys(const std::vector<Part>& parts, const Targets& targets) {
  double total_keys = 0;
  double most_keys = 0;
  for (const Target& target : targets.order) {
    const double keys = joined_key_estimate(parts, targets.channel_of.at(target));
    total_keys += keys;
    most_keys = std::max(most_keys, keys);
  }
  return check_key_budget(most_keys, total_keys,
                          "joining " + std::to_string(parts.size()) + " parts on " +
                              std::to_string(targets.order.size()) + (targets.order.size() == 1 ? " track" : " tracks"),
                          ErrorCode::kUsage);
}

// One target's joined track: the parts' tracks appended in time (the seams spaced for players that
// lerp) or interleaved. kBadInput when its weights tracks differ in width.
Result<Track> join_target(const Document& doc, const NodeTree& tree, const std::vector<Part>& parts,
                          const Timeline& line, const ConcatOptions& options, const Target& target,
                          const std::vector<int>& channels) {
  const auto track_of = [&](std::size_t p) -> const Track& {
    return parts[p].clip.tracks[parts[p].clip.channels[channels[p]].track];
  };
  const Track* any = nullptr;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (channels[p] < 0) continue;
    const Track& t = track_of(p);
    if (any && any->width != t.width)
      return make_error(ErrorCode::kBadInput,
                        "node " + pointer_to("nodes", target.first) + " has weights tracks of " +
                            std::to_string(any->width) + " and " + std::to_string(t.width) + " targets in animation " +
                            parts[p].label,
                        pointer_to("nodes", target.first));
    if (!any) any = &t;
  }
  Track joined;
  if (options.mode == ConcatMode::kAppend) {
    std::vector<TrackPiece> pieces;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      TrackPiece piece;
      if (channels[p] >= 0) piece.track = &track_of(p);
      piece.shift_s = line.shift[p];
      piece.start_s = line.start[p];
      piece.end_s = line.end[p];
      pieces.push_back(piece);
    }
    joined = concat_tracks(pieces, rest_value(doc, tree, target.first, target.second, any->width), any->kind);
    // The seams (one part's end to the next one's start, across the gap) are the intervals this
    // mode makes: slerp samples where one turns more than kMaxKeyAngle_deg, for players that lerp
    // quaternion components (docs/players.md). The parts' own intervals stay as they were.
    std::vector<TimeSpan> seams;
    for (std::size_t p = 0; p + 1 < parts.size(); ++p) seams.push_back({line.end[p], line.start[p + 1]});
    ANIM_TRY(space_rotation_keys(joined, seams, "the seams of node " + pointer_to("nodes", target.first)));
  } else {
    std::vector<const Track*> tracks;
    for (std::size_t p = 0; p < parts.size(); ++p)
      if (channels[p] >= 0) tracks.push_back(&track_of(p));
    joined = interleave_tracks(tracks, options.prefer);
    // Interleaved keys neighbour keys of other parts: every interval is one this mode makes.
    ANIM_TRY(space_rotation_keys(joined, "the interleaved keys of node " + pointer_to("nodes", target.first)));
  }
  return joined;
}

}  // namespace

Result<ConcatReport> concat(Document& doc, const ConcatOptions& options) {
  ANIM_TRY(check_options(options));
  ConcatReport report;
  ANIM_TRY_ASSIGN(const int a_index, resolve_animation(doc, options.animation, "`animation`"));
  const bool in_place = options.name.empty();
  std::vector<bool> joints;  // the nodes whose tracks are joined (empty: every track)
  if (!options.joints.empty()) {
    ANIM_TRY_ASSIGN(auto matched, match_joints(doc, options.joints, "`joints`"));
    joints = std::move(matched);
  }
  ANIM_TRY_ASSIGN(Parts read, read_parts(doc, options, a_index, joints, report.warnings));
  const std::vector<Part>& parts = read.parts;
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  Clip out;
  out.name = in_place ? parts[0].clip.name : options.name;
  const Targets targets = gather_targets(parts, in_place, out, report.warnings);
  const Timeline line = part_spans(parts, options);
  const std::string where = in_place ? pointer_to("animations", a_index) : "/animations";
  ANIM_TRY(check_times(parts, line, options, where));
  ANIM_TRY(check_joined_keys(parts, targets));
  for (const Target& target : targets.order) {
    const std::vector<int>& channels = targets.channel_of.at(target);
    ANIM_TRY_ASSIGN(Track joined, join_target(doc, tree, parts, line, options, target, channels));
    Channel channel{static_cast<int>(out.tracks.size()), target.first, target.second, -1};
    joined.source = -1;
    if (in_place && channels[0] >= 0) {
      // Keep the JSON (extras, extensions) of A's sampler and channel.
      channel.source = parts[0].clip.channels[channels[0]].source;
      joined.source = parts[0].clip.tracks[parts[0].clip.channels[channels[0]].track].source;
    }
    if (auto valid = validate_track(joined); !valid)
      return make_error(ErrorCode::kUsage,
                        "the joined keys of node " + pointer_to("nodes", target.first) + " are not valid glTF (" +
                            valid.error().message + "); is the gap of " + format_seconds(options.gap_s) + " too large?",
                        where);
    out.tracks.push_back(std::move(joined));
    out.channels.push_back(channel);
  }
  if (!joints.empty()) {
    if (out.channels.empty()) return usage_error("no part has a track on the nodes that `joints` matches", where);
    out = keep_unjoined(read.a_whole, std::move(out), joints, in_place, parts[0].label, report.warnings);
  }
  if (out.channels.empty()) return bad_input_error("the animations have no channels to concatenate", where);
  if (in_place) {
    write_clip(doc, a_index, out);
    report.animation = a_index;
  } else {
    report.animation = append_clip(doc, out);
  }
  write_play_info(doc, report.animation, options.play.value_or(PlayInfo{}));
  report.duration_s = out.duration_s();
  return report;
}

}  // namespace anim
