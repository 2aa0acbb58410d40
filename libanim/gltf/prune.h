// Dropping what an edit left unreferenced: morph-weight channels of nodes that lost their targets,
// skins no node uses any more, extension names no object uses any more.
// Invariant: everything kept keeps its order; indices into what was dropped are renumbered.
#pragma once

#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// Removes the channels that animate the "weights" of a node with nodes[node] != 0, then the samplers
// no channel uses (the rest renumbered, in order), then animations left with no channel (glTF
// requires one); "animations" is removed when none is left. kInternal from remove_objects (which
// cannot refuse what nothing references).
Result<void> remove_weight_channels(Json& json, const std::vector<char>& nodes);

// Removes skin s when no node uses it now and used_before[s] != 0 (a skin the input itself left
// unused stays); the nodes' "skin" indices are renumbered; "skins" is removed when none is left.
Result<void> remove_orphaned_skins(Json& json, const std::vector<char>& used_before);

// Adds `extension` to the top-level array `list` ("extensionsUsed", "extensionsRequired") or removes
// it; the array is removed when it becomes empty, and left as it is when nothing changes.
void set_extension_listed(Json& json, const char* list, const char* extension, bool listed);

}  // namespace anim
