// Skinning kernels: glTF joint matrices, weight normalisation, morph targets, and linear-blend (LBS)
// and dual-quaternion (DQS) skinning of positions, normals and tangents.
// Invariants: positions and normals hold 3 floats per vertex, tangents 4 (w is the handedness and is
// copied); an Influences holds `per_vertex` (4 or 8) joint indices and weights per vertex, every
// joint index < the number of joint matrices, weights normalised (or all zero: the vertex is copied
// unskinned: normalise_weights points it at the identity matrix every SkinPalette appends after the
// joints). Kernels take validated input and only assert it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace anim {

enum class SkinMethod {
  kLinear,          // the paper's weighted average of the joints' changes (glTF's formula)
  kDualQuaternion,  // blends rotations as unit dual quaternions: keeps volume at twisting joints
};

// The joint influences of one mesh: JOINTS_0/WEIGHTS_0 (per_vertex 4) or both sets (8).
struct Influences {
  int per_vertex = 4;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  std::size_t vertex_count() const { return per_vertex ? weights.size() / per_vertex : 0; }
};

struct WeightNormalisation {
  std::size_t zero_sum_vertices = 0;  // vertices left without influence (copied unskinned)
  std::size_t first_zero_sum_vertex = 0;
  std::size_t rescaled_vertices = 0;  // vertices whose sum differed from 1 by more than 1e-6
};

// Scales each vertex's weights to sum to 1. Negative weights count as zero (glTF forbids them). A
// vertex whose weights sum to zero gets the single influence `joint_count` with weight 1: the
// identity slot of a palette of joint_count joints, so it stays where the mesh puts it.
WeightNormalisation normalise_weights(Influences& influences, std::size_t joint_count);

// glTF: joint_matrix[j] = inverse(mesh node global) * joint global[j] * inverse_bind[j].
void joint_matrices(const glm::mat4& inverse_mesh_global, std::span<const glm::mat4> joint_globals,
                    std::span<const glm::mat4> inverse_binds, std::span<glm::mat4> out);

// base += sum_k weights[k] * targets[k] (every target the size of base); applied before skinning.
void apply_morph_targets(std::span<float> base, std::span<const std::span<const float>> targets,
                         std::span<const float> weights);

// One mesh's bind-space vertex data (the spans may be empty when the mesh has no such attribute).
struct SkinInput {
  std::span<const float> positions;
  std::span<const float> normals;
  std::span<const float> tangents;
  const Influences* influences = nullptr;
};

// Where the skinned data goes: the same sizes as the input (empty where the input is empty).
struct SkinOutput {
  std::span<float> positions;
  std::span<float> normals;
  std::span<float> tangents;
};

// Per-frame data prepared once from the joint matrices: the 3x4 matrices for LBS, the inverse
// transposes for normals when some joint is not a similarity of one common scale, and the dual
// quaternions and scales for DQS.
class SkinPalette {
 public:
  SkinPalette() = default;
  SkinPalette(std::span<const glm::mat4> joint_matrices, SkinMethod method);
  SkinMethod method() const { return method_; }
  std::size_t size() const { return count_; }  // joints, without the identity slot at index size()
  // Columns of joint j (x, y, z axes and translation), 4 floats each (the 4th ignored).
  const float* columns(std::size_t j) const { return matrices_.data() + j * 16; }
  const float* normal_columns(std::size_t j) const { return normal_matrices_.data() + j * 12; }
  bool separate_normal_matrices() const { return !normal_matrices_.empty(); }
  // Rotation quaternion (x, y, z, w), dual part (x, y, z, w), scale (x, y, z, pad) of joint j.
  const float* dual_quaternion(std::size_t j) const { return dual_.data() + j * 12; }
  bool has_scale() const { return has_scale_; }

 private:
  SkinMethod method_ = SkinMethod::kLinear;
  std::size_t count_ = 0;
  std::vector<float> matrices_;
  std::vector<float> normal_matrices_;
  std::vector<float> dual_;
  bool has_scale_ = false;
};

// Skins vertices [begin, end) of `in` into `out` with the palette's method. Normals and tangents are
// renormalised; tangent w is copied. Vertices whose weights are all zero are copied unchanged.
void skin_vertices(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out, std::size_t begin,
                   std::size_t end);

// The same over all vertices, split across `threads` threads (0: the hardware's count; small meshes
// run on the calling thread).
void skin_vertices_parallel(const SkinInput& in, const SkinPalette& palette, const SkinOutput& out, int threads);

// Runs job(i) for i in [0, count) on up to `threads` threads (0: the hardware's count), each thread
// taking a contiguous block; used to spread frames of a vertex-animation bake.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& job);

}  // namespace anim
