// Poses: the local transforms (and morph weights) of every node at one instant of a clip, and their
// world matrices. The shared first step of every tool that needs "the pose of animation A at time T".
// Invariant: a Pose has one entry per node of the document it was made for, indexed by node.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "libanim/math/transform.h"
#include "libanim/track/track.h"

namespace anim {

struct Pose {
  std::vector<Transform> local;             // per node
  std::vector<std::vector<float>> weights;  // per node: morph weights set by a weights channel (else empty)
};

// Overwrites, in `pose`, what the clip's channels animate at time t (seconds): translation, rotation,
// scale and weights of their nodes; nodes and paths no channel animates keep what `pose` had (pass the
// rest pose to get "rest pose plus this animation"). Pointer and other channels are ignored.
// Preconditions: the clip's tracks are valid and its channels' nodes index pose.local.
void apply_clip(const Clip& clip, float t, Pose& pose);

// World (scene) matrices of every node: world[i] = world[parent[i]] * M(local[i]); parents[i] = -1
// for roots. `parents` may list nodes in any order (parents need not come first).
void world_matrices(const std::vector<int>& parents, const std::vector<Transform>& local,
                    std::vector<glm::mat4>& world);

}  // namespace anim
