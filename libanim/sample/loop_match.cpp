// The loop search: every pair of frames far enough apart, compared by pose and velocity.
#include "libanim/sample/loop_match.h"

#include <cassert>
#include <cmath>
#include <limits>

namespace anim {

double pose_distance(const std::vector<PoseFeatures>& frames, std::size_t a, std::size_t b) {
  assert(a + 1 < frames.size() && b + 1 < frames.size());
  const PoseFeatures& pa = frames[a];
  const PoseFeatures& pb = frames[b];
  const PoseFeatures& na = frames[a + 1];
  const PoseFeatures& nb = frames[b + 1];
  double position = 0, velocity = 0;
  for (std::size_t j = 0; j < pa.size(); ++j) {
    const glm::dvec3 dp = glm::dvec3(pa[j]) - glm::dvec3(pb[j]);
    const glm::dvec3 dv = (glm::dvec3(na[j]) - glm::dvec3(pa[j])) - (glm::dvec3(nb[j]) - glm::dvec3(pb[j]));
    position += glm::dot(dp, dp);
    velocity += glm::dot(dv, dv);
  }
  const double n = pa.empty() ? 1.0 : static_cast<double>(pa.size());
  return std::sqrt(position / n) + std::sqrt(velocity / n);
}

LoopMatch find_loop(const std::vector<PoseFeatures>& frames, std::size_t min_frames, double tie) {
  assert(min_frames >= 1 && frames.size() >= min_frames + 2);
  const std::size_t last = frames.size() - 1;  // b + 1 <= last
  // Best distance per cycle length, then the shortest length within `tie` of the overall best.
  std::vector<LoopMatch> best(last, LoopMatch{0, 0, std::numeric_limits<double>::infinity()});
  double overall = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a + min_frames < last; ++a)
    for (std::size_t b = a + min_frames; b < last; ++b) {
      const double d = pose_distance(frames, a, b);
      LoopMatch& slot = best[b - a];
      if (d < slot.distance) slot = {a, b, d};
      if (d < overall) overall = d;
    }
  for (std::size_t length = min_frames; length < last; ++length)
    if (best[length].distance <= overall + tie) return best[length];
  return best[min_frames];
}

}  // namespace anim
