// Helpers the ops share (see common.h).
#include "libanim/ops/common.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "libanim/core/edit_distance.h"
#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/math/transform.h"
#include "libanim/track/frame_grid.h"

namespace anim {
namespace {

// An error found in another file: its label and pointer go into the message, since the error line's
// input and pointer name this document.
Error in_other(const AnimationSource& source, const Error& e) {
  return make_error(e.code, source.label + ": " + (e.pointer.empty() ? "" : e.pointer + ": ") + e.message);
}

}  // namespace

std::string animation_label(const Document& doc, int index) {
  const std::string name = doc.json["animations"][index].value("name", "");
  return name.empty() ? std::string("#").append(std::to_string(index)) : "'" + name + "'";
}

std::string animation_list(const Document& doc) {
  std::string list;  // "#0 'Walk', #1 'Wave', #2"
  const std::size_t n = count_of(doc.json, "animations");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string label = animation_label(doc, static_cast<int>(i));
    list += (i ? ", #" : "#") + std::to_string(i) + (label.front() == '#' ? "" : " " + label);
  }
  return list;
}

std::string animations_available(const Document& doc) {
  const std::size_t n = count_of(doc.json, "animations");
  if (n == 0) return ": the file has no animations";
  return ": the file has " + std::to_string(n) + (n == 1 ? " animation (" : " animations (") + animation_list(doc) +
         ")";
}

std::string animation_suggestion(const Document& doc, const std::string& typed) {
  const auto lower = [](std::string text) {
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
  };
  const std::string want = lower(typed);
  const std::string* best = nullptr;
  std::size_t best_distance = 3;  // at most 2 edits
  std::vector<std::string> names;
  for (std::size_t i = 0; i < count_of(doc.json, "animations"); ++i)
    names.push_back(doc.json["animations"][i].value("name", ""));
  for (const std::string& name : names) {
    if (name.empty() || name == typed) continue;
    // Case alone counts as no edit: "walk" is Walk.
    const std::size_t d = edit_distance(want, lower(name));
    if (d < best_distance && (d == 0 || d < typed.size())) {
      best = &name;
      best_distance = d;
    }
  }
  return best == nullptr ? std::string() : " (did you mean '" + *best + "'?)";
}

Result<int> find_animation(const Document& doc, const std::string& name_or_index) {
  const std::size_t n = count_of(doc.json, "animations");
  for (std::size_t i = 0; i < n; ++i)
    if (doc.json["animations"][i].value("name", "") == name_or_index) return static_cast<int>(i);
  if (!name_or_index.empty() && name_or_index.find_first_not_of("0123456789") == std::string::npos &&
      name_or_index.size() < 9) {
    const std::size_t i = std::stoul(name_or_index);
    if (i < n) return static_cast<int>(i);
  }
  return usage_error(
      "no animation '" + name_or_index + "'" + animation_suggestion(doc, name_or_index) + animations_available(doc),
      "/animations");
}

Result<std::vector<int>> select_animations(const Document& doc, const std::string& name_or_index) {
  std::vector<int> out;
  if (name_or_index.empty()) {
    for (std::size_t i = 0; i < count_of(doc.json, "animations"); ++i) out.push_back(static_cast<int>(i));
    return out;
  }
  ANIM_TRY_ASSIGN(const int one, find_animation(doc, name_or_index));
  out.push_back(one);
  return out;
}

Result<int> only_animation(const Document& doc, const std::string& need) {
  const std::size_t n = count_of(doc.json, "animations");
  if (n == 1) return 0;
  if (n == 0) return usage_error(need + ", and the file has no animations", "/animations");
  return usage_error(need + animations_available(doc), "/animations");
}

Result<int> resolve_animation(const Document& doc, const std::string& name_or_index, const std::string& field) {
  if (!name_or_index.empty()) return find_animation(doc, name_or_index);
  return only_animation(doc, field + " is needed");
}

std::pair<std::string, std::string> split_file_animation(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) return {text, ""};
  const std::string path = text.substr(0, colon);
  auto ends_with = [&path](const std::string& ext) {
    return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (!ends_with(".glb") && !ends_with(".gltf")) return {text, ""};
  return {path, text.substr(colon + 1)};
}

Result<std::vector<bool>> match_joints(const Document& doc, const std::vector<std::string>& globs,
                                       const std::string& field, const std::string& noun) {
  const std::size_t nodes = count_of(doc.json, "nodes");
  std::vector<bool> selected(nodes, false);
  for (const std::string& glob : globs) {
    bool any = false;
    for (std::size_t n = 0; n < nodes; ++n) {
      if (!node_matches(doc, static_cast<int>(n), glob)) continue;
      selected[n] = true;
      any = true;
    }
    if (!any) return make_error(ErrorCode::kUsage, field + ": " + no_node_matches(doc, glob, noun), "/nodes");
  }
  return selected;
}

