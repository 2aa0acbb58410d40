// Every place in a glTF document that names a node, mesh, skin, material, texture, sampler, image or
// animation by index (core glTF and the extensions libanim knows), visited in one place, and the
// removal of such objects with every reference renumbered. The accessor and bufferView references
// are gltf/references.h's.
// Invariant: remove_objects keeps the order of what it keeps and never leaves a reference to a
// removed object (it refuses instead).
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

enum class ObjectKind { kNode, kMesh, kSkin, kMaterial, kTexture, kSampler, kImage, kAnimation };

// The top-level array of the kind: "nodes", "meshes", ...
const char* collection_of(ObjectKind kind);

// Calls visit(ref) for each JSON integer that references an object of `kind`:
//   nodes: scenes[].nodes[], nodes[].children[], skins[].joints[] and skeleton, channel target node;
//   meshes: nodes[].mesh; skins: nodes[].skin; materials: primitives' material and their
//   KHR_materials_variants mappings; textures: every texture info under a material (an object
//   under a key ending in "Texture" with an integer "index", extensions included); samplers:
//   textures[].sampler; images: textures[].source and the source of KHR_texture_basisu,
//   EXT_texture_webp, EXT_texture_avif, MSFT_texture_dds; animations: none.
// KHR_animation_pointer pointers ("/nodes/3/translation", "/materials/0/...") are visited as a
// temporary integer and rewritten when visit changes it.
void for_each_object_ref(Json& json, ObjectKind kind, const std::function<void(Json& ref)>& visit);

// The first extension of extensionsUsed that may reference objects of `kind` in places
// for_each_object_ref does not visit: one that gltf/references.h does not know, MSFT_lod (nodes,
// materials), EXT_lights_image_based (images), KHR_physics_rigid_bodies (nodes) or
// KHR_interactivity (every kind); "" when there is none, so removing such objects is safe.
std::string_view unvisited_reference_extension(const Json& json, ObjectKind kind);

// Which objects of `kind` something references (for_each_object_ref).
std::vector<bool> referenced_objects(Json& json, ObjectKind kind);

// Removes the objects of `kind` flagged in `drop` (one flag per object), renumbers every reference
// to the others and removes the collection when nothing is left. Returns how many were removed.
// kInternal when a reference to a removed object remains (callers remove those first) or `drop`
// has the wrong size; the document is unchanged then.
Result<std::size_t> remove_objects(Json& json, ObjectKind kind, const std::vector<bool>& drop);

// The same for accessors and bufferViews, through gltf/references.h's walkers.
enum class DataKind { kAccessor, kBufferView };
Result<std::size_t> remove_data_objects(Json& json, DataKind kind, const std::vector<bool>& drop);

}  // namespace anim
