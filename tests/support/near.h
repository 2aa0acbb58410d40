// Shared test helpers: named tolerances with units, and near-equality for vectors and quaternions.
#pragma once

#include <cmath>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anim::test {

inline constexpr float kPositionTolerance_m = 1e-5f;  // positions, metres
inline constexpr float kTimeTolerance_s = 1e-6f;      // key times, seconds
inline constexpr float kUnitTolerance = 1e-6f;        // dimensionless values (quaternion components)
inline constexpr float kLooseTolerance = 1e-4f;       // after long chains of float maths

inline ::testing::AssertionResult vec_near(const glm::vec3& a, const glm::vec3& b, float tol) {
  if (glm::length(a - b) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y
                                       << ", " << b.z << "), tolerance " << tol;
}

// q and -q are the same rotation.
inline ::testing::AssertionResult quat_equal_up_to_sign(const glm::quat& a, const glm::quat& b, float tol) {
  const float d = std::min(glm::length(glm::vec4(a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w)),
                           glm::length(glm::vec4(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w)));
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "quat(w=" << a.w << ", " << a.x << ", " << a.y << ", " << a.z
                                       << ") vs quat(w=" << b.w << ", " << b.x << ", " << b.y << ", " << b.z
                                       << "), tolerance " << tol;
}

inline ::testing::AssertionResult mat_near(const glm::mat4& a, const glm::mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::fabs(a[c][r] - b[c][r]) > tol)
        return ::testing::AssertionFailure() << "matrices differ at [" << c << "][" << r << "]: " << a[c][r] << " vs "
                                             << b[c][r] << ", tolerance " << tol;
  return ::testing::AssertionSuccess();
}

}  // namespace anim::test
