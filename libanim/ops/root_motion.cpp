// The document-level root motion: find the hips and root, sample both, split off the ground part, write tracks.
#include "libanim/ops/root_motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_insert.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ops/common.h"
#include "libanim/sample/clip_sampler.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/rotation_spacing.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

constexpr const char* kDefaultRootName = "root";

bool is_skin_joint(const Document& doc, int node) {
  const std::size_t skins = count_of(doc.json, "skins");
  for (std::size_t s = 0; s < skins; ++s)
    for (const Json& j : doc.json["skins"][s].value("joints", Json::array()))
      if (j.is_number_integer() && j.get<int>() == node) return true;
  return false;
}

bool has_channel(const Clip& clip, int node, TrackPath path) {
  return std::any_of(clip.channels.begin(), clip.channels.end(),
                     [&](const Channel& c) { return c.node == node && c.path == path; });
}

// The key times of every track a channel on these nodes (T, R, S) uses, merged.
std::vector<float> key_times(const Clip& clip, const std::set<int>& nodes) {
  std::vector<float> times;
  for (const Channel& c : clip.channels) {
    if (!nodes.count(c.node) || c.track < 0) continue;
    if (c.path != TrackPath::kTranslation && c.path != TrackPath::kRotation && c.path != TrackPath::kScale) continue;
    const Track& track = clip.tracks[static_cast<std::size_t>(c.track)];
    times.insert(times.end(), track.times.begin(), track.times.end());
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

// Puts `track` on the (node, path) channel: in place when only that channel uses its old track,
// else as a new track; a new channel when there is none.
void set_channel_track(Clip& clip, int node, TrackPath path, Track track) {
  for (Channel& c : clip.channels) {
    if (c.node != node || c.path != path) continue;
    const auto users = std::count_if(clip.channels.begin(), clip.channels.end(),
                                     [&](const Channel& other) { return other.track == c.track; });
    if (users == 1 && c.track >= 0) {
      track.source = clip.tracks[static_cast<std::size_t>(c.track)].source;
      clip.tracks[static_cast<std::size_t>(c.track)] = std::move(track);
    } else {
      clip.tracks.push_back(std::move(track));
      c.track = static_cast<int>(clip.tracks.size() - 1);
    }
    return;
  }
  clip.tracks.push_back(std::move(track));
  clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size() - 1), node, path, -1});
}

// Removes the node's T, R and S channels, and the tracks no channel uses any more.
void drop_transform_channels(Clip& clip, int node) {
  std::erase_if(clip.channels, [&](const Channel& c) {
    return c.node == node &&
           (c.path == TrackPath::kTranslation || c.path == TrackPath::kRotation || c.path == TrackPath::kScale);
  });
  std::vector<int> renumber(clip.tracks.size(), -1);
  for (const Channel& c : clip.channels)
    if (c.track >= 0) renumber[static_cast<std::size_t>(c.track)] = 0;
  std::vector<Track> kept;
  for (std::size_t t = 0; t < clip.tracks.size(); ++t)
    if (renumber[t] == 0) {
      renumber[t] = static_cast<int>(kept.size());
      kept.push_back(std::move(clip.tracks[t]));
    }
  clip.tracks = std::move(kept);
  for (Channel& c : clip.channels)
    if (c.track >= 0) c.track = renumber[static_cast<std::size_t>(c.track)];
}

double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

struct Nodes {
  int hips = -1;
  int root = -1;  // -1: none (kInPlace), or to be created (create_root)
  bool create_root = false;
  std::string root_name;
};