Result<std::pair<double, double>> clip_span(const Clip& clip, const std::optional<double>& from_s,
                                            const std::optional<double>& to_s, const std::string& where) {
  const float start = clip.start_s(), end = clip.end_s();
  auto bound = [&](const char* field, const std::optional<double>& value, float fallback) -> Result<float> {
    if (!value) return fallback;
    const float t = static_cast<float>(*value);
    if (!(t >= start && t <= end)) {
      char text[200];
      std::snprintf(text, sizeof text, "`%s` %.9g s is outside the animation (%.9g s to %.9g s)", field, *value,
                    double(start), double(end));
      return usage_error(text, where);
    }
    return t;
  };
  ANIM_TRY_ASSIGN(const float from, bound("from_s", from_s, start));
  ANIM_TRY_ASSIGN(const float to, bound("to_s", to_s, end));
  if ((from_s || to_s) && !(from < to)) {
    char text[200];
    std::snprintf(text, sizeof text, "`from_s` (%.9g s) must be before `to_s` (%.9g s)", double(from), double(to));
    return usage_error(text, where);
  }
  return std::pair<double, double>{from, to};
}

Result<std::pair<Clip, int>> read_source_clip(const Document& doc, const AnimationSource& source,
                                              const std::string& field, std::vector<Warning>& warnings) {
  if (!source.document) {
    auto index = resolve_animation(doc, source.animation, field);
    if (!index) return index.error();
    auto clip = read_clip(doc, *index);
    if (!clip) return clip.error();
    return std::make_pair(std::move(*clip), *index);
  }
  const Document& other = *source.document;
  auto index = resolve_animation(other, source.animation, field);
  if (!index) return in_other(source, index.error());
  auto clip = read_clip(other, *index);
  if (!clip) return in_other(source, clip.error());
  std::map<std::string, int> by_name;
  std::map<std::string, int> repeats;
  for (std::size_t n = 0; n < count_of(doc.json, "nodes"); ++n) {
    const std::string name = node_name(doc, static_cast<int>(n));
    if (name.empty()) continue;
    by_name.emplace(name, static_cast<int>(n));
    ++repeats[name];
  }
  const std::string where = pointer_to("animations", *index);
  std::vector<Channel> channels;
  bool dropped = false;
  for (Channel c : clip->channels) {
    c.source = -1;
    if (c.node < 0) {
      dropped = true;
      continue;
    }
    const std::string name = node_name(other, c.node);
    const std::string joint = "joint " + pointer_to("nodes", c.node) + " of " + source.label;
    if (name.empty())
      return make_error(ErrorCode::kBadInput,
                        "skeleton mismatch: " + joint + " has no name, so it cannot be matched by name", "/nodes");
    auto it = by_name.find(name);
    if (it == by_name.end())
      return make_error(ErrorCode::kBadInput,
                        "skeleton mismatch: " + source.label + " animates joint '" + name + "' (animation " +
                            animation_label(other, *index) + "), and this file has no node of that name",
                        "/nodes");
    if (repeats[name] > 1)
      return make_error(
          ErrorCode::kBadInput,
          "skeleton mismatch: several nodes here are named '" + name + "', which " + source.label + " animates",
          "/nodes");
    c.node = it->second;
    channels.push_back(c);
  }
  if (dropped)
    warnings.push_back(
        make_warning(source.label + " " + where + ": channels without a node (KHR_animation_pointer) are not copied"));
  clip->channels = std::move(channels);
  for (Track& t : clip->tracks) t.source = -1;
  return std::make_pair(std::move(*clip), *index);
}

Result<StartPose> start_pose(const Document& doc, const std::string& animation, std::optional<double> at_s,
                             const std::string& needed_by) {
  if (at_s && (!std::isfinite(*at_s) || *at_s < 0)) return usage_error("`at_s` must be a time >= 0 s");
  if (at_s) ANIM_TRY(check_float_time(*at_s, "`at_s` " + format_quantity(*at_s) + " s", ErrorCode::kUsage));
  StartPose start;
  auto tree = read_node_tree(doc);
  if (!tree) return tree.error();
  start.tree = std::move(*tree);
  start.pose = rest_pose(start.tree);
  if (!animation.empty()) {
    ANIM_TRY_ASSIGN(start.animation, find_animation(doc, animation));
  } else if (!needed_by.empty()) {
    ANIM_TRY_ASSIGN(start.animation, only_animation(doc, needed_by));
  } else if (at_s) {
    ANIM_TRY_ASSIGN(start.animation, only_animation(doc, "`at_s` needs `animation` (the rest pose has no time)"));
  }
  if (start.animation >= 0) {
    ANIM_TRY_ASSIGN(start.clip, read_clip(doc, start.animation));
    apply_clip(start.clip, static_cast<float>(at_s.value_or(0.0)), start.pose);
  }
  return start;
}

int skin_root_above(const Document& doc, const NodeTree& tree, int node) {
  const std::size_t skins = count_of(doc.json, "skins");
  for (std::size_t s = 0; s < skins; ++s) {
    const Json& joints = doc.json["skins"][s].value("joints", Json::array());
    std::vector<bool> is_joint(tree.parents.size(), false);
    bool holds = false;
    for (const Json& j : joints) {
      if (!j.is_number_integer()) continue;
      const int k = j.get<int>();
      if (k < 0 || k >= static_cast<int>(is_joint.size())) continue;
      is_joint[k] = true;
      holds = holds || k == node;
    }
    if (!holds) continue;
    int root = node;
    for (int n = tree.parents[node]; n >= 0; n = tree.parents[n])
      if (is_joint[n]) root = n;
    return root;
  }
  return -1;
}

