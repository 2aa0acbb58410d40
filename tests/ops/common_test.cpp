// The helpers ops share (ops/common.h): the one resolution of an animation an op needs exactly one of
// (the only one taken, several listed by index and name) and the start pose that takes it.
#include "libanim/ops/common.h"

#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "support/assets.h"

namespace anim::test {
namespace {

TEST(ResolveAnimation, TheOnlyAnimationIsTheDefault) {
  const Document single = load_asset(asset("BoxAnimated/glTF-Binary/BoxAnimated.glb"));
  EXPECT_EQ(*resolve_animation(single, "", "`animation`"), 0);
  const Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  EXPECT_EQ(*resolve_animation(fox, "Run", "`animation`"), 2);
  EXPECT_EQ(*resolve_animation(fox, "1", "`animation`"), 1);
}

TEST(ResolveAnimation, SeveralAreListedByIndexAndName) {
  Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  auto r = resolve_animation(fox, "", "`animation`");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().pointer, "/animations");
  EXPECT_EQ(r.error().message, "`animation` is needed: the file has 3 animations (#0 'Survey', #1 'Walk', #2 'Run')");
  fox.json["animations"][1].erase("name");  // an animation without a name is its index alone
  EXPECT_EQ(resolve_animation(fox, "", "`from.animation`").error().message,
            "`from.animation` is needed: the file has 3 animations (#0 'Survey', #1, #2 'Run')");
}

TEST(ResolveAnimation, NoneIsAUsageError) {
  Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  fox.json.erase("animations");
  auto r = only_animation(fox, "`at_s` needs `animation`");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "`at_s` needs `animation`, and the file has no animations");
}

TEST(StartPose, ATimeTakesTheOnlyAnimation) {
  const Document box = load_asset(asset("BoxAnimated/glTF-Binary/BoxAnimated.glb"));
  auto rest = start_pose(box, "", std::nullopt);
  ASSERT_TRUE(rest.has_value()) << rest.error().message;
  EXPECT_EQ(rest->animation, -1);
  auto timed = start_pose(box, "", 1.0);
  ASSERT_TRUE(timed.has_value()) << timed.error().message;
  EXPECT_EQ(timed->animation, 0);
  auto named = start_pose(box, "0", 1.0);
  ASSERT_TRUE(named.has_value());
  ASSERT_EQ(timed->pose.local.size(), named->pose.local.size());
  for (std::size_t n = 0; n < named->pose.local.size(); ++n) {
    EXPECT_EQ(timed->pose.local[n].translation, named->pose.local[n].translation) << n;
    EXPECT_EQ(timed->pose.local[n].rotation, named->pose.local[n].rotation) << n;
  }
  // Needed without a time (a target node the animation moves): the only one too.
  auto needed = start_pose(box, "", std::nullopt, "`target_node` needs `animation`");
  ASSERT_TRUE(needed.has_value());
  EXPECT_EQ(needed->animation, 0);
}

TEST(StartPose, ATimeOnSeveralAnimationsListsThem) {
  const Document fox = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  auto r = start_pose(fox, "", 0.5);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message,
            "`at_s` needs `animation` (the rest pose has no time): the file has 3 animations (#0 'Survey', #1 "
            "'Walk', #2 'Run')");
  auto needed = start_pose(fox, "", std::nullopt, "`target_node` needs `animation`, the animation that moves the node");
  ASSERT_FALSE(needed.has_value());
  EXPECT_NE(needed.error().message.find("`target_node` needs `animation`, the animation that moves the node: the "
                                        "file has 3 animations"),
            std::string::npos)
      << needed.error().message;
}

}  // namespace
}  // namespace anim::test
