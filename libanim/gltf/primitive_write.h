// Writing baked primitives into a document: plain (new FLOAT accessors for the moved attributes)
// or Draco-compressed, and morph targets that move one baked pose to another.
// Invariants: the returned primitive JSON keeps everything of the original (material, mode, extras,
// other attributes) but the skinned attributes, the influences of a skinned read and the targets;
// new accessors and bufferViews are appended, never replacing existing ones (the writer drops what
// nothing references any more).
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/draco.h"
#include "libanim/gltf/skinned_primitive.h"

namespace anim {

// The moved vertex data of one primitive: positions and normals 3 floats per vertex, tangents 4
// (either may be empty when the primitive has none).
struct VertexAttributes {
  std::vector<float> positions, normals, tangents;
};

// `original` with POSITION/NORMAL/TANGENT replaced by `moved`, influences (of a skinned read) and
// targets gone; a Draco input's other attributes and indices written out as plain accessors.
Json write_plain_primitive(Document& doc, const Json& original, const SkinnedPrimitive& data,
                           const VertexAttributes& moved);

// The same primitive compressed with Draco: every attribute but the influences, as floats; the
// accessors declare what a decoder produces (Draco merges vertices). The caller checks that the
// primitive is a triangle list. kBadInput (at `where`) for another attribute whose count differs
// from POSITION's or an index past the vertices; Draco's own errors at `where`; kInternal when the
// encoded data does not decode.
Result<Json> write_draco_primitive(Document& doc, const Json& original, const SkinnedPrimitive& data,
                                   const VertexAttributes& moved, const DracoEncodeOptions& options,
                                   const std::string& where);

// What a morph target written by write_morph_target holds.
enum class TargetAttributes {
  kAll,        // POSITION, and NORMAL and TANGENT when the pose has them
  kPositions,  // POSITION only (the base's normals are used at every weight)
};

// `to - from` over the xyz of each of `vertex_count` vertices of `stride` floats (3, or 4 for tangents,
// whose w is no morphable quantity): what a morph target from pose `from` to pose `to` holds.
std::vector<float> xyz_delta(std::span<const float> to, std::span<const float> from, int stride,
                             std::size_t vertex_count);

// A morph target (POSITION, NORMAL, TANGENT xyz as present in `now`, or POSITION only) holding
// `now - base` per vertex, in new accessors.
Json write_morph_target(Document& doc, const VertexAttributes& now, const VertexAttributes& base,
                        std::size_t vertex_count, TargetAttributes what = TargetAttributes::kAll);

// One attribute of a morph target whose xyz floats already lie in a buffer (append_to_buffer: a
// writer that stores frames as it makes them), with the per-component bounds glTF requires on
// POSITION (empty for the others).
struct StoredAttribute {
  BufferRange range;
  std::vector<float> min, max;
};

// A morph target over stored attributes, POSITION, NORMAL, TANGENT in this order (nullptr: absent),
// each as a FLOAT VEC3 accessor in a bufferView of its own: the JSON write_morph_target writes for
// the same values.
Json write_stored_morph_target(Document& doc, const std::array<const StoredAttribute*, 3>& attributes);

}  // namespace anim
