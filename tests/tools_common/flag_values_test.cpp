// Tests for the option-value parsers of tools/common/flag_values.h: what each accepts, and one
// case per rejection with the fragment of its message.
#include "tools/common/flag_values.h"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace anim::tools {
namespace {

// The error message of a parse that must fail with kUsage ("" and a test failure when it succeeds).
template <typename T>
std::string usage_message(const Result<T>& r) {
  EXPECT_FALSE(r.has_value());
  if (r.has_value()) return "";
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  return r.error().message;
}

TEST(ParseNumber, AcceptsDecimalNumbers) {
  EXPECT_EQ(*parse_number("0", "--x"), 0.0);
  EXPECT_EQ(*parse_number("-2.5", "--x"), -2.5);
  EXPECT_EQ(*parse_number("+.5e-1", "--x"), 0.05);
  EXPECT_EQ(*parse_number("3.", "--x"), 3.0);
  EXPECT_EQ(*parse_number("1e-400", "--x"), 0.0);  // underflow is a small number, not an error
}

TEST(ParseNumber, RefusesEverythingElseNamingTheOption) {
  for (const char* text :
       {"", "0x10", "inf", "-nan", "infinity", " 1", "1 ", "1e", "e5", "1..2", "--1", "1e5.5", "١"}) {
    const auto v = parse_number(text, "--angle");
    ASSERT_FALSE(v.has_value()) << text;
    EXPECT_EQ(v.error().code, ErrorCode::kUsage);
    EXPECT_EQ(v.error().message.rfind("--angle: ", 0), 0u) << v.error().message;
  }
  EXPECT_NE(parse_number("", "--angle").error().message.find("empty"), std::string::npos);
  EXPECT_NE(parse_number("1e400", "--angle").error().message.find("out of the range"), std::string::npos);
}

TEST(IsDecimal, WholeNumbersHaveDigitsOnly) {
  EXPECT_TRUE(is_decimal("-010", true));
  EXPECT_TRUE(is_decimal("1.5e3", false));
  EXPECT_FALSE(is_decimal("1.5", true));
  EXPECT_FALSE(is_decimal("1e3", true));
  EXPECT_FALSE(is_decimal("+", true));
}

TEST(ParseNumbers, ListsUseTheSameGrammar) {
  EXPECT_EQ(*parse_numbers("1,-2,3.5", 3, "--axis"), (std::vector<double>{1, -2, 3.5}));
  for (const char* bad : {"0x1,0,0", "1,,0", "1, 0,0", "1,0", "1,0,0,0"})
    EXPECT_NE(usage_message(parse_numbers(bad, 3, "--axis")).find("is not 3 finite numbers separated by commas"),
              std::string::npos)
        << bad;
}

TEST(ParseVec3, KeepsFloatRange) {
  const auto v = parse_vec3("1,-2,3e38", "--target");
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, glm::vec3(1.0f, -2.0f, 3e38f));
  EXPECT_EQ(usage_message(parse_vec3("1,2,1e39", "--target")), "--target must be within float range");
  EXPECT_NE(usage_message(parse_vec3("1,2", "--axis")).find("--axis: '1,2' is not 3"), std::string::npos);
}

TEST(ParseTimeRange, FromColonTo) {
  const auto r = parse_time_range("0.5:-1", "--trim");
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->from_s, 0.5);
  EXPECT_EQ(r->to_s, -1.0);
  EXPECT_EQ(usage_message(parse_time_range("0.5", "--trim")), "--trim takes FROM:TO, not '0.5'");
  EXPECT_EQ(usage_message(parse_time_range("x:1", "--trim")).rfind("--trim FROM: ", 0), 0u);
  EXPECT_EQ(usage_message(parse_time_range("1:", "--trim")).rfind("--trim TO: ", 0), 0u);
}

TEST(ParseJointSeconds, SplitsAtTheLastEquals) {
  const auto j = parse_joint_seconds("Tail_*=0.25", "--offset");
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ(j->joint, "Tail_*");
  EXPECT_EQ(j->seconds, 0.25);
  const auto odd = parse_joint_seconds("a=b=-1", "--offset");
  ASSERT_TRUE(odd.has_value());
  EXPECT_EQ(odd->joint, "a=b");
  EXPECT_EQ(odd->seconds, -1.0);
  EXPECT_EQ(usage_message(parse_joint_seconds("Head", "--offset")), "--offset takes JOINT=SECONDS, not 'Head'");
  EXPECT_EQ(usage_message(parse_joint_seconds("=1", "--offset")), "--offset takes JOINT=SECONDS, not '=1'");
  EXPECT_EQ(usage_message(parse_joint_seconds("Head=soon", "--offset")).rfind("--offset Head: ", 0), 0u);
}

