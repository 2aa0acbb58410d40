// A document's scene at one instant of a clip: every node's world matrix, its pose, and the morph
// weights in effect on a mesh node (what a bake samples per frame).
// Invariant: nodes no channel animates keep their exact matrices (not a TRS decomposition of them).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/mat4x4.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/sample/pose.h"
#include "libanim/track/track.h"

namespace anim {

struct ScenePose {
  std::vector<glm::mat4> world;  // per node
  Pose pose;                     // the rest pose with the clip applied at the instant
};

// The scene at time t_s of `clip` (nullptr: the rest pose).
ScenePose pose_scene(const NodeTree& tree, const Clip* clip, float t_s);

// The `targets` morph weights in effect on mesh node `node` (mesh `mesh`): the animated value in
// `pose`, else the node's "weights", else the mesh's, else 0. kBadInput for a stored weight that is
// not a finite float.
Result<std::vector<float>> morph_weights_at(const Document& doc, const Pose& pose, int node, int mesh,
                                            std::size_t targets);

}  // namespace anim
