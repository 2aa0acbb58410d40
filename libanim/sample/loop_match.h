// Finding a loop in a run of sampled poses: the pair of frames whose poses (joint positions relative
// to the hips, and their velocities) match best, for cutting a seamless cycle out of a long take.
// Invariant: frames are equally spaced in time and each holds the same number of points.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace anim {

// One frame: each joint's world position minus the hips' (metres, in the file's units).
using PoseFeatures = std::vector<glm::vec3>;

// The distance between frames a and b of `frames` (a + 1 and b + 1 must exist): the root mean square,
// over joints, of the position difference, plus the same of the difference of the frame-to-frame
// displacements (velocity times the frame step), so two poses passing with opposite motion differ.
double pose_distance(const std::vector<PoseFeatures>& frames, std::size_t a, std::size_t b);

struct LoopMatch {
  std::size_t from = 0;  // first frame of the cycle
  std::size_t to = 0;    // the frame that plays as `from` again (to - from frames per cycle)
  double distance = 0;   // pose_distance(from, to)
};

// The best loop with at least min_frames frames per cycle: the smallest pose_distance over pairs
// (a, b), b - a >= min_frames, b + 1 < frames.size(). Among pairs within `tie` of the best, the
// shortest cycle wins, then the earliest, so an exact cycle repeated twice gives one period.
// Preconditions: frames.size() >= min_frames + 2, min_frames >= 1; the caller bounds the work
// (frames.size()^2 / 2 distances).
LoopMatch find_loop(const std::vector<PoseFeatures>& frames, std::size_t min_frames, double tie);

}  // namespace anim
