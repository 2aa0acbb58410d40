// Poses: the local transforms (and morph weights) of every node at one instant of a clip (their
// world matrices: libanim/fk/local_to_world.h). The shared first step of every tool that needs "the pose of animation A
// at time T". Invariant: a Pose has one entry per node of the document it was made for, indexed by node.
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

}  // namespace anim
