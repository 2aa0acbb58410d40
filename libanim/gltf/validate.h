// The checks parse_document runs once, at load (the shape of cgltf_validate and fastgltf's validate()),
// so that no reader or op meets a JSON value of the wrong type, an index past the end of its
// collection, a node hierarchy that is not a forest, or data a glTF validator would reject.
// Invariants after validate_gltf_json succeeds (docs/reliability.md lists them for users):
// - every top-level collection is an array of objects; every `name` is a string, `extensions` an object;
// - every index libanim reads or renumbers (node, mesh, skin, camera, accessor, bufferView, buffer,
//   image, texture, sampler, material, scene) names an existing object;
// - accessors have a known componentType and type, a count >= 1, aligned offsets, bytes inside their
//   bufferView (against the buffer's declared byteLength) and well-formed sparse parts;
// - nodes form a forest (one parent at most, no cycle), TRS/matrix/weights are finite numbers of the
//   right arity; scenes list root nodes; skins list distinct joints with MAT4 FLOAT bind matrices;
// - animation channels name a sampler and a node, samplers a SCALAR FLOAT input with bounds and an
//   output whose type and count fit the channel's path.
// validate_buffer_data adds the checks that need buffer bytes (key times, min/max, sparse indices).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// kBadInput when arrays and objects in `text` nest deeper than kMaxJsonDepth; a linear scan that
// runs before any recursive parser sees the text (brackets inside strings do not count).
Result<void> check_json_depth(std::span<const std::uint8_t> text);

// Types, enums, ranges and references of every property libanim reads, from the JSON alone.
// kBadInput for invalid glTF, kUnsupported for valid glTF libanim cannot handle. The error's
// pointer names the offending value.
Result<void> validate_gltf_json(const Json& json);

// Bytes that reading the accessors without a bufferView would decode (they read as zeros, or come
// from Draco data: count x components as floats). kUnsupported, naming the accessor at which the
// sum passes the budget, when it exceeds `budget` (kMaxDecodedBytes for a whole document).
Result<std::size_t> implicit_accessor_bytes(const Json& json, std::size_t budget);

// The checks that need the buffers' bytes (run after they are loaded): animation input times
// finite, >= 0 and strictly increasing; declared min/max equal to the data (accessors with
// a bufferView or sparse part, not normalized); sparse indices strictly increasing
// and below the accessor's count.
Result<void> validate_buffer_data(const Document& doc);

// The parent of every node (-1 for a root) from the nodes' `children`, checked: indices in range, no
// node its own child or listed twice, one parent per node, no cycle. Linear in nodes + children.
Result<std::vector<int>> node_parents(const Json& json);

// "/meshes/0/primitives/1/attributes" + "/" + key with '~' and '/' escaped as a JSON pointer needs.
std::string pointer_append(const std::string& where, const std::string& key);

}  // namespace anim
