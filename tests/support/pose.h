// Test helper: two whole-document poses equal within a tolerance (rotations up to sign).
#pragma once

#include "libanim/sample/pose.h"
#include "support/near.h"

namespace anim::test {

inline ::testing::AssertionResult same_pose(const Pose& a, const Pose& b, float tol) {
  for (std::size_t n = 0; n < a.local.size(); ++n) {
    if (auto r = vec_near(a.local[n].translation, b.local[n].translation, tol); !r) return r << " (node " << n << " T)";
    if (auto r = quat_equal_up_to_sign(a.local[n].rotation, b.local[n].rotation, tol); !r)
      return r << " (node " << n << " R)";
    if (auto r = vec_near(a.local[n].scale, b.local[n].scale, tol); !r) return r << " (node " << n << " S)";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace anim::test
