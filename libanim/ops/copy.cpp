// Copying joints' tracks between animations and files, and the shared animation/joint resolution.
#include "libanim/ops/copy.h"

#include <map>
#include <set>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"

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

Result<int> resolve_animation(const Document& doc, const std::string& name_or_index, const std::string& option) {
  if (!name_or_index.empty()) return find_animation(doc, name_or_index);
  const std::size_t n = count_of(doc.json, "animations");
  if (n == 1) return 0;
  std::string names;
  for (std::size_t i = 0; i < n; ++i) names += (i ? ", " : "") + animation_label(doc, static_cast<int>(i));
  return make_error(ErrorCode::kUsage,
                    n == 0 ? "the file has no animations" : option + " is needed: the file has " + std::to_string(n) +
                                                               " animations (" + names + ")",
                    "/animations");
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
                                       const std::string& option) {
  const std::size_t nodes = count_of(doc.json, "nodes");
  std::vector<bool> selected(nodes, false);
  for (const std::string& glob : globs) {
    bool any = false;
    for (std::size_t n = 0; n < nodes; ++n) {
      if (!node_matches(doc, static_cast<int>(n), glob)) continue;
      selected[n] = true;
      any = true;
    }
    if (!any) return make_error(ErrorCode::kUsage, option + ": " + no_node_matches(doc, glob), "/nodes");
  }
  return selected;
}

Result<std::pair<Clip, int>> read_source_clip(const Document& doc, const AnimationSource& source,
                                              const std::string& option, std::vector<std::string>& warnings) {
  if (!source.document) {
    auto index = resolve_animation(doc, source.animation, option);
    if (!index) return index.error();
    auto clip = read_clip(doc, *index);
    if (!clip) return clip.error();
    return std::make_pair(std::move(*clip), *index);
  }
  const Document& other = *source.document;
  auto index = resolve_animation(other, source.animation, option);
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
      return make_error(ErrorCode::kBadInput, "skeleton mismatch: " + joint + " has no name, so it cannot be matched by name",
                        "/nodes");
    auto it = by_name.find(name);
    if (it == by_name.end())
      return make_error(ErrorCode::kBadInput,
                        "skeleton mismatch: " + source.label + " animates joint '" + name + "' (animation " +
                            animation_label(other, *index) + "), and this file has no node of that name",
                        "/nodes");
    if (repeats[name] > 1)
      return make_error(ErrorCode::kBadInput,
                        "skeleton mismatch: several nodes here are named '" + name + "', which " + source.label +
                            " animates",
                        "/nodes");
    c.node = it->second;
    channels.push_back(c);
  }
  if (dropped)
    warnings.push_back(source.label + " " + where + ": channels without a node (KHR_animation_pointer) are not copied");
  clip->channels = std::move(channels);
  for (Track& t : clip->tracks) t.source = -1;
  return std::make_pair(std::move(*clip), *index);
}

Result<CopyReport> copy_tracks(Document& doc, const CopyOptions& options) {
  if (options.to.empty() == options.name.empty())
    return make_error(ErrorCode::kUsage, options.to.empty() ? "give --to ANIM (copy into it) or --name NEW (a new animation)"
                                                            : "--to and --name cannot be combined");
  if (options.joints.empty()) return make_error(ErrorCode::kUsage, "--joints needs at least one pattern");
  CopyReport report;
  auto source = read_source_clip(doc, options.from, "--from", report.warnings);
  if (!source) return source.error();
  const Document& source_doc = options.from.document ? *options.from.document : doc;
  auto wanted = match_joints(source_doc, options.joints, "--joints");
  if (!wanted) {
    Error e = wanted.error();
    if (options.from.document) e = make_error(e.code, options.from.label + ": " + e.message, "/nodes");
    return e;
  }
  // With another file the patterns ran on its nodes, and the clip's nodes are already renumbered
  // here, by name: a channel is wanted when its joint's name is the name of a wanted source joint.
  std::set<std::string> wanted_names;
  if (options.from.document)
    for (std::size_t n = 0; n < wanted->size(); ++n)
      if ((*wanted)[n]) wanted_names.insert(node_name(source_doc, static_cast<int>(n)));
  const auto& [clip, from_index] = *source;
  Clip copied;
  for (const Channel& c : clip.channels) {
    if (c.node < 0) {
      if (!options.from.document) report.warnings.push_back("channels without a node (KHR_animation_pointer) are not copied");
      continue;
    }
    const bool match = options.from.document ? wanted_names.count(node_name(doc, c.node)) > 0 : (*wanted)[c.node];
    if (!match) continue;
    Track t = clip.tracks[c.track];
    t.source = -1;
    copied.tracks.push_back(std::move(t));
    copied.channels.push_back({static_cast<int>(copied.tracks.size() - 1), c.node, c.path, -1});
  }
  if (copied.channels.empty())
    return make_error(ErrorCode::kUsage,
                      "animation " + animation_label(source_doc, from_index) + " has no track on the joints --joints names",
                      pointer_to("animations", from_index));
  report.tracks = static_cast<int>(copied.channels.size());
  if (!options.name.empty()) {
    copied.name = options.name;
    report.animation = append_clip(doc, copied);
    write_play_info(doc, report.animation, options.play.value_or(PlayInfo{}));
    return report;
  }
  auto to = find_animation(doc, options.to);
  if (!to) return to.error();
  auto target = read_clip(doc, *to);
  if (!target) return target.error();
  Clip out;
  out.name = target->name;
  // The target's channels on other nodes or paths stay, with their tracks; replaced ones go.
  std::map<int, int> kept_track;
  for (const Channel& c : target->channels) {
    bool replaced = false;
    for (const Channel& n : copied.channels) replaced = replaced || (n.node == c.node && n.path == c.path && c.node >= 0);
    if (replaced) continue;
    auto [it, inserted] = kept_track.try_emplace(c.track, static_cast<int>(out.tracks.size()));
    if (inserted) out.tracks.push_back(target->tracks[c.track]);
    Channel k = c;
    k.track = it->second;
    out.channels.push_back(k);
  }
  // Samplers the target's own channels never used pass through.
  for (std::size_t i = 0; i < target->tracks.size(); ++i) {
    bool used = false;
    for (const Channel& c : target->channels) used = used || c.track == static_cast<int>(i);
    if (!used) out.tracks.push_back(target->tracks[i]);
  }
  for (std::size_t i = 0; i < copied.channels.size(); ++i) {
    out.tracks.push_back(copied.tracks[copied.channels[i].track]);
    Channel c = copied.channels[i];
    c.track = static_cast<int>(out.tracks.size() - 1);
    out.channels.push_back(c);
  }
  write_clip(doc, *to, out);
  if (options.play) write_play_info(doc, *to, *options.play);
  report.animation = *to;
  return report;
}

}  // namespace anim
