// Reading what a skin bake needs from a document: one skinned (or morph-only) primitive's vertex
// data, Draco-decoded or plain, and one skin's joints and inverse bind matrices.
// Invariants of a SkinnedPrimitive read here: every per-vertex array holds vertex_count elements
// (normals 3, tangents 4, morph targets 3 floats each; a target without NORMAL or TANGENT reads as
// zeros when the base has them), joints and weights hold per_vertex entries per vertex
// (JOINTS_0/WEIGHTS_0 first, then set 1; zeros for a morph-only read), and a Draco primitive has
// no morph targets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/draco.h"
#include "libanim/skin/skin.h"

namespace anim {

// Whether the primitive is read with its influences (a skinned node's mesh) or without (a mesh with
// morph targets and no skin: no JOINTS/WEIGHTS needed, none read or removed).
enum class PrimitiveUse { kSkinned, kMorphOnly };

// One primitive's vertex data as read from the file (before morphing, normalising and skinning).
struct SkinnedPrimitive {
  bool skinned = true;  // read as PrimitiveUse::kSkinned
  std::size_t vertex_count = 0;
  std::vector<float> positions, normals, tangents;
  std::vector<std::vector<float>> target_positions, target_normals, target_tangents;
  std::vector<std::uint32_t> joints;  // per_vertex per vertex, as in the file (not range-checked)
  std::vector<float> weights;
  int per_vertex = 4;
  bool draco = false;
  DecodedMesh decoded;  // Draco input: every attribute and the indices, to rewrite as plain data
};

// Morph-target arrays of a primitive (each vertex-sized, read once per baked instant).
std::size_t target_array_count(const SkinnedPrimitive& primitive);

// "/meshes/M/primitives/P".
std::string primitive_pointer(int mesh, std::size_t primitive);

// JOINTS_n or WEIGHTS_n.
bool is_influence(const std::string& semantic);
// The attributes skinning moves: POSITION, NORMAL, TANGENT.
bool is_skinned_semantic(const std::string& semantic);

// Primitive `primitive` of mesh `mesh` (both in range). kBadInput for missing POSITION or influences,
// JOINTS_1 without WEIGHTS_1, attribute counts that differ from POSITION's, a dangling or mistyped
// accessor, malformed targets; kUnsupported for JOINTS_2 (more than 8 influences), a Draco primitive
// with morph targets or with an attribute outside its Draco data.
Result<SkinnedPrimitive> read_skinned_primitive(const Document& doc, int mesh, std::size_t primitive, PrimitiveUse use);

// A primitive's influences ready for a skin, and what normalising their weights found.
struct SkinInfluences {
  Influences influences;
  WeightNormalisation normalisation;
};

// The one influence reader: the primitive's joints (read as kSkinned) checked against a skin of
// `joint_count` joints and stored as uint16, weights normalised (skin/normalise_weights). kBadInput at
// `where` (the primitive) + "/attributes/JOINTS_n" for a joint index past the skin, naming the skin
// as `skin` ("/skins/0 (of /nodes/3)").
Result<SkinInfluences> read_influences(const SkinnedPrimitive& primitive, std::size_t joint_count,
                                       const std::string& where, const std::string& skin);

// A skin's joints (node indices) and inverse bind matrices (identity when the skin has none).
struct SkinBinding {
  std::vector<int> joints;
  std::vector<glm::mat4> inverse_binds;
};

// Skin `index` (in range). kBadInput for an empty or malformed joint list or fewer inverse bind
// matrices than joints; kUnsupported for 65535 joints or more (joint indices are kept as uint16).
Result<SkinBinding> read_skin_binding(const Document& doc, int index);

}  // namespace anim
