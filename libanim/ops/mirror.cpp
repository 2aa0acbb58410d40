// The document-level mirror: time mirroring and closing of selected tracks, and left/right mirroring.
#include "libanim/ops/mirror.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "libanim/track/concat.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/mirror.h"
#include "libanim/track/rotation_spacing.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

bool is_pose_path(TrackPath p) {
  return p == TrackPath::kTranslation || p == TrackPath::kRotation || p == TrackPath::kScale ||
         p == TrackPath::kWeights;
}

// A new animation cannot carry channels whose target lives only in the old channel's JSON.
void drop_nodeless_channels(Clip& clip, std::vector<Warning>& warnings) {
  std::vector<Channel> kept;
  for (const Channel& c : clip.channels)
    if (c.node >= 0) kept.push_back(c);
  if (kept.size() != clip.channels.size())
    warnings.push_back(
        make_warning("channels without a node (KHR_animation_pointer) are left out of the new animation"));
  clip.channels = std::move(kept);
  for (Track& t : clip.tracks) t.source = -1;
  for (Channel& c : clip.channels) c.source = -1;
}

Result<void> validate_all(const Clip& clip, const std::string& where) {
  for (const Track& t : clip.tracks)
    if (auto valid = validate_track(t); !valid)
      return make_error(ErrorCode::kUsage, "the new keys are not valid glTF: " + valid.error().message, where);
  return {};
}

Result<MirrorReport> mirror_in_time(Document& doc, const MirrorOptions& options, int index, Clip clip) {
  MirrorReport report;
  const std::string where = pointer_to("animations", index);
  if (!options.name.empty()) drop_nodeless_channels(clip, report.warnings);
  if (options.mode == MirrorMode::kTime && !(clip.end_s() > clip.start_s()))
    return make_error(ErrorCode::kBadInput,
                      "animation " + animation_label(doc, index) +
                          " has a single key time (zero duration): there is nothing to mirror",
                      where);
  std::vector<bool> wanted;
  if (!options.joints.empty()) {
    auto m = match_joints(doc, options.joints, "`joints`");
    if (!m) return m.error();
    wanted = std::move(*m);
  }
  auto selected = [&](const Channel& c) { return wanted.empty() || (c.node >= 0 && wanted[c.node]); };
  // A sampler shared by selected and unselected channels: the selected ones get their own copy.
  std::map<int, int> copy_of;
  std::set<int> edit;
  std::vector<bool> used_unselected(clip.tracks.size(), false);  // one pass: no scan per channel
  for (const Channel& c : clip.channels)
    if (!selected(c) && c.track >= 0) used_unselected[c.track] = true;
  for (Channel& c : clip.channels) {
    if (!selected(c)) continue;
    if (used_unselected[c.track]) {
      auto [it, inserted] = copy_of.try_emplace(c.track, static_cast<int>(clip.tracks.size()));
      if (inserted) {
        Track t = clip.tracks[c.track];
        t.source = -1;
        clip.tracks.push_back(std::move(t));
      }
      c.track = it->second;
    }
    edit.insert(c.track);
  }
  if (edit.empty())
    return make_error(ErrorCode::kUsage,
                      "animation " + animation_label(doc, index) + " has no track on the joints `joints` names", where);
  const float end = clip.end_s();
  // The new key times must stay float32 (mirror_time's and close_cycle's preconditions): the input's
  // own times are to blame for a time mirror, the option for a closing gap.
  if (options.mode == MirrorMode::kTime)
    ANIM_TRY(check_float_time(2.0 * end - clip.start_s(), "the mirrored end (twice the animation's end)",
                              ErrorCode::kUnsupported, where));
  else
    ANIM_TRY(check_float_time(double{end} + options.close_s,
                              "`close_s` " + format_seconds(options.close_s) + " after the end", ErrorCode::kUsage,
                              where));
  for (const int t : edit) {
    if (options.mode == MirrorMode::kTime) {
      mirror_time(clip.tracks[t], end);
    } else {
      close_cycle(clip.tracks[t], end, options.close_s);
      // The closing interval is the one this mode makes: slerp samples where it turns more than
      // kMaxKeyAngle_deg, for players that lerp quaternion components (docs/players.md). The
      // intervals before D are the input's, kept as they were.
      const TimeSpan closing[] = {{end, double{end} + options.close_s}};
      ANIM_TRY(space_rotation_keys(clip.tracks[t], closing, "`close_s` " + format_seconds(options.close_s)));
    }
  }
  ANIM_TRY(validate_all(clip, where));
  report.tracks = static_cast<int>(edit.size());
  if (options.name.empty()) {
    write_clip(doc, index, clip);
    report.animation = index;
  } else {
    clip.name = options.name;
    report.animation = append_clip(doc, clip);
  }
  write_play_info(doc, report.animation, options.play.value_or(PlayInfo{PlayMode::kCycle, 1.0}));
  report.duration_s = clip.duration_s();
  return report;
}

