// The hips of a clip and the up axis in a parent frame.
#include "libanim/ops/locomotion.h"

#include <cmath>
#include <vector>

#include "libanim/fk/fk.h"

namespace anim {

int clip_hips(const NodeTree& tree, const Clip& clip) {
  int best = -1, best_depth = 0;
  for (const Channel& c : clip.channels) {
    if (c.path != TrackPath::kTranslation || c.node < 0 || c.node >= static_cast<int>(tree.parents.size())) continue;
    int depth = 0;
    for (int n = tree.parents[c.node]; n >= 0 && depth <= static_cast<int>(tree.parents.size()); n = tree.parents[n])
      ++depth;
    if (best < 0 || depth < best_depth || (depth == best_depth && c.node < best)) {
      best = c.node;
      best_depth = depth;
    }
  }
  return best;
}

glm::vec3 up_in_parent_frame(const NodeTree& tree, const Pose& pose, int node) {
  const int parent = tree.parents[node];
  if (parent < 0) return kWorldUp;
  std::vector<glm::mat4> world;
  world_matrices(tree.parents, pose.local, world);
  const glm::vec3 up = glm::inverse(glm::mat3(world[parent])) * kWorldUp;
  const float length = glm::length(up);
  return length > 0 && std::isfinite(length) ? up / length : kWorldUp;
}

}  // namespace anim
