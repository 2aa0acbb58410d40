// Writing baked primitives into a document: plain (new FLOAT accessors for the moved attributes)
// or Draco-compressed, and morph targets that move one baked pose to another.
// Invariants: the returned primitive JSON keeps everything of the original (material, mode, extras,
// other attributes) but the skinned attributes, the influences of a skinned read and the targets;
// new accessors and bufferViews are appended, never replacing existing ones (the writer drops what
// nothing references any more).
#pragma once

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

// A morph target (POSITION, NORMAL, TANGENT xyz as present in `now`, or POSITION only) holding
// `now - base` per vertex, in new accessors.
Json write_morph_target(Document& doc, const VertexAttributes& now, const VertexAttributes& base,
                        std::size_t vertex_count, TargetAttributes what = TargetAttributes::kAll);

}  // namespace anim
