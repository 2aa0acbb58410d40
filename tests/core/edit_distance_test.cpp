// The distance behind every "did you mean" (libanim/core/edit_distance.h): option names in the tools,
// animation names in the ops.
#include "libanim/core/edit_distance.h"

#include <gtest/gtest.h>

namespace anim {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("scale", "scale"), 0u);
  EXPECT_EQ(edit_distance("scael", "scale"), 1u);  // one swap, not two substitutions
  EXPECT_EQ(edit_distance("scle", "scale"), 1u);
  EXPECT_EQ(edit_distance("scalee", "scale"), 1u);
  EXPECT_EQ(edit_distance("scalf", "scale"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);  // OSA: a swapped pair is not edited again
}

}  // namespace
}  // namespace anim
