// The ground part of a transform, what root motion moves onto a root node: its travel along the ground
// (or along every axis) and its turning about the up axis (swing-twist decomposition).
// Invariant: the up axis is a unit vector; the ground part's rotation is a twist about it (identity
// without `yaw`) and its scale is 1, so compose(ground, rest) is exact and inverse(ground) is exact.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/math/transform.h"

namespace anim {

// Which axes of the travel the ground part takes: the two perpendicular to up (the up-down bobbing
// stays where it was), or all three.
enum class GroundAxes { kGround, kAll };
// Whether the ground part takes the turning about the up axis too.
enum class GroundYaw { kNo, kYes };

// The twist of unit quaternion q about unit axis `up` (q = swing * twist with the swing's axis
// perpendicular to up), with w >= 0; the identity when q turns up by half a turn (no twist defined).
glm::quat twist_about(const glm::quat& q, const glm::vec3& up);

// The signed angle (radians, -pi..pi) of a twist about `up` (twist_about's result).
double twist_angle_rad(const glm::quat& twist, const glm::vec3& up);

// The ground part of t: translation t.translation with its up component removed (kGround) or kept
// (kAll); rotation twist_about(t.rotation, up) with kYes, else the identity; scale 1.
Transform ground_part(const Transform& t, const glm::vec3& up, GroundAxes axes, GroundYaw yaw);

}  // namespace anim
