// Document-level Draco: decompressing every KHR_draco_mesh_compression primitive into plain accessors
// (the --no-draco of every tool), and decoding one primitive's attributes for readers such as bake-skin.
#pragma once

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/draco.h"

namespace anim {

// True when the primitive JSON carries a KHR_draco_mesh_compression object.
bool is_draco_primitive(const Json& primitive);

// True when any mesh primitive uses KHR_draco_mesh_compression.
bool has_draco_meshes(const Json& json);

// Decodes the Draco data of primitive `primitive` of mesh `mesh` into the formats its accessors declare.
Result<DecodedMesh> decode_draco_primitive(const Document& doc, int mesh, int primitive);

// Replaces every Draco primitive by plain accessors holding the decoded data (min/max recomputed,
// indices widened when their declared type is too small), and drops the extension from
// extensionsUsed/extensionsRequired. The compressed bufferViews are left unreferenced, so the writer
// drops them.
Result<void> decompress_draco_meshes(Document& doc);

}  // namespace anim
