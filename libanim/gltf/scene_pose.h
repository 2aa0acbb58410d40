// A document's scene at one instant of a clip: every node's world matrix, its pose, and the morph
// weights in effect on a mesh node (what a bake samples per frame); ScenePoser gives the same at a run
// of instants through ClipSampler.
// Invariant: nodes no channel animates keep their exact matrices (not a TRS decomposition of them).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/mat4x4.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/sample/clip_sampler.h"
#include "libanim/sample/pose.h"
#include "libanim/track/track.h"

namespace anim {

struct ScenePose {
  std::vector<glm::mat4> world;  // per node
  Pose pose;                     // the rest pose with the clip applied at the instant
};

// The scene at time t_s of `clip` (nullptr: the rest pose).
ScenePose pose_scene(const NodeTree& tree, const Clip* clip, float t_s);

// pose_scene(tree, &clip, t_s) at many instants, bit for bit, for players that sample every frame: the
// clip is sampled through a ClipSampler (cheapest at increasing or nearby instants), the tree is not
// copied per instant, and only the world matrices of nodes the clip moves (an animated node or a
// descendant of one) are recomputed, parents first. The tree and the clip outlive the poser and are
// not modified while it is in use.
class ScenePoser {
 public:
  ScenePoser(const NodeTree& tree, const Clip& clip);

  // The scene at t_s; the reference is valid until the next call.
  const ScenePose& at(float t_s);

  // The nodes whose world matrix can differ from the rest pose's, parents before children.
  const std::vector<int>& moving() const { return moving_; }

 private:
  ClipSampler sampler_;
  const std::vector<int>& parents_;
  std::vector<int> animated_;  // nodes with a translation, rotation or scale channel
  std::vector<int> moving_;
  std::vector<glm::mat4> local_;  // the tree's matrices, an animated node's replaced by its sampled TRS
  ScenePose scene_;
};

// The `targets` morph weights in effect on mesh node `node` (mesh `mesh`): the animated value in
// `pose`, else the node's "weights", else the mesh's, else 0. kBadInput for a stored weight that is
// not a finite float.
Result<std::vector<float>> morph_weights_at(const Document& doc, const Pose& pose, int node, int mesh,
                                            std::size_t targets);

}  // namespace anim
