// Every place in a glTF document that names an accessor or a bufferView by index, visited once, so
// that reference counting and renumbering cannot miss one.
#pragma once

#include <functional>
#include <string_view>

#include "libanim/gltf/document.h"

namespace anim {

// Calls visit(ref) for each JSON integer that references an accessor (mesh attributes, indices,
// morph targets, skin inverse bind matrices, animation sampler input/output, GPU instancing).
void for_each_accessor_ref(Json& json, const std::function<void(Json& ref)>& visit);
// The same for bufferView references (accessors, sparse data, images, Draco primitives).
void for_each_buffer_view_ref(Json& json, const std::function<void(Json& ref)>& visit);

// True when every extension the document uses is one whose accessor and bufferView references
// libanim knows (so dropping and renumbering those objects is safe).
bool references_fully_known(const Json& json);

// Extensions libanim refuses because it cannot keep their data correct (e.g. EXT_meshopt_compression
// keeps bufferView data in other buffers); returns the first such name in extensionsUsed or "".
std::string_view unsupported_extension(const Json& json);

}  // namespace anim
