// The FBX and Collada reader: Debian's assimp parses the file, this module turns its aiScene into the
// plain ImportedScene of scene.h, converted to glTF's axes (+Y up, front +Z) and metres.
// Built as a library of its own (anim_assimp), linked into anim-import and its tests only, so that no
// other tool loads assimp at start-up; ops/import reaches it through ImportOptions::read_scene.
// Invariants: the result satisfies scene.h's invariants and holds no FBX pivot helper node (assimp's
// `X_$AssimpFbx$_...` chains are multiplied into X, keyed ones into X's keys); node, key and vertex
// counts are within libanim/core/limits.h; assimp's exceptions never leave read_assimp_scene.
#pragma once

#include <cstdint>
#include <span>

#include "libanim/core/result.h"
#include "libanim/import/scene.h"

namespace anim {

// Reads `bytes` with assimp. Errors: kBadInput for a file assimp refuses (its message), a bone or a
// keyed node that names no node, a scene with no mesh and no animation; kUnsupported past the work
// limits (kMaxImportJoints nodes, kMaxImportDepth levels, kMaxKeysPerTrack keys in one track,
// kMaxTotalKeys keys, kMaxDecodedBytes of vertex data, 32 pivot helpers above one node), for an axis
// system that mirrors or a translated root.
Result<ImportedScene> read_assimp_scene(std::span<const std::uint8_t> bytes, SceneFormat format);

}  // namespace anim
