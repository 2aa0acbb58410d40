// Analytic two-bone IK (a leg: hip, knee, ankle): the two world-space rotations that put the end of a
// two-segment chain on a target, the segments' lengths kept, the bend staying in the chain's plane.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anim {

struct TwoBoneSolution {
  glm::dquat upper{1.0, 0.0, 0.0, 0.0};  // applied (on the left) to the upper bone's world rotation, about `root`
  glm::dquat lower{1.0, 0.0, 0.0, 0.0};  // applied to the lower bone's world rotation after `upper`
  bool reached = true;  // false: the target is out of reach (the chain points at it, straight or folded)
};

// root, joint, end: the chain's world positions (hip, knee, ankle). `bend` is the direction the end
// swings to when a straight chain bends (a leg: backwards), used only where the chain has no plane
// of its own. The new end is root + upper * (lower * (end - joint) + (joint - root)), on `target`
// within rounding when reached.
TwoBoneSolution solve_two_bone(const glm::dvec3& root, const glm::dvec3& joint, const glm::dvec3& end,
                               const glm::dvec3& target, const glm::dvec3& bend);

}  // namespace anim
