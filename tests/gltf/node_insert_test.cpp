// Unit tests for libanim/gltf/node_insert: a new parent takes the child's place as a child, a scene root
// and a skin's skeleton, and nothing else moves.
#include "libanim/gltf/node_insert.h"

#include <gtest/gtest.h>

#include "libanim/gltf/scene_io.h"

namespace anim {
namespace {

Document document(const char* text) {
  Document doc;
  doc.json = Json::parse(text);
  return doc;
}

TEST(NodeInsert, ANewParentOfASceneRootBecomesTheRootAndTheSkeleton) {
  Document doc = document(R"({"scenes": [{"nodes": [0, 2]}, {"nodes": [0]}],
    "nodes": [{"name": "Hips", "children": [1]}, {"name": "Spine"}, {"name": "Mesh", "skin": 0}],
    "skins": [{"skeleton": 0, "joints": [0, 1]}]})");
  const int root = insert_parent_node(doc, 0, "root");
  EXPECT_EQ(root, 3);
  EXPECT_EQ(doc.json["nodes"][3]["name"], "root");
  EXPECT_EQ(doc.json["nodes"][3]["children"], Json::array({0}));
  EXPECT_EQ(doc.json["scenes"][0]["nodes"], Json::array({3, 2}));
  EXPECT_EQ(doc.json["scenes"][1]["nodes"], Json::array({3}));
  EXPECT_EQ(doc.json["skins"][0]["skeleton"], 3);
  EXPECT_EQ(doc.json["skins"][0]["joints"], Json::array({0, 1}));  // joints (and their bind matrices) stay
  const auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  EXPECT_EQ(tree->parents[0], 3);
  EXPECT_EQ(tree->parents[3], -1);
}

TEST(NodeInsert, ANewParentOfAChildTakesItsPlaceAmongTheSiblings) {
  Document doc = document(R"({"scenes": [{"nodes": [0]}],
    "nodes": [{"name": "Armature", "children": [2, 1, 3]}, {"name": "Hips"}, {"name": "A"}, {"name": "B"}],
    "skins": [{"skeleton": 0, "joints": [1]}]})");
  const int root = insert_parent_node(doc, 1, "");
  EXPECT_FALSE(doc.json["nodes"][root].contains("name"));
  EXPECT_EQ(doc.json["nodes"][0]["children"], Json::array({2, root, 3}));
  EXPECT_EQ(doc.json["scenes"][0]["nodes"], Json::array({0}));
  EXPECT_EQ(doc.json["skins"][0]["skeleton"], 0);  // still an ancestor of every joint
  const auto tree = read_node_tree(doc);
  ASSERT_TRUE(tree) << tree.error().message;
  EXPECT_EQ(tree->parents[1], root);
  EXPECT_EQ(tree->parents[static_cast<std::size_t>(root)], 0);
}

}  // namespace
}  // namespace anim
