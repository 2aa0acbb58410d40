// New meshes, skins and embedded images from plain arrays (anim-import's scenes): every accessor and
// bufferView of them made here, through add_accessor and add_buffer_view.
// Invariants: the caller's arrays agree (scene.h's mesh invariants); an attribute array that is empty
// is not written; POSITION gets the min/max glTF requires.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "libanim/gltf/document.h"

namespace anim {

struct NewPrimitive {
  std::span<const float> positions, normals, uvs;  // 3, 3 and 2 floats per vertex
  std::span<const std::uint16_t> joints;           // 4 per vertex (JOINTS_0, UNSIGNED_SHORT)
  std::span<const float> weights;                  // 4 per vertex (WEIGHTS_0)
  std::span<const std::uint32_t> indices;          // triangles (UNSIGNED_INT, or UNSIGNED_SHORT when they fit)
  int material = -1;
};

// The primitive's JSON (mode TRIANGLES by default), its accessors appended to `doc`.
Json write_new_primitive(Document& doc, const NewPrimitive& primitive);

// A MAT4 FLOAT accessor over `matrices` (16 column-major floats each): a skin's inverseBindMatrices.
int add_matrix_accessor(Document& doc, std::span<const float> matrices);

// An image whose bytes (PNG or JPEG) lie in the buffer: appends it and returns its index.
int add_buffer_image(Document& doc, std::span<const std::uint8_t> bytes, const std::string& mime_type);

}  // namespace anim
