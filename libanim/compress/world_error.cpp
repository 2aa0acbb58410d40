// World-space error of transforms and the hierarchy figures of the error budget.
#include "libanim/compress/world_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace anim {

double spectral_norm(const glm::dmat3& m) {
  // The square root of the largest eigenvalue of the symmetric M^T M, in closed form (the
  // trigonometric solution of its characteristic cubic).
  const glm::dmat3 s = glm::transpose(m) * m;
  const double p1 = s[0][1] * s[0][1] + s[0][2] * s[0][2] + s[1][2] * s[1][2];
  const double q = (s[0][0] + s[1][1] + s[2][2]) / 3.0;
  if (p1 <= 1e-300) return std::sqrt(std::max({s[0][0], s[1][1], s[2][2], 0.0}));
  const double p2 =
      (s[0][0] - q) * (s[0][0] - q) + (s[1][1] - q) * (s[1][1] - q) + (s[2][2] - q) * (s[2][2] - q) + 2.0 * p1;
  const double p = std::sqrt(p2 / 6.0);
  const glm::dmat3 b = (s - q * glm::dmat3(1.0)) * (1.0 / p);
  const double r = std::clamp(glm::determinant(b) / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double largest = q + 2.0 * p * std::cos(phi);
  return std::sqrt(std::max(largest, 0.0));
}

double transform_error(const glm::mat4& a, const glm::mat4& b, double distance) {
  return transform_error(a, distance > 0 ? spectral_norm(glm::dmat3(a)) : 0.0, b, distance);
}

double transform_error(const glm::mat4& a, double a_stretch, const glm::mat4& b, double distance) {
  const glm::dvec3 d = glm::dvec3(b[3]) - glm::dvec3(a[3]);
  double error = glm::length(d);
  if (distance > 0 && a_stretch > 0) error += distance * spectral_norm(glm::dmat3(b) - glm::dmat3(a)) / a_stretch;
  return error;
}

HierarchyExtent measure_extent(const std::vector<int>& parents, std::span<const std::vector<glm::mat4>> worlds,
                               double distance) {
  const std::size_t n = parents.size();
  HierarchyExtent out;
  out.reach.assign(n, 0.0);
  out.parent_scale.assign(n, 0.0);
  out.own_scale.assign(n, std::numeric_limits<double>::infinity());
  for (const std::vector<glm::mat4>& world : worlds) {
    std::vector<double> stretch(n), shrink(n);
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dmat3 l(world[i]);
      stretch[i] = spectral_norm(l);
      // The smallest singular value: |det| / (product of the other two) >= |det| / stretch^2.
      shrink[i] = stretch[i] > 0 ? std::abs(glm::determinant(l)) / (stretch[i] * stretch[i]) : 0.0;
    }
    for (std::size_t node = 0; node < n; ++node) {
      const glm::dvec3 p(world[node][3]);
      out.parent_scale[node] = std::max(out.parent_scale[node], parents[node] >= 0 ? stretch[parents[node]] : 1.0);
      out.own_scale[node] = std::min(out.own_scale[node], shrink[node]);
      // Every ancestor's reach covers this node's origin. A bounded walk: parents form a tree.
      std::size_t steps = 0;
      for (int a = parents[node]; a >= 0 && steps <= n; a = parents[a], ++steps)
        out.reach[a] = std::max(out.reach[a], glm::length(p - glm::dvec3(world[a][3])));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.reach[i] += distance;
    if (!std::isfinite(out.own_scale[i])) out.own_scale[i] = 1.0;
  }
  return out;
}

std::vector<int> chain_counts(const std::vector<int>& parents, const std::vector<bool>& animated) {
  const std::size_t n = parents.size();
  // Depth order (parents before children) without assuming the node numbering has it.
  std::vector<int> depth(n, -1);
  const auto depth_of = [&](std::size_t node) {
    std::vector<std::size_t> path;
    std::size_t x = node;
    while (depth[x] < 0 && parents[x] >= 0 && path.size() <= n) {
      path.push_back(x);
      x = static_cast<std::size_t>(parents[x]);
    }
    if (depth[x] < 0) depth[x] = 0;
    for (auto it = path.rbegin(); it != path.rend(); ++it) depth[*it] = depth[parents[*it]] + 1;
  };
  for (std::size_t i = 0; i < n; ++i) depth_of(i);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  // up: animated nodes from the root down to the node (itself included); down: the most below it.
  std::vector<int> up(n, 0), down(n, 0);
  for (const std::size_t i : order) up[i] = (parents[i] >= 0 ? up[parents[i]] : 0) + (animated[i] ? 1 : 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::size_t i = *it;
    if (parents[i] >= 0) {
      const std::size_t p = static_cast<std::size_t>(parents[i]);
      down[p] = std::max(down[p], down[i] + (animated[i] ? 1 : 0));
    }
  }
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = up[i] + down[i];
  return out;
}

}  // namespace anim