std::vector<float> value_of(const Transform& t, TrackPath path) {
  switch (path) {
    case TrackPath::kTranslation:
      return {t.translation.x, t.translation.y, t.translation.z};
    case TrackPath::kRotation:
      return {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
    default:
      return {t.scale.x, t.scale.y, t.scale.z};
  }
}

// The partners of every node: by structure, then names (pair rules with '*' are name conventions;
// a plain A=B pairs two nodes outright), with the input it was found from.
struct MirrorPairing {
  PairingInput input;
  Pairing pairing;
};

Result<MirrorPairing> pair_for_mirror(const Document& doc, const MirrorOptions& options, const NodeTree& tree,
                                      const std::vector<glm::mat4>& world,
                                      const std::function<std::string(int)>& label) {
  const std::size_t nodes = tree.parents.size();
  std::vector<std::string> names(nodes);
  for (std::size_t n = 0; n < nodes; ++n) names[n] = node_name(doc, static_cast<int>(n));
  MirrorPairing out;
  std::vector<PairRule> rules;
  for (const PairRule& rule : options.pairs) {
    if (rule.left.find('*') != std::string::npos) {
      rules.push_back(rule);
      continue;
    }
    ANIM_TRY_ASSIGN(const int a, find_node(doc, rule.left, "`pairs`"));
    ANIM_TRY_ASSIGN(const int b, find_node(doc, rule.right, "`pairs`"));
    out.input.forced.emplace_back(a, b);
  }
  if (rules.empty()) rules = default_pair_rules();
  out.input.parents = tree.parents;
  out.input.by_name = pair_by_name(names, rules);
  out.input.plane = options.plane;
  for (std::size_t n = 0; n < nodes; ++n) out.input.rest_position.emplace_back(world[n][3]);
  ANIM_TRY_ASSIGN(out.pairing, pair_joints(out.input, label));
  return out;
}

// Name pairs the skeleton rejects: one warning per pair it gave other partners, one per reason for
// the pairs it gave none (a wrong `plane` rejects every pair for one reason).
void warn_name_overrides(const Pairing& pairing, const std::function<std::string(int)>& label,
                         std::vector<Warning>& warnings) {
  const std::vector<int>& pair = pairing.pair;
  std::map<std::string, std::vector<std::string>> unpaired;
  for (const auto& o : pairing.name_overrides) {
    if (!o.why.empty()) {
      unpaired[o.why].push_back(label(o.node) + " with " + label(o.by_name));
      continue;
    }
    warnings.push_back(make_warning(
        "the names pair " + label(o.node) + " with " + label(o.by_name) + ", but the skeleton pairs " + label(o.node) +
        " with " + label(pair[o.node]) + " and " + label(o.by_name) + " with " + label(pair[o.by_name]) +
        " (parents, bone lengths and rest offsets): the skeleton's pairing is used; `pairs` A=B overrides it"));
  }
  for (const auto& [why, pairs] : unpaired) {
    std::string listed;
    for (std::size_t k = 0; k < pairs.size() && k < 3; ++k) listed += (k ? ", " : "") + pairs[k];
    if (pairs.size() > 3) listed += " and " + std::to_string(pairs.size() - 3) + " more";
    warnings.push_back(
        make_warning("the names pair " + listed + ", but " + why +
                     ": the skeleton gives them no partner, so they mirror onto themselves; `pairs` A=B pairs them"));
  }
}

// The mirrored clip: every selected joint plays its partner's motion reflected (channels of other
// joints and paths kept), and a joint whose partner moves on a path it does not gets that motion.
// Counts the tracks written and collects the joints they animate.
Clip mirror_tracks(const MirrorOptions& options, const NodeTree& tree, const std::vector<glm::mat4>& world,
                   const std::vector<int>& pair, const std::vector<bool>& wanted, const Clip& clip, bool in_place,
                   MirrorReport& report, std::set<int>& animated) {
  const std::size_t nodes = tree.parents.size();
  std::vector<glm::quat> world_rotation(nodes);
  for (std::size_t n = 0; n < nodes; ++n) world_rotation[n] = glm::normalize(from_matrix(world[n]).rotation);
  using Target = std::pair<int, TrackPath>;
  std::map<Target, int> channel_on;
  for (std::size_t c = 0; c < clip.channels.size(); ++c) {
    const Channel& ch = clip.channels[c];
    if (ch.node >= 0 && is_pose_path(ch.path)) channel_on.try_emplace({ch.node, ch.path}, static_cast<int>(c));
  }
  // What joint `node` plays on `path` in the mirrored animation.
  auto mirrored = [&](int node, TrackPath path, int own_channel) -> Track {
    const int partner = pair[node];
    const JointMirror m = joint_mirror(tree.parents, world_rotation, pair, options.plane, node);
    auto it = channel_on.find({partner, path});
    Track t;
    if (it != channel_on.end()) {
      t = clip.tracks[clip.channels[it->second].track];
      mirror_track_values(m, path, t);
    } else if (path == TrackPath::kWeights) {
      t = clip.tracks[clip.channels[own_channel].track];  // morph targets are not spatial: kept
    } else {
      t = constant_track(value_of(mirror_local(m, tree.local[partner]), path), clip.start_s(),
                         path == TrackPath::kRotation ? ValueKind::kQuaternion : ValueKind::kVector);
    }
    t.source = own_channel >= 0 ? clip.tracks[clip.channels[own_channel].track].source : -1;
    return t;
  };
  Clip out;
  out.name = in_place ? clip.name : options.name;
  std::map<int, int> kept_track;
  for (const Channel& c : clip.channels) {
    if (c.node >= 0 && is_pose_path(c.path) && wanted[c.node]) {
      out.tracks.push_back(mirrored(c.node, c.path, channel_on[{c.node, c.path}]));
      Channel n = c;
      n.track = static_cast<int>(out.tracks.size() - 1);
      out.channels.push_back(n);
      ++report.tracks;
      animated.insert(c.node);
      continue;
    }
    auto [it, inserted] = kept_track.try_emplace(c.track, static_cast<int>(out.tracks.size()));
    if (inserted) out.tracks.push_back(clip.tracks[c.track]);
    Channel n = c;
    n.track = it->second;
    out.channels.push_back(n);
  }
  for (const auto& [target, c] : channel_on) {
    const int partner = pair[target.first];
    if (partner == target.first || !wanted[partner] || channel_on.count({partner, target.second})) continue;
    if (target.second == TrackPath::kWeights) continue;
    out.tracks.push_back(mirrored(partner, target.second, -1));
    out.channels.push_back({static_cast<int>(out.tracks.size() - 1), partner, target.second, -1});
    ++report.tracks;
    animated.insert(partner);
  }
  return out;
}

// Where the mirror is approximate: partners whose parents are not partners (they come only from
// `pairs` A=B), joints without a look-alike, a rest pose that is not symmetric or not about the
// plane (the motion is mirrored exactly, but onto bones that are not their partners' reflections).
// Counts the animated joints that have a partner.
void warn_mirror_quality(const MirrorOptions& options, const NodeTree& tree, const MirrorPairing& mp,
                         const std::set<int>& animated, const std::function<std::string(int)>& label,
                         MirrorReport& report) {
  const std::vector<int>& pair = mp.pairing.pair;
  bool hierarchy_warned = false;
  for (const int n : animated) {
    if (pair[n] == n) continue;
    ++report.pairs;
    const int p = tree.parents[n];
    const int q = tree.parents[pair[n]];
    if (!hierarchy_warned && !(p < 0 && q < 0) && (p < 0 || q < 0 || pair[p] != q)) {
      report.warnings.push_back(make_warning("joints " + label(n) + " and " + label(pair[n]) +
                                             " are partners but their parents are not: their mirrored motion is "
                                             "approximate"));
      hierarchy_warned = true;
    }
  }
  for (const int n : mp.pairing.unmatched)
    if (animated.count(n))
      report.warnings.push_back(make_warning("joint " + label(n) + " has no look-alike under " +
                                             label(pair[tree.parents[n]]) +
                                             " (the partner of its parent): it mirrors onto itself"));
  const std::vector<int> checked(animated.begin(), animated.end());
  const RestAsymmetry asym = rest_asymmetry(mp.input.rest_position, pair, options.plane, checked);
  const std::string axis(1, "xyz"[options.plane == MirrorPlane::kX ? 0 : options.plane == MirrorPlane::kY ? 1 : 2]);
  const float size = mp.pairing.size;
  const float noise = kSymmetricRest * size;
  auto shown = [](float v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return std::string(text);
  };
  if (asym.largest > noise)
    report.warnings.push_back(make_warning("the rest pose is not symmetric across the " + axis +
                                           " plane: the largest asymmetry is " + shown(asym.largest) +
                                           " (the file's units; " + shown(100.0f * asym.largest / size) +
                                           "% of the rig's size " + shown(size) + ") at " + label(asym.node) +
                                           (pair[asym.node] != asym.node ? " and " + label(pair[asym.node]) : "") +
                                           ": the mirrored motion is approximate there; check `plane` and `pairs`"));
  if (report.pairs > 0 && std::fabs(asym.plane_offset) > noise)
    report.warnings.push_back(make_warning("the rig is symmetric about " + axis + " = " + shown(asym.plane_offset) +
                                           ", not " + axis + " = 0 where `plane` reflects: the mirrored rig stands " +
                                           shown(2.0f * std::fabs(asym.plane_offset)) +
                                           " (the file's units) to the side"));
  if (report.pairs == 0)
    report.warnings.push_back(
        make_warning("no left/right partners found among the animated joints (see `pairs`): poses are only reflected"));
}

Result<MirrorReport> mirror_left_right(Document& doc, const MirrorOptions& options, int index, Clip clip) {
  MirrorReport report;
  const std::string where = pointer_to("animations", index);
  const bool in_place = options.name.empty();
  if (!in_place) drop_nodeless_channels(clip, report.warnings);
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  std::vector<bool> wanted(tree.parents.size(), true);
  if (!options.joints.empty()) {
    ANIM_TRY_ASSIGN(wanted, match_joints(doc, options.joints, "`joints`"));
  }
  const std::function<std::string(int)> label = [&](int n) { return node_label(doc, n); };
  const auto world = world_matrices(tree);
  ANIM_TRY_ASSIGN(const MirrorPairing mp, pair_for_mirror(doc, options, tree, world, label));
  warn_name_overrides(mp.pairing, label, report.warnings);
  std::set<int> animated;
  const Clip out = mirror_tracks(options, tree, world, mp.pairing.pair, wanted, clip, in_place, report, animated);
  if (report.tracks == 0)
    return make_error(ErrorCode::kUsage,
                      "animation " + animation_label(doc, index) + " has no track on the joints `joints` names", where);
  warn_mirror_quality(options, tree, mp, animated, label, report);
  ANIM_TRY(validate_all(out, where));
  std::optional<PlayInfo> play = options.play;
  if (!play && !in_place) {
    auto source = read_play_info(doc, index);
    if (!source) return source.error();
    play = source->value_or(PlayInfo{});
  }
  if (in_place) {
    write_clip(doc, index, out);
    report.animation = index;
  } else {
    report.animation = append_clip(doc, out);
  }
  if (play) write_play_info(doc, report.animation, *play);
  report.duration_s = out.duration_s();
  return report;
}

}  // namespace

Result<MirrorReport> mirror(Document& doc, const MirrorOptions& options) {
  if (options.mode == MirrorMode::kClose && !(std::isfinite(options.close_s) && options.close_s > 0))
    return make_error(ErrorCode::kUsage, "`close_s` must be a positive finite number of seconds");
  auto index = resolve_animation(doc, options.animation, "`animation`");
  if (!index) return index.error();
  auto clip = read_clip(doc, *index);
  if (!clip) return clip.error();
  if (options.mode == MirrorMode::kLeftRight) return mirror_left_right(doc, options, *index, std::move(*clip));
  return mirror_in_time(doc, options, *index, std::move(*clip));
}

}  // namespace anim