// The first selected clip's hips (and, for kBake, root), by the rule of RootOptions.
Result<Nodes> find_nodes(const Document& doc, const NodeTree& tree, const std::vector<Clip>& clips,
                         const RootOptions& options) {
  Nodes nodes;
  std::optional<int> named_root;
  if (!options.root.empty()) {
    const auto found = find_node(doc, options.root, "`root`");
    if (found) {
      named_root = *found;
    } else if (options.mode != RootMode::kExtract) {
      return found.error();
    }
  }
  auto first_hips = [&]() {
    for (const Clip& clip : clips)
      if (const int h = clip_hips(tree, clip); h >= 0) return h;
    return -1;
  };
  if (!options.hips.empty()) {
    ANIM_TRY_ASSIGN(nodes.hips, find_node(doc, options.hips, "`hips`"));
  } else if (options.mode == RootMode::kBake || named_root) {
    // The hips are the child of the root that the animation translates.
    const int root = named_root ? *named_root : first_hips();
    if (root < 0) return usage_error("no animation moves a node by translation: there is no root to bake");
    for (const Clip& clip : clips)
      for (const Channel& c : clip.channels)
        if (nodes.hips < 0 && c.path == TrackPath::kTranslation && c.node >= 0 && tree.parents[c.node] == root)
          nodes.hips = c.node;
    if (nodes.hips < 0)
      return usage_error("no animation translates a child of " + node_label(doc, root) + ": name the hips with `hips`");
  } else {
    nodes.hips = first_hips();
    if (nodes.hips < 0) return usage_error("no animation moves a node by translation: name the hips with `hips`");
  }
  const int parent = tree.parents[nodes.hips];
  if (options.mode == RootMode::kInPlace) return nodes;
  if (named_root) {
    if (*named_root != parent)
      return usage_error("`root` " + node_label(doc, *named_root) + " is not the parent of the hips, " +
                         node_label(doc, nodes.hips));
    nodes.root = *named_root;
  } else if (options.mode == RootMode::kBake || (parent >= 0 && is_skin_joint(doc, parent))) {
    if (parent < 0) return usage_error("the hips, " + node_label(doc, nodes.hips) + ", have no root above them");
    nodes.root = parent;
  } else {
    nodes.create_root = true;
    nodes.root_name = options.root.empty() ? kDefaultRootName : options.root;
    const std::size_t count = count_of(doc.json, "nodes");
    for (std::size_t n = 0; n < count; ++n)
      if (node_name(doc, static_cast<int>(n)) == nodes.root_name)
        return usage_error("a node named '" + nodes.root_name +
                           "' exists and is not the hips' parent: name the new root with `root`");
  }
  if (nodes.root >= 0)
    for (std::size_t n = 0; n < tree.parents.size(); ++n)
      if (tree.parents[n] == nodes.root && static_cast<int>(n) != nodes.hips)
        return usage_error("the root, " + node_label(doc, nodes.root) + ", has children besides the hips (" +
                           node_label(doc, static_cast<int>(n)) + "), which moving it would move");
  return nodes;
}

// The hips' and root's values at every key time, as edit_clip computes them.
struct RootKeys {
  std::vector<glm::vec3> hips_t, root_t;
  std::vector<glm::quat> hips_r, root_r;
};

// Writes the hips' and root's new tracks into the clip (a kBake root loses its channels).
Result<void> write_root_tracks(Clip& clip, int hips, int root, const RootOptions& options, bool root_rotates,
                               const std::vector<float>& times, const RootKeys& keys, const std::string& request) {
  const bool yaw = options.yaw == GroundYaw::kYes;
  set_channel_track(clip, hips, TrackPath::kTranslation, translation_track(times, keys.hips_t));
  const bool hips_rotation =
      yaw || (options.mode == RootMode::kBake && root_rotates) || (options.mode == RootMode::kExtract && root_rotates);
  if (hips_rotation) {
    Track track = rotation_track(times, keys.hips_r);
    ANIM_TRY(space_rotation_keys(track, request));
    set_channel_track(clip, hips, TrackPath::kRotation, std::move(track));
  }
  if (options.mode == RootMode::kExtract) {
    set_channel_track(clip, root, TrackPath::kTranslation, translation_track(times, keys.root_t));
    if (yaw || root_rotates) {
      Track track = rotation_track(times, keys.root_r);
      ANIM_TRY(space_rotation_keys(track, request));
      set_channel_track(clip, root, TrackPath::kRotation, std::move(track));
    }
  } else if (options.mode == RootMode::kBake) {
    drop_transform_channels(clip, root);
  }
  return {};
}

// Rewrites one clip's root and hips tracks; fills the entry's figures.
Result<void> edit_clip(const NodeTree& tree, Clip& clip, int hips, int root, const RootOptions& options,
                       RootReport::Entry& entry, const std::string& where) {
  std::set<int> nodes = {hips};
  if (root >= 0) nodes.insert(root);
  const std::vector<float> times = key_times(clip, nodes);
  if (times.empty()) return {};
  entry.keys = times.size();
  entry.duration_s = clip.duration_s();
  const bool root_rotates = root >= 0 && has_channel(clip, root, TrackPath::kRotation);
  const Transform rest_root = root >= 0 ? tree.local[static_cast<std::size_t>(root)] : Transform{};
  ClipSampler sampler(clip);
  Pose pose = rest_pose(tree);
  RootKeys keys;
  Transform first_ground;
  double turn = 0, previous_angle = 0;
  glm::dvec3 first_position{0.0}, previous_position{0.0};
  for (std::size_t k = 0; k < times.size(); ++k) {
    sampler.sample(times[k], pose);
    const Transform r0 = root >= 0 ? pose.local[static_cast<std::size_t>(root)] : Transform{};
    const Transform m = compose(r0, pose.local[static_cast<std::size_t>(hips)]);
    const glm::vec3 up = up_in_parent_frame(tree, pose, root >= 0 ? root : hips);
    const Transform d = ground_part(m, up, options.axes, options.yaw);
    if (k == 0) first_ground = d;
    Transform h, r = r0;
    switch (options.mode) {
      case RootMode::kExtract:
        // The root's own motion, if it had any, is folded into the hips, as kBake does.
        r = compose(d, rest_root);
        h = compose(inverse(r), m);
        break;
      case RootMode::kInPlace:
        h = compose(inverse(r0), compose(compose(first_ground, inverse(d)), m));
        break;
      case RootMode::kBake:
        h = compose(inverse(rest_root), m);
        break;
    }
    keys.hips_t.push_back(h.translation);
    keys.hips_r.push_back(h.rotation);
    keys.root_t.push_back(r.translation);
    keys.root_r.push_back(r.rotation);
    // The turning about up, unwrapped from key to key (the travel is measured below, in double).
    const double angle = twist_angle_rad(twist_about(m.rotation, up), up);
    if (k > 0) turn += wrap_angle(angle - previous_angle);
    previous_angle = angle;
    const glm::dvec3 ground(ground_part(m, up, GroundAxes::kGround, GroundYaw::kNo).translation);
    if (k == 0) first_position = ground;
    if (k > 0) entry.distance += glm::length(ground - previous_position);
    previous_position = ground;
  }
  entry.displacement = glm::length(previous_position - first_position);
  // Rounding noise of a clip that does not turn (a twist that comes back) reads as 0.
  entry.turn_deg = std::fabs(turn) < 1e-12 ? 0.0 : turn * 180.0 / std::numbers::pi;
  if (entry.duration_s > 0) {
    entry.speed = entry.distance / entry.duration_s;
    entry.turn_rate_deg_per_s = entry.turn_deg / entry.duration_s;
  }
  ANIM_TRY(write_root_tracks(clip, hips, root, options, root_rotates, times, keys,
                             "the root motion of '" + entry.name + "'"));
  for (const Track& track : clip.tracks)
    if (auto valid = validate_track(track); !valid)
      return bad_input_error("the root motion's keys are not valid glTF: " + valid.error().message, where);
  return {};
}

}  // namespace

