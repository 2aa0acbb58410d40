// anim-prune's operation: keep, drop and rename animations, rename nodes, drop skins (and the
// channels that only moved their joints), drop what nothing uses.
// Invariants of the result: every reference points at the object it pointed at before (indices
// are renumbered wherever core glTF or a known extension holds one); renames change names only;
// what no option touches passes through (extensions, extras, names, order).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

struct NameChange {
  std::string from;  // a name, or an index when no object has that name
  std::string to;    // the new name (not empty)
};

struct PruneOptions {
  // Animation patterns: globs on names (* ? [abc]), or an index when no animation has that name.
  std::vector<std::string> keep_anim;  // keep only matching animations; empty: keep all
  std::vector<std::string> drop_anim;  // then drop matching ones
  std::vector<NameChange> rename_anim;
  std::vector<NameChange> rename_node;
  // Removes every skin, the nodes' "skin", the primitives' JOINTS_n/WEIGHTS_n and the channels of
  // nodes with nothing visible at or under them (no mesh, camera or extension): the former joints'
  // channels, also when bake-skin already removed the skin.
  bool drop_skins = false;
  // Removes nodes no scene reaches and nothing references, nodes in a scene that hold nothing (no
  // mesh, camera, extension or child) and nothing references, then meshes, skins, materials,
  // textures, samplers, images, accessors and bufferViews nothing uses.
  bool drop_unused = false;
};

// How many objects of each kind were removed, and what was renamed.
struct PruneReport {
  std::size_t animations = 0;
  std::size_t channels = 0;
  std::size_t nodes = 0;
  std::size_t meshes = 0;
  std::size_t skins = 0;
  std::size_t materials = 0;
  std::size_t textures = 0;
  std::size_t samplers = 0;
  std::size_t images = 0;
  std::size_t accessors = 0;
  std::size_t buffer_views = 0;
  std::size_t attributes = 0;  // JOINTS_n / WEIGHTS_n attributes removed
  // What was removed and renamed, in the order it applied, each animation or node named as the input
  // named it: "removed animation 'Walk'", "renamed animation 'Run' -> 'Walk'", "renamed node
  // 'b_Hip_01' -> 'hip'", "removed animation #2" (drop_skins left it without a channel).
  std::vector<std::string> changes;
  std::vector<Warning> warnings;  // e.g. animations left with no channel (removed)
};

// Applies, in this order: keep_anim/drop_anim (matched on the input's names), renames (OLD resolved
// in the input; the name a removed animation had is free for another), drop_skins, drop_unused. Accessors and
// bufferViews that the edits left unused go too (those the input left unused stay unless drop_unused). Errors (kUsage,
// pointer /animations or /nodes): a pattern or OLD that matches nothing, an empty NEW, a NEW that another animation
// already has, a rename of an animation that keep_anim/drop_anim removes. kUnsupported: an object would be removed
// while the file uses an extension that may reference objects of that kind where libanim does not look
// (gltf/object_refs.h), so no index is left dangling; the document is unchanged after any error.
Result<PruneReport> prune(Document& doc, const PruneOptions& options);

}  // namespace anim