TEST(ParseFileAnimation, AnimationAfterAGltfFileName) {
  const auto named = parse_file_animation("fox.glb:Run");
  EXPECT_EQ(named.path, "fox.glb");
  EXPECT_EQ(named.animation, "Run");
  EXPECT_EQ(parse_file_animation("dir/a.gltf:2").animation, "2");
  for (const char* whole : {"fox.glb", "c:fox.glb", "fox.glb:A:B"}) {
    EXPECT_EQ(parse_file_animation(whole).path, whole);
    EXPECT_EQ(parse_file_animation(whole).animation, "");
  }
}

TEST(ParsePairRule, ParsesAndRejects) {
  const auto ok = parse_pair_rule("L_*=R_*");
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(ok->left, "L_*");
  EXPECT_EQ(ok->right, "R_*");
  for (const char* bad : {"L_*", "=R_*", "L_*=", "a=b=c"})
    EXPECT_NE(usage_message(parse_pair_rule(bad)).find("--pair takes LEFT=RIGHT"), std::string::npos) << bad;
  EXPECT_NE(usage_message(parse_pair_rule("L_*=R_")).find("the same number of '*'"), std::string::npos);
  EXPECT_NE(usage_message(parse_pair_rule("A=A")).find("the sides are equal"), std::string::npos);
}

TEST(ParseCountOrAuto, WholeNumbersFromOne) {
  EXPECT_EQ(*parse_count_or_auto("auto", "--chain"), 0);
  EXPECT_EQ(*parse_count_or_auto("3", "--chain"), 3);
  for (const char* bad : {"0", "-1", "1.5", "3e9", "many", ""})
    EXPECT_EQ(usage_message(parse_count_or_auto(bad, "--chain")),
              std::string("--chain must be a whole number >= 1 or auto, not '") + bad + "'");
}

TEST(FlagValues, RenameSplitsAtTheFirstEquals) {
  const auto r = parse_rename("Walk=Walk=Fast", "--rename-anim");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, "Walk");
  EXPECT_EQ(r->second, "Walk=Fast");
  for (const char* bad : {"Walk", "=Fast", "Walk="})
    EXPECT_EQ(usage_message(parse_rename(bad, "--rename-node")),
              std::string("--rename-node takes OLD=NEW, not '") + bad + "'");
}

}  // namespace
TEST(ParseLayerSpec, ParsesEveryKey) {
  const auto l = parse_layer_spec(
      "Wave:action,weight=4,start=0.5,end=2,fade-in=0.2,fade-out=0.3,speed=1.5,joints=Arm_R*,additive");
  ASSERT_TRUE(l.has_value()) << l.error().message;
  EXPECT_EQ(l->animation, "Wave");
  EXPECT_EQ(l->mode, PlayMode::kAction);
  EXPECT_EQ(l->weight, 4.0);
  EXPECT_EQ(l->start_s, 0.5);
  EXPECT_EQ(l->end_s, 2.0);
  EXPECT_EQ(l->fade_in_s, 0.2);
  EXPECT_EQ(l->fade_out_s, 0.3);
  EXPECT_EQ(l->speed, 1.5);
  EXPECT_EQ(l->joints, std::vector<std::string>{"Arm_R*"});
  EXPECT_TRUE(l->additive);
  const auto walk = parse_layer_spec("Walk");
  ASSERT_TRUE(walk.has_value());
  EXPECT_FALSE(walk->mode.has_value());
  const auto by_key = parse_layer_spec("Walk,mode=cycle");
  ASSERT_TRUE(by_key.has_value());
  EXPECT_EQ(by_key->mode, PlayMode::kCycle);
}

TEST(ParseLayerSpec, RefusesNamingTheLayerAndKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"Walk:loop", "--layer Walk:loop: mode must be cycle or action, not 'loop'"},
      {"Walk,mode=loop", "--layer Walk,mode=loop: mode must be cycle or action, not 'loop'"},
      {":cycle", "--layer :cycle: no animation name"},
      {"Walk,weight=abc", "--layer weight: 'abc' is not a decimal number"},
      {"Walk,weight=0x1", "--layer weight: '0x1' is not a decimal number"},
      {"Walk,weight=nan", "--layer weight: 'nan' is not a decimal number"},
      {"Walk,weight=-1", "--layer Walk,weight=-1: weight must be a finite number >= 0"},
      {"Walk,fade-in=-0.1", "--layer Walk,fade-in=-0.1: fade-in cannot be negative"},
      {"Walk,fade-out=-1", "--layer Walk,fade-out=-1: fade-out cannot be negative"},
      {"Walk,speed=0", "--layer Walk,speed=0: speed must be positive"},
      {"Walk,start=1,end=0.5", "--layer Walk,start=1,end=0.5: end must come after start"},
      {"Walk,colour=red", "--layer Walk,colour=red: unknown key 'colour'"},
      {"Walk,weight", "--layer Walk,weight: 'weight' is not KEY=VALUE"},
      {"Walk,joints=", "--layer Walk,joints=: joints needs a pattern"},
  };
  for (const auto& [text, message] : cases)
    EXPECT_NE(usage_message(parse_layer_spec(text)).find(message), std::string::npos)
        << text << ": " << usage_message(parse_layer_spec(text));
}

}  // namespace anim::tools