Result<RootReport> root_motion(Document& doc, const RootOptions& options) {
  ANIM_TRY_ASSIGN(const std::vector<int> selected, select_animations(doc, options.animation));
  ANIM_TRY_ASSIGN(const NodeTree before, read_node_tree(doc));
  std::vector<Clip> clips;
  for (const int index : selected) {
    ANIM_TRY_ASSIGN(Clip clip, read_clip(doc, index));
    clips.push_back(std::move(clip));
  }
  ANIM_TRY_ASSIGN(const Nodes nodes, find_nodes(doc, before, clips, options));
  ANIM_TRY(check_animatable(doc, nodes.hips));
  if (nodes.root >= 0) ANIM_TRY(check_animatable(doc, nodes.root));
  RootReport report;
  report.hips = nodes.hips;
  report.hips_name = node_name(doc, nodes.hips);
  report.root = nodes.root;
  if (nodes.create_root) {
    report.root = insert_parent_node(doc, nodes.hips, nodes.root_name);
    report.created = true;
  }
  if (report.root >= 0) report.root_name = node_name(doc, report.root);
  ANIM_TRY_ASSIGN(const NodeTree tree, read_node_tree(doc));
  for (std::size_t i = 0; i < selected.size(); ++i) {
    RootReport::Entry entry;
    entry.index = selected[i];
    entry.name = doc.json["animations"][selected[i]].value("name", std::string());
    const std::string where = pointer_to("animations", static_cast<std::size_t>(selected[i]));
    ANIM_TRY(edit_clip(tree, clips[i], nodes.hips, report.root, options, entry, where));
    if (entry.keys == 0) continue;
    write_clip(doc, selected[i], clips[i]);
    report.animations.push_back(entry);
  }
  if (report.animations.empty())
    report.warnings.push_back(Warning{
        "no selected animation moves the hips (" + node_label(doc, nodes.hips) + ") or the root: nothing changed",
        {},
        {}});
  return report;
}

std::string root_report_json(const RootReport& report) {
  Json json = Json::object();
  json["root"] = report.root >= 0 ? Json(report.root_name) : Json(nullptr);
  json["root_node"] = report.root;
  json["created"] = report.created;
  json["hips"] = report.hips_name;
  json["hips_node"] = report.hips;
  Json animations = Json::array();
  for (const RootReport::Entry& e : report.animations)
    animations.push_back({{"name", e.name},
                          {"index", e.index},
                          {"duration_s", e.duration_s},
                          {"keys", e.keys},
                          {"distance", e.distance},
                          {"displacement", e.displacement},
                          {"speed_per_s", e.speed},
                          {"turn_deg", e.turn_deg},
                          {"turn_rate_deg_per_s", e.turn_rate_deg_per_s}});
  json["animations"] = std::move(animations);
  return json.dump(2) + "\n";
}

std::string root_report_line(const RootReport::Entry& e) {
  return (e.name.empty() ? "#" + std::to_string(e.index) : "'" + e.name + "'") + ": travels " +
         format_quantity(e.distance, 4) + " over " + format_seconds(e.duration_s) + " (" + format_quantity(e.speed, 4) +
         "/s, " + format_quantity(e.displacement, 4) + " start to end), turns " + format_quantity(e.turn_deg, 4) +
         " deg (" + format_quantity(e.turn_rate_deg_per_s, 4) + " deg/s)";
}

}  // namespace anim
