// What anim-root and anim-clip share (kept beside ops/common.h while that file is being reorganised):
// the hips of a clip and the up axis as a node's parent sees it.
#pragma once

#include <glm/glm.hpp>

#include "libanim/gltf/scene_io.h"
#include "libanim/sample/pose.h"
#include "libanim/track/track.h"

namespace anim {

// glTF's up axis, +Y in scene space.
inline constexpr glm::vec3 kWorldUp{0.0f, 1.0f, 0.0f};

// The hips of a clip: the node with a translation channel nearest a scene root (the lowest node
// index among equals); -1 when no channel animates a translation.
int clip_hips(const NodeTree& tree, const Clip& clip);

// The world up axis in the frame of node `node`'s parent (unit), in pose `pose`; +Y for a root.
glm::vec3 up_in_parent_frame(const NodeTree& tree, const Pose& pose, int node);

}  // namespace anim
