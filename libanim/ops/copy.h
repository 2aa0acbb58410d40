// track-copy's operation: copy the tracks of some joints from one animation (of this file or another
// with joints of the same names) into another animation or into a new one; plus the helpers the
// track tools share for naming animations and joints.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/track/track.h"

namespace anim {

// An animation to read: in this document (document == nullptr) or in another one, whose joints are
// matched to this document's nodes by name. `label` names that other file in messages.
struct AnimationSource {
  std::string animation;  // name or index; empty: the file's only animation
  const Document* document = nullptr;
  std::string label;
};

struct CopyOptions {
  AnimationSource from;
  std::vector<std::string> joints{"*"};  // globs (* ? [abc]) on the source's node names, or node indices (node_names.h)
  std::string to;                        // copy into this existing animation ...
  std::string name;                      // ... or into a new animation of this name
  std::optional<PlayInfo> play;          // nullopt: --to keeps its play info, a new one is an action (weight 4)
};

struct CopyReport {
  int animation = -1;  // the animation written
  int tracks = 0;      // channels copied
  std::vector<std::string> warnings;
};

// Copies every channel (with its track, keys unchanged) of the source animation whose node matches
// one of the globs; in --to mode it replaces the target's channels on the same node and path.
// Channels without a node (KHR_animation_pointer) are not copied (a warning says so).
// Errors (kUsage): neither or both of to/name; a glob that matches no node of the source; no
// matching joint animated by the source animation; an unknown animation. kBadInput: a copied joint
// whose name this document lacks (skeleton mismatch between files); malformed animation data.
Result<CopyReport> copy_tracks(Document& doc, const CopyOptions& options);

// Resolves an animation option: a name or index, or (empty) the only animation of the file.
// kUsage listing the names otherwise; `option` names the option in the message.
Result<int> resolve_animation(const Document& doc, const std::string& name_or_index, const std::string& option);

// The source's clip with channel nodes in `doc`'s numbering. For another document, nodes are matched
// by name (kBadInput naming the joint and file when `doc` has none of that name, or the name is
// empty or repeated here), channels without a node are dropped with a warning, and every Track and
// Channel source is reset (they index the other file's samplers). Errors from the other file carry
// its label and pointer in the message.
Result<std::pair<Clip, int>> read_source_clip(const Document& doc, const AnimationSource& source,
                                              const std::string& option, std::vector<std::string>& warnings);

// "other.glb:Run" -> {"other.glb", "Run"}; the animation part is split off only after a .glb or
// .gltf file name, so "a:b.glb" stays a path. No animation part: {text, ""}.
std::pair<std::string, std::string> split_file_animation(const std::string& text);

// Which nodes match any of the patterns (globs on names, or node indices: node_matches); kUsage
// (pointer /nodes) naming a pattern that matches none.
Result<std::vector<bool>> match_joints(const Document& doc, const std::vector<std::string>& globs,
                                       const std::string& option);

// "'Walk'" or "#2" for messages.
std::string animation_label(const Document& doc, int index);

}  // namespace anim
