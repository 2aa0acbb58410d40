// The document-level offset: per-animation and per-joint time shifts, splitting shared samplers.
#include "libanim/ops/offset.h"

#include <cmath>
#include <map>

#include "libanim/core/format.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/retime.h"

namespace anim {
namespace {

// Shifts the track's times by d, or says why float key times cannot hold the result: past float
// range (checked before any conversion), or keys merged because d swamps their spacing.
Result<void> shift_checked(Track& t, double d, const std::string& where) {
  if (d == 0) return {};
  ANIM_TRY(check_float_time(static_cast<double>(t.end_s()) + d,
                            "shifting by " + format_seconds(d) + ", the key at " + format_seconds(t.end_s()),
                            ErrorCode::kUsage, where));
  shift_time(t, d);
  for (std::size_t k = 1; k < t.times.size(); ++k)
    if (!(t.times[k] > t.times[k - 1]))
      return make_error(ErrorCode::kUsage,
                        "shifting by " + format_seconds(d) + " merges keys " + std::to_string(k - 1) + " and " +
                            std::to_string(k) + ": float key times that large cannot keep them apart",
                        where);
  return {};
}

}  // namespace

Result<OffsetReport> offset(Document& doc, const OffsetOptions& options) {
  if (!std::isfinite(options.by_s)) return make_error(ErrorCode::kUsage, "`by_s` must be a finite number");
  OffsetReport report;
  const std::size_t nodes = count_of(doc.json, "nodes");
  // Offset of every node: by_s plus the first matching pattern's offset.
  std::vector<double> node_offset(nodes, options.by_s);
  std::vector<bool> assigned(nodes, false);
  for (const JointOffset& j : options.joints) {
    if (!std::isfinite(j.offset_s))
      return make_error(ErrorCode::kUsage, "`joints` " + j.pattern + ": not a finite number");
    bool matched = false;
    for (std::size_t n = 0; n < nodes; ++n) {
      if (!node_matches(doc, static_cast<int>(n), j.pattern)) continue;
      matched = true;
      if (!assigned[n]) node_offset[n] = options.by_s + j.offset_s;
      assigned[n] = true;
    }
    if (!matched) return make_error(ErrorCode::kUsage, "`joints`: " + no_node_matches(doc, j.pattern), "/nodes");
  }

  auto selected = select_animations(doc, options.animation);
  if (!selected) return selected.error();
  for (const int index : *selected) {
    const std::string where = pointer_to("animations", index);
    auto clip = read_clip(doc, index);
    if (!clip) return clip.error();
    if (!options.joints.empty()) {
      bool any = false;
      for (const Channel& c : clip->channels) any = any || (c.node >= 0 && assigned[c.node]);
      if (!any)
        report.warnings.push_back(
            make_warning("animation " + (clip->name.empty() ? "#" + std::to_string(index) : "'" + clip->name + "'") +
                         " has no track on the joints `joints` names"));
    }
    // One copy of a track per distinct offset among the channels that use it.
    std::vector<Track> tracks;
    std::map<std::pair<int, double>, int> copy_of;
    std::vector<int> copies(clip->tracks.size(), 0);  // per original track
    for (Channel& c : clip->channels) {
      const double d = c.node >= 0 ? node_offset[c.node] : options.by_s;
      auto [it, inserted] = copy_of.try_emplace({c.track, d}, static_cast<int>(tracks.size()));
      if (inserted) {
        Track t = clip->tracks[c.track];
        if (t.start_s() + d < 0)
          return make_error(ErrorCode::kUsage,
                            "shifting by " + format_seconds(d) + " moves the key at " + format_seconds(t.start_s()) +
                                " to a negative time, which glTF forbids",
                            where + "/channels/" + std::to_string(c.source));
        ANIM_TRY(shift_checked(t, d, where + "/channels/" + std::to_string(c.source)));
        // Only the first copy keeps the sampler's JSON identity; the split-off copies are new samplers.
        if (copies[c.track]++ > 0) t.source = -1;
        tracks.push_back(std::move(t));
      }
      c.track = it->second;
    }
    // Samplers no channel uses are kept, unshifted by joint but shifted by --by.
    for (std::size_t i = 0; i < clip->tracks.size(); ++i) {
      if (copies[i] == 0) {
        Track t = clip->tracks[i];
        if (t.start_s() + options.by_s < 0)
          return make_error(ErrorCode::kUsage,
                            "shifting by " + format_seconds(options.by_s) + " makes a key time negative",
                            where + "/samplers/" + std::to_string(i));
        ANIM_TRY(shift_checked(t, options.by_s, where + "/samplers/" + std::to_string(i)));
        tracks.push_back(std::move(t));
      }
    }
    clip->tracks = std::move(tracks);
    write_clip(doc, index, *clip);
  }
  return report;
}

}  // namespace anim
