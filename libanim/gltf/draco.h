// Draco (KHR_draco_mesh_compression) decoding and encoding of one mesh primitive, at the byte level.
// Invariant: decoded attribute bytes are tightly packed little-endian glTF elements of the requested
// accessor format, so they can be stored in a bufferView as they are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/constants.h"

namespace anim {

// One attribute to pull out of a Draco buffer: the glTF semantic, the Draco unique id that the
// extension's "attributes" map gives for it, and the accessor format the glTF JSON declares.
struct DracoAttributeRequest {
  std::string semantic;  // "POSITION", "JOINTS_0", ...
  int draco_id = -1;
  int component_type = kComponentFloat;
  int components = 3;  // 1 (SCALAR) .. 4 (VEC4); MAT types are not used by Draco
  bool normalized = false;
};

struct DecodedAttribute {
  std::string semantic;
  int component_type = kComponentFloat;
  int components = 3;
  bool normalized = false;
  std::vector<std::uint8_t> bytes;  // vertex_count * components * component size
};

struct DecodedMesh {
  std::size_t vertex_count = 0;
  std::vector<std::uint32_t> indices;        // triangle list, 3 per face
  std::vector<DecodedAttribute> attributes;  // in the order requested
};

// Decodes a Draco mesh. Errors (code kBadInput): not a Draco mesh (point clouds are rejected),
// a requested id missing from the Draco data, a component count that does not match.
Result<DecodedMesh> decode_draco_mesh(std::span<const std::uint8_t> compressed,
                                      const std::vector<DracoAttributeRequest>& attributes);

struct DracoEncodeOptions {
  int position_bits = 14;  // quantisation of POSITION; 0 keeps floats lossless
  int normal_bits = 10;
  int texcoord_bits = 12;
  int generic_bits = 12;  // other float attributes (tangents, weights, colours)
  int speed = 5;          // Draco's 0 (best compression) .. 10 (fastest)
};

struct EncodedDraco {
  std::vector<std::uint8_t> bytes;
  std::vector<std::pair<std::string, int>> attribute_ids;  // semantic -> Draco unique id, input order
};

// Encodes a triangle mesh (indices required) with the given attributes.
// Draco merges identical vertices, may split non-manifold ones and reorders them, so the vertex count
// of the decoded result (which the glTF accessors must declare) can differ from mesh.vertex_count.
// Errors: kUsage for options out of range, kBadInput for an inconsistent mesh.
Result<EncodedDraco> encode_draco_mesh(const DecodedMesh& mesh, const DracoEncodeOptions& options);

// True when the bytes start with the Draco bitstream magic "DRACO"; a cheap check before decoding.
bool has_draco_magic(std::span<const std::uint8_t> bytes);

}  // namespace anim
