// Copying joints' tracks between animations and files.
#include "libanim/ops/copy.h"

#include <map>
#include <set>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/ops/common.h"

namespace anim {

namespace {

// `target` with the copied channels in place of its channels on the same node and path: its other
// channels stay with their tracks, samplers its own channels never used pass through, and the
// copied channels (with their tracks) come last.
Clip replace_channels(const Clip& target, const Clip& copied) {
  Clip out;
  out.name = target.name;
  std::map<int, int> kept_track;
  for (const Channel& c : target.channels) {
    bool replaced = false;
    for (const Channel& n : copied.channels)
      replaced = replaced || (n.node == c.node && n.path == c.path && c.node >= 0);
    if (replaced) continue;
    auto [it, inserted] = kept_track.try_emplace(c.track, static_cast<int>(out.tracks.size()));
    if (inserted) out.tracks.push_back(target.tracks[c.track]);
    Channel k = c;
    k.track = it->second;
    out.channels.push_back(k);
  }
  for (std::size_t i = 0; i < target.tracks.size(); ++i) {
    bool used = false;
    for (const Channel& c : target.channels) used = used || c.track == static_cast<int>(i);
    if (!used) out.tracks.push_back(target.tracks[i]);
  }
  for (std::size_t i = 0; i < copied.channels.size(); ++i) {
    out.tracks.push_back(copied.tracks[copied.channels[i].track]);
    Channel c = copied.channels[i];
    c.track = static_cast<int>(out.tracks.size() - 1);
    out.channels.push_back(c);
  }
  return out;
}

}  // namespace

Result<CopyReport> copy_tracks(Document& doc, const CopyOptions& options) {
  if (options.to.empty() == options.name.empty())
    return make_error(ErrorCode::kUsage, options.to.empty()
                                             ? "give `to` ANIM (copy into it) or `name` NEW (a new animation)"
                                             : "`to` and `name` cannot be combined");
  if (options.joints.empty()) return make_error(ErrorCode::kUsage, "`joints` needs at least one pattern");
  CopyReport report;
  auto source = read_source_clip(doc, options.from, "`from.animation`", report.warnings);
  if (!source) return source.error();
  const Document& source_doc = options.from.document ? *options.from.document : doc;
  auto wanted = match_joints(source_doc, options.joints, "`joints`");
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
      if (!options.from.document)
        report.warnings.push_back(make_warning("channels without a node (KHR_animation_pointer) are not copied"));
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
    return make_error(
        ErrorCode::kUsage,
        "animation " + animation_label(source_doc, from_index) + " has no track on the joints `joints` names",
        pointer_to("animations", from_index));
  report.tracks = static_cast<int>(copied.channels.size());
  if (!options.name.empty()) {
    copied.name = options.name;
    report.animation = append_clip(doc, copied);
    write_play_info(doc, report.animation, options.play.value_or(PlayInfo{}));
    return report;
  }
  ANIM_TRY_ASSIGN(const int to, find_animation(doc, options.to));
  ANIM_TRY_ASSIGN(const Clip target, read_clip(doc, to));
  const Clip out = replace_channels(target, copied);
  write_clip(doc, to, out);
  if (options.play) write_play_info(doc, to, *options.play);
  report.animation = to;
  return report;
}

}  // namespace anim
