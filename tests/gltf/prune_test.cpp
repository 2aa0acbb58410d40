// Tests for libanim/gltf/prune: weight channels, orphaned skins and extension names removed with
// what is kept renumbered and in order.
#include "libanim/gltf/prune.h"

#include <vector>

#include <gtest/gtest.h>

namespace anim {
namespace {

Json channel(int sampler, int node, const char* path) {
  return Json{{"sampler", sampler}, {"target", {{"node", node}, {"path", path}}}};
}

TEST(RemoveWeightChannels, DropsTheChannelsOfTheGivenNodesAndRenumbersSamplers) {
  Json json = {
      {"animations",
       Json::array({Json{{"channels", Json::array({channel(0, 0, "weights"), channel(1, 1, "translation"),
                                                   channel(2, 1, "weights")})},
                         {"samplers", Json::array({Json{{"input", 0}}, Json{{"input", 1}}, Json{{"input", 2}}})}},
                    Json{{"channels", Json::array({channel(0, 0, "weights")})},
                         {"samplers", Json::array({Json{{"input", 3}}})}}})}};
  ASSERT_TRUE(remove_weight_channels(json, {1, 0}));
  ASSERT_EQ(json["animations"].size(), 1u) << "an animation left without channels is dropped";
  const Json& a = json["animations"][0];
  EXPECT_EQ(a["channels"], Json::array({channel(0, 1, "translation"), channel(1, 1, "weights")}))
      << "node 1's weights stay: it is not in the set";
  EXPECT_EQ(a["samplers"], Json::array({Json{{"input", 1}}, Json{{"input", 2}}}));
}

TEST(RemoveWeightChannels, LeavesAnimationsWithoutSuchChannelsAsTheyAre) {
  const Json before = {{"animations", Json::array({Json{{"channels", Json::array({channel(0, 0, "rotation")})},
                                                        {"samplers", Json::array({Json{{"input", 0}}})}}})}};
  Json json = before;
  ASSERT_TRUE(remove_weight_channels(json, {1}));
  EXPECT_EQ(json, before);
  Json only = {{"animations", Json::array({Json{{"channels", Json::array({channel(0, 0, "weights")})},
                                                {"samplers", Json::array({Json{{"input", 0}}})}}})}};
  ASSERT_TRUE(remove_weight_channels(only, {1}));
  EXPECT_FALSE(only.contains("animations")) << "no animation left";
}

TEST(RemoveOrphanedSkins, DropsOnlySkinsThatLostTheirUsers) {
  Json json = {
      {"nodes", Json::array({Json{{"mesh", 0}}, Json{{"mesh", 0}, {"skin", 2}}})},
      {"skins", Json::array({Json{{"name", "baked"}}, Json{{"name", "unused before"}}, Json{{"name", "kept"}}})}};
  ASSERT_TRUE(remove_orphaned_skins(json, {1, 0, 1}));
  EXPECT_EQ(json["skins"], Json::array({Json{{"name", "unused before"}}, Json{{"name", "kept"}}}));
  EXPECT_EQ(json["nodes"][1]["skin"], 1) << "renumbered";
  Json all = {{"nodes", Json::array({Json{{"mesh", 0}}})}, {"skins", Json::array({Json{{"name", "baked"}}})}};
  ASSERT_TRUE(remove_orphaned_skins(all, {1}));
  EXPECT_FALSE(all.contains("skins"));
}

TEST(SetExtensionListed, AddsRemovesAndLeavesAsItIs) {
  Json json = Json::object();
  set_extension_listed(json, "extensionsUsed", "EXT_a", true);
  EXPECT_EQ(json["extensionsUsed"], Json::array({"EXT_a"}));
  set_extension_listed(json, "extensionsUsed", "EXT_b", true);
  set_extension_listed(json, "extensionsUsed", "EXT_b", true);
  EXPECT_EQ(json["extensionsUsed"], Json::array({"EXT_a", "EXT_b"})) << "listed once";
  set_extension_listed(json, "extensionsUsed", "EXT_a", false);
  EXPECT_EQ(json["extensionsUsed"], Json::array({"EXT_b"}));
  set_extension_listed(json, "extensionsUsed", "EXT_b", false);
  EXPECT_FALSE(json.contains("extensionsUsed")) << "an empty list is removed";
  set_extension_listed(json, "extensionsRequired", "EXT_a", false);
  EXPECT_FALSE(json.contains("extensionsRequired"));
}

}  // namespace
}  // namespace anim