glm::mat4 model_frame(const Document& doc, const NodeTree& tree, const Pose& pose, int node) {
  const int root = skin_root_above(doc, tree, node);
  if (root < 0 || tree.parents[root] < 0) return glm::mat4(1.0f);
  std::vector<glm::mat4> world;
  local_to_world(tree.parents, pose.local, world);
  return world[tree.parents[root]];
}

JointFrames joint_frames(const Document& doc, const NodeTree& tree, const Pose& pose, int node) {
  std::vector<glm::mat4> world;
  local_to_world(tree.parents, pose.local, world);
  const int parent = tree.parents[node];
  return frames_of(parent >= 0 ? world[parent] : glm::mat4(1.0f), model_frame(doc, tree, pose, node));
}

Result<void> check_animatable(const Document& doc, int node) {
  if (doc.json["nodes"][node].contains("matrix"))
    return make_error(ErrorCode::kUnsupported,
                      "the node has a matrix, and glTF forbids animating such a node; give it TRS instead",
                      pointer_to("nodes", node));
  return {};
}

void add_hold_tracks(const Clip& source, const Pose& pose, float end_s, const std::set<std::pair<int, TrackPath>>& skip,
                     Clip& out) {
  std::set<std::pair<int, TrackPath>> done = skip;
  for (const Channel& c : source.channels) {
    if (c.node < 0 || c.node >= static_cast<int>(pose.local.size())) continue;
    if (c.path != TrackPath::kTranslation && c.path != TrackPath::kRotation && c.path != TrackPath::kScale) continue;
    if (!done.insert({c.node, c.path}).second) continue;
    const Transform& t = pose.local[c.node];
    Track track;
    track.interpolation = Interpolation::kLinear;
    track.times = {0.0f, end_s};
    if (c.path == TrackPath::kRotation) {
      track.kind = ValueKind::kQuaternion;
      track.width = 4;
      const glm::quat q = glm::normalize(t.rotation);
      track.values = {q.x, q.y, q.z, q.w, q.x, q.y, q.z, q.w};
    } else {
      track.width = 3;
      const glm::vec3 v = c.path == TrackPath::kTranslation ? t.translation : t.scale;
      track.values = {v.x, v.y, v.z, v.x, v.y, v.z};
    }
    out.channels.push_back(Channel{static_cast<int>(out.tracks.size()), c.node, c.path, -1});
    out.tracks.push_back(std::move(track));
  }
}

Track linear_track(const std::vector<float>& times, ValueKind kind, int width, std::vector<float> values) {
  Track track;
  track.interpolation = Interpolation::kLinear;
  track.kind = kind;
  track.width = width;
  track.times = times;
  track.values = std::move(values);
  return track;
}

Track rotation_track(const std::vector<float>& times, const std::vector<glm::quat>& rotations) {
  Track track = linear_track(times, ValueKind::kQuaternion, 4);
  glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    glm::quat q = glm::normalize(rotations[k]);
    if (k > 0 && glm::dot(q, previous) < 0) q = -q;
    previous = q;
    track.values.insert(track.values.end(), {q.x, q.y, q.z, q.w});
  }
  return track;
}

int append_action(Document& doc, const Clip& clip, const PlayInfo& play) {
  const int index = append_clip(doc, clip);
  write_play_info(doc, index, play);
  return index;
}

Track translation_track(const std::vector<float>& times, const std::vector<glm::vec3>& values) {
  Track track = linear_track(times, ValueKind::kVector, 3);
  for (const glm::vec3& v : values) track.values.insert(track.values.end(), {v.x, v.y, v.z});
  return track;
}

int clip_hips(const NodeTree& tree, const Clip& clip) {
  int best = -1, best_depth = 0;
  for (const Channel& c : clip.channels) {
    if (c.path != TrackPath::kTranslation || c.node < 0 || c.node >= static_cast<int>(tree.parents.size())) continue;
    int depth = 0;
    for (int n = tree.parents[c.node]; n >= 0 && depth <= static_cast<int>(tree.parents.size()); n = tree.parents[n])
      ++depth;
    if (best < 0 || depth < best_depth || (depth == best_depth && c.node < best)) {
      best = c.node;
      best_depth = depth;
    }
  }
  return best;
}

glm::vec3 up_in_parent_frame(const NodeTree& tree, const Pose& pose, int node) {
  const int parent = tree.parents[node];
  if (parent < 0) return kWorldUp;
  std::vector<glm::mat4> world;
  local_to_world(tree.parents, pose.local, world);
  const glm::vec3 up = glm::inverse(glm::mat3(world[parent])) * kWorldUp;
  const float length = glm::length(up);
  return length > 0 && std::isfinite(length) ? up / length : kWorldUp;
}

}  // namespace anim
