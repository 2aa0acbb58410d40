// The one reference engine of a glTF document: every place that names an object by index (core glTF
// and the extensions libanim knows), visited in one place for every kind, and the one removal of
// such objects with every reference renumbered (the writer, anim-prune and bake-skin all call it).
// The accessor and bufferView places are gltf/references.h's walkers, reached through here.
// Invariant: remove_objects keeps the order of what it keeps and never leaves a reference to a
// removed object (it refuses instead).
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

enum class ObjectKind {
  kNode,
  kMesh,
  kSkin,
  kMaterial,
  kTexture,
  kSampler,
  kImage,
  kAnimation,
  kCamera,
  kScene,
  kAccessor,
  kBufferView,
};

// The top-level array of the kind: "nodes", "meshes", ...
const char* collection_of(ObjectKind kind);

// Calls visit(ref) for each JSON integer that references an object of `kind`:
//   nodes: scenes[].nodes[], nodes[].children[], skins[].joints[] and skeleton, channel target node;
//   meshes: nodes[].mesh; skins: nodes[].skin; materials: primitives' material and their
//   KHR_materials_variants mappings; textures: every texture info under a material (an object
//   under a key ending in "Texture" with an integer "index", extensions included); samplers:
//   textures[].sampler; images: textures[].source and the source of KHR_texture_basisu,
//   EXT_texture_webp, EXT_texture_avif, MSFT_texture_dds; animations: none; cameras:
//   nodes[].camera; scenes: the top-level scene; accessors and bufferViews: gltf/references.h's
//   for_each_accessor_ref and for_each_buffer_view_ref.
// KHR_animation_pointer pointers ("/nodes/3/translation", "/materials/0/...") are visited as a
// temporary integer and rewritten when visit changes it.
void for_each_object_ref(Json& json, ObjectKind kind, const std::function<void(Json& ref)>& visit);

// The first extension of extensionsUsed that may reference objects of `kind` in places
// for_each_object_ref does not visit: one whose accessor and bufferView references
// gltf/references.h does not know, MSFT_lod (nodes,
// materials), EXT_lights_image_based (images), KHR_physics_rigid_bodies (nodes) or
// KHR_interactivity (every kind); "" when there is none, so removing such objects is safe.
std::string_view unvisited_reference_extension(const Json& json, ObjectKind kind);

// Which objects of `kind` something references (for_each_object_ref).
std::vector<bool> referenced_objects(Json& json, ObjectKind kind);

// Removes the objects of `kind` flagged in `drop` (one flag per object), renumbers every reference
// to the others and removes the collection when nothing is left. Returns how many were removed.
// kInternal when a reference to a removed object remains (callers remove those first) or `drop`
// has the wrong size; the document is unchanged then. (Buffers are not a kind: the writer lays
// them out anew from the bufferViews.)
Result<std::size_t> remove_objects(Json& json, ObjectKind kind, const std::vector<bool>& drop);

}  // namespace anim
