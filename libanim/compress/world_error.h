// World-space error of an animation's compressed copy, as ozz-animation and ACL measure it: how far
// each node's origin moves, plus how far a point `distance` away from it (the far end of a bone, a
// vertex of a rigid mesh) can move in the worst direction. And the hierarchy figures that turn one
// world-space tolerance into a tolerance per track (error_budget below).
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace anim {

// Largest singular value of m (the most it stretches any vector).
double spectral_norm(const glm::dmat3& m);

// How far world transform b strays from a: |origin_b - origin_a| plus `distance` times the largest
// change of a unit direction, ||A_b - A_a|| / ||A_a|| for the linear parts A (so `distance` is in world
// units whatever the node's scale).
double transform_error(const glm::mat4& a, const glm::mat4& b, double distance);
// The same with a's stretch, spectral_norm(glm::dmat3(a)), given (computed once where many transforms
// are compared with one a); bit for bit the value above.
double transform_error(const glm::mat4& a, double a_stretch, const glm::mat4& b, double distance);

// Per node, what one unit of error in its own tracks costs in world space at most (first order),
// over a set of sampled instants:
struct HierarchyExtent {
  // The farthest any descendant's origin (itself included) gets from the node's origin, plus
  // `distance`: a rotation error of theta radians at the node moves every far point by <= theta * reach.
  std::vector<double> reach;
  // The largest stretch of the parent's world matrix: a translation error e moves the subtree by
  // <= e * parent_scale.
  std::vector<double> parent_scale;
  // The smallest stretch of the node's own world matrix: a scale error ds moves far points by at
  // most ds / own_scale * reach (scale relative to the node's world scale).
  std::vector<double> own_scale;
};

// worlds[i] holds every node's world matrix at instant i; parents[n] = -1 for roots.
HierarchyExtent measure_extent(const std::vector<int>& parents, std::span<const std::vector<glm::mat4>> worlds,
                               double distance);

// For each node, the number of animated nodes on the longest root-to-leaf path through it (0 when
// no animated node shares a path with it). Giving each animated node tolerance / chain_counts keeps
// the sum along every path, and with it the error at every leaf, within tolerance.
std::vector<int> chain_counts(const std::vector<int>& parents, const std::vector<bool>& animated);

}  // namespace anim
