// anim-info's summary: skins, bone lengths, animations, tracks, Draco flags.
#include <gtest/gtest.h>

#include "libanim/ops/info.h"
#include "support/assets.h"

namespace anim::test {
namespace {

TEST(Info, SummarisesRiggedSimple) {
  const Document doc = load_asset(asset("RiggedSimple/glTF-Binary/RiggedSimple.glb"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  const Json& skin = (*s)["skins"][0];
  ASSERT_EQ(skin["joints"].size(), 2u);
  EXPECT_EQ(skin["joints"][0]["name"], "Bone");
  EXPECT_EQ(skin["joints"][1]["name"], "Bone.001");
  EXPECT_EQ(skin["joints"][1]["parent"], 0);
  EXPECT_EQ(skin["joints"][0]["length"], 0.0);
  EXPECT_NEAR(skin["joints"][1]["length"].get<double>(), 4.1871705, 1e-5);  // |translation of Bone.001|
  const Json& anim = (*s)["animations"][0];
  EXPECT_NEAR(anim["start_s"].get<double>(), 0.0416667, 1e-6);
  EXPECT_NEAR(anim["duration_s"].get<double>(), 2.0833333 - 0.0416667, 1e-5);
  ASSERT_EQ(anim["tracks"].size(), 3u);
  EXPECT_EQ(anim["tracks"][0]["node_name"], "Bone.001");
  EXPECT_EQ(anim["tracks"][0]["path"], "translation");
  EXPECT_EQ(anim["tracks"][0]["keys"], 50);
  EXPECT_EQ(anim["tracks"][1]["interpolation"], "LINEAR");
  EXPECT_FALSE((*s)["draco"].get<bool>());
}

TEST(Info, FlagsDracoMeshes) {
  const Document doc = load_asset(asset("CesiumMan/glTF-Draco/CesiumMan.gltf"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE((*s)["draco"].get<bool>());
  EXPECT_TRUE((*s)["meshes"][0]["draco"].get<bool>());
}

TEST(Info, ListsEveryInterpolation) {
  const Document doc = load_asset(asset("InterpolationTest/glTF/InterpolationTest.gltf"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  std::set<std::string> seen;
  for (const auto& a : (*s)["animations"]) seen.insert(a["tracks"][0]["interpolation"].get<std::string>());
  EXPECT_EQ(seen, (std::set<std::string>{"STEP", "LINEAR", "CUBICSPLINE"}));
}

TEST(Info, TextTableNamesJointsAndAnimations) {
  const Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  const std::string text = summary_text(*s);
  EXPECT_NE(text.find("animation Survey"), std::string::npos);
  EXPECT_NE(text.find("animation Walk"), std::string::npos);
  EXPECT_NE(text.find("b_Tail01"), std::string::npos);
  EXPECT_NE(text.find("24 joints"), std::string::npos);
}

}  // namespace
}  // namespace anim::test
