// Law of cosines for the joint's angle, then the whole chain turned onto the target.
#include "libanim/ik/two_bone.h"

#include <algorithm>
#include <cmath>

#include <glm/gtx/quaternion.hpp>

namespace anim {

TwoBoneSolution solve_two_bone(const glm::dvec3& root, const glm::dvec3& joint, const glm::dvec3& end,
                               const glm::dvec3& target, const glm::dvec3& bend) {
  TwoBoneSolution s;
  const double l1 = glm::length(joint - root), l2 = glm::length(end - joint);
  const double want = glm::length(target - root);
  if (!(l1 > 0) || !(l2 > 0) || !(want > 0)) {
    s.reached = false;
    return s;
  }
  const double lo = std::fabs(l1 - l2), hi = l1 + l2;
  s.reached = want >= lo && want <= hi;
  const double d = std::clamp(want, lo, hi);
  // The joint's interior angle for distance d, between the segment back to the root and the one on.
  const double cos_angle = std::clamp((l1 * l1 + l2 * l2 - d * d) / (2.0 * l1 * l2), -1.0, 1.0);
  const double angle = std::acos(cos_angle);
  const glm::dvec3 back = glm::normalize(root - joint);
  const glm::dvec3 on = glm::normalize(end - joint);
  glm::dvec3 side = on - glm::dot(on, back) * back;  // in the chain's plane, towards the end
  if (glm::length(side) < 1e-9) side = bend - glm::dot(bend, back) * back;
  if (glm::length(side) < 1e-12) {
    s.reached = false;
    return s;
  }
  side = glm::normalize(side);
  const glm::dvec3 new_on = std::cos(angle) * back + std::sin(angle) * side;
  s.lower = glm::rotation(on, new_on);
  const glm::dvec3 new_end = joint + l2 * new_on;
  s.upper = glm::rotation(glm::normalize(new_end - root), glm::normalize(target - root));
  return s;
}

}  // namespace anim
