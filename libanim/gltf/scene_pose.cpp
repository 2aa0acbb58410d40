// Posing a document's node tree at one instant and reading the morph weights in effect.
#include "libanim/gltf/scene_pose.h"

#include <cfloat>
#include <cmath>
#include <string>

#include "libanim/fk/local_to_world.h"

namespace anim {

ScenePose pose_scene(const NodeTree& tree, const Clip* clip, float t_s) {
  ScenePose p;
  p.pose = rest_pose(tree);
  if (!clip) {
    p.world = world_matrices(tree);
    return p;
  }
  apply_clip(*clip, t_s, p.pose);
  // Nodes no channel animates keep their exact matrices; animated ones use the sampled TRS.
  NodeTree posed = tree;
  for (const Channel& c : clip->channels)
    if (c.node >= 0 &&
        (c.path == TrackPath::kTranslation || c.path == TrackPath::kRotation || c.path == TrackPath::kScale))
      posed.local_matrix[c.node] = to_matrix(p.pose.local[c.node]);
  p.world = world_matrices(posed);
  return p;
}

ScenePoser::ScenePoser(const NodeTree& tree, const Clip& clip)
    : sampler_(clip), parents_(tree.parents), local_(tree.local_matrix) {
  scene_.pose = rest_pose(tree);
  scene_.world = world_matrices(tree);
  const std::size_t n = tree.parents.size();
  std::vector<char> animated(n, 0), moves(n, 0);
  for (const Channel& c : clip.channels)
    if (c.node >= 0 &&
        (c.path == TrackPath::kTranslation || c.path == TrackPath::kRotation || c.path == TrackPath::kScale) &&
        !animated[c.node]) {
      animated[c.node] = 1;
      animated_.push_back(c.node);
    }
  // Parents before children, as world_matrices walks them.
  for (const int k : parents_first(tree.parents)) {
    const int parent = tree.parents[k];
    moves[k] = animated[k] || (parent >= 0 && moves[parent]);
    if (moves[k]) moving_.push_back(k);
  }
}

const ScenePose& ScenePoser::at(float t_s) {
  sampler_.sample(t_s, scene_.pose);
  for (const int node : animated_) local_[node] = to_matrix(scene_.pose.local[node]);
  // The FK pass world_matrices(tree) runs, over the nodes that move.
  local_to_world(
      parents_, moving_, [&](std::size_t k) -> const glm::mat4& { return local_[k]; }, scene_.world);
  return scene_;
}

Result<std::vector<float>> morph_weights_at(const Document& doc, const Pose& pose, int node, int mesh,
                                            std::size_t targets) {
  std::vector<float> w(targets, 0.0f);
  const std::vector<float>* animated =
      static_cast<std::size_t>(node) < pose.weights.size() && !pose.weights[node].empty() ? &pose.weights[node]
                                                                                          : nullptr;
  const Json* fixed = nullptr;
  std::string where;
  if (doc.json["nodes"][node].contains("weights")) {
    fixed = &doc.json["nodes"][node]["weights"];
    where = pointer_to("nodes", node) + "/weights";
  } else if (doc.json["meshes"][mesh].contains("weights")) {
    fixed = &doc.json["meshes"][mesh]["weights"];
    where = pointer_to("meshes", mesh) + "/weights";
  }
  for (std::size_t k = 0; k < targets; ++k) {
    if (animated && k < animated->size()) {
      w[k] = (*animated)[k];
    } else if (!animated && fixed && fixed->is_array() && k < fixed->size()) {
      // A double beyond float's range does not convert (undefined behaviour): checked first.
      const Json& v = (*fixed)[k];
      if (!v.is_number() || !(std::fabs(v.get<double>()) <= FLT_MAX))
        return bad_input_error("a morph weight must be a finite number", where + "/" + std::to_string(k));
      w[k] = static_cast<float>(v.get<double>());
    }
  }
  return w;
}

}  // namespace anim
