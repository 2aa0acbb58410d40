// The helpers ops share (ops/common.h): the one resolution of animation names (exact, listed and
// suggested when nothing matches), of an animation an op needs exactly one of (the only one taken,
// several listed by index and name) and the start pose that takes it.
#include "libanim/ops/common.h"

#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "support/assets.h"
#include "support/gltf_builder.h"

namespace anim::test {
namespace {

Document named_animations(const std::vector<std::string>& names) {
  Document doc;
  doc.json = Json{{"asset", {{"version", "2.0"}}}, {"animations", Json::array()}};
  for (const std::string& name : names)
    doc.json["animations"].push_back(name.empty() ? Json::object() : Json{{"name", name}});
  return doc;
}

TEST(FindAnimation, FindsByNameThenByIndex) {
  const Document doc = named_animations({"Walk", "", "2", "Run"});
  EXPECT_EQ(*find_animation(doc, "Walk"), 0);
  EXPECT_EQ(*find_animation(doc, "Run"), 3);
  EXPECT_EQ(*find_animation(doc, "1"), 1);
  EXPECT_EQ(*find_animation(doc, "2"), 2);  // the name "2" and index 2 agree
  const Document numbered = named_animations({"1", "Walk"});
  EXPECT_EQ(*find_animation(numbered, "1"), 0);  // a name wins over an index
  EXPECT_EQ(*find_animation(numbered, "0"), 0);
}

TEST(FindAnimation, ListsTheAvailableNamesWhenNothingMatches) {
  const Document doc = named_animations({"Walk", "", "Run"});
  EXPECT_TRUE(fails_with(find_animation(doc, "Jump"), ErrorCode::kUsage, "/animations",
                         "no animation 'Jump': the file has 3 animations (#0 'Walk', #1, #2 'Run')"));
  EXPECT_TRUE(fails_with(find_animation(doc, "3"), ErrorCode::kUsage, "/animations", "no animation '3'"));
  EXPECT_TRUE(fails_with(find_animation(doc, "99999999999999999999"), ErrorCode::kUsage, "/animations",
                         "no animation '99999999999999999999'"));
  EXPECT_TRUE(fails_with(find_animation(named_animations({}), "0"), ErrorCode::kUsage, "/animations",
                         "no animation '0': the file has no animations"));
}

TEST(SelectAnimations, SelectsAllOrTheOneNamed) {
  const Document doc = named_animations({"Walk", "Run", "Idle"});
  EXPECT_EQ(*select_animations(doc, ""), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(*select_animations(doc, "Run"), (std::vector<int>{1}));
  EXPECT_EQ(*select_animations(doc, "2"), (std::vector<int>{2}));
  EXPECT_TRUE(fails_with(select_animations(doc, "Jump"), ErrorCode::kUsage, "/animations", "no animation 'Jump'"));
  EXPECT_TRUE(select_animations(named_animations({}), "")->empty());
}

TEST(FindAnimation, SuggestsANearNameInTheOnePlaceNamesAreResolved) {
  const Document doc = named_animations({"Survey", "Walk", "", "Run"});
  // Exact match only: another case is no match, and is suggested.
  EXPECT_TRUE(fails_with(find_animation(doc, "walk"), ErrorCode::kUsage, "/animations",
                         "no animation 'walk' (did you mean 'Walk'?): the file has 4 animations (#0 'Survey', #1 "
                         "'Walk', #2, #3 'Run')"));
  EXPECT_TRUE(fails_with(find_animation(doc, "Wlak"), ErrorCode::kUsage, "/animations", "(did you mean 'Walk'?)"));
  EXPECT_TRUE(fails_with(find_animation(doc, "SURVY"), ErrorCode::kUsage, "/animations", "(did you mean 'Survey'?)"));
  EXPECT_TRUE(fails_with(select_animations(doc, "Runn"), ErrorCode::kUsage, "/animations", "(did you mean 'Run'?)"));
  // Three edits, or a name as short as its edits: no suggestion.
  EXPECT_EQ(find_animation(doc, "Jump").error().message.find("did you mean"), std::string::npos);
  EXPECT_EQ(find_animation(doc, "W").error().message.find("did you mean"), std::string::npos);
  EXPECT_EQ(animation_suggestion(doc, "Jog"), "");
  EXPECT_EQ(animation_suggestion(doc, "rUN"), " (did you mean 'Run'?)");
  EXPECT_EQ(animation_suggestion(named_animations({}), "Walk"), "");
}

TEST(FindAnimation, ListsAnimationsByIndexAndName) {
  EXPECT_EQ(animation_list(named_animations({"Walk", "", "Run"})), "#0 'Walk', #1, #2 'Run'");
  EXPECT_EQ(animations_available(named_animations({"Walk"})), ": the file has 1 animation (#0 'Walk')");
  EXPECT_EQ(animations_available(named_animations({})), ": the file has no animations");
}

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
