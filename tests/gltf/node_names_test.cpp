// Node names and indices: find_node, joint patterns and node labels on nodes named, unnamed,
// named like numbers, or with a "name" that is not a string.
#include "libanim/gltf/node_names.h"

#include <gtest/gtest.h>

namespace anim {
namespace {

Document with_nodes(Json nodes) {
  Document doc;
  doc.json = {{"asset", {{"version", "2.0"}}}, {"nodes", std::move(nodes)}};
  return doc;
}

TEST(NodeNames, FindNodeTakesANameOrAnIndexWhenNoNodeHasThatName) {
  const Document doc =
      with_nodes(Json::array({{{"name", "Hip"}}, Json::object(), {{"name", "1"}}, {{"name", 7}}, {{"name", "Hip"}}}));
  EXPECT_EQ(*find_node(doc, "Hip", "--joint"), 0);  // the first of repeated names
  EXPECT_EQ(*find_node(doc, "1", "--joint"), 2);    // a node named "1" wins over node 1
  EXPECT_EQ(*find_node(doc, "3", "--joint"), 3);    // a non-string name counts as none
  EXPECT_EQ(*find_node(doc, "0", "--joint"), 0);
  EXPECT_EQ(*find_node(doc, "004", "--joint"), 4);
  for (const char* bad : {"5", "-1", "+1", "1e0", " 1", "", "Knee", "9999999999"}) {
    auto r = find_node(doc, bad, "--joint");
    ASSERT_FALSE(r.has_value()) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_EQ(r.error().pointer, "/nodes");
    EXPECT_EQ(r.error().message,
              "--joint: no node named '" + std::string(bad) + "' (and " + bad + " is not a node index: 5 nodes)");
  }
}

TEST(NodeNames, PatternsAreGlobsOnNamesOrAnIndex) {
  const Document doc =
      with_nodes(Json::array({{{"name", "Arm_L"}}, {{"name", "Arm_R"}}, Json::object(), {{"name", "0"}}}));
  EXPECT_EQ(match_nodes(doc, "Arm_*"), (std::vector<int>{0, 1}));
  EXPECT_EQ(match_nodes(doc, "2"), (std::vector<int>{2}));
  EXPECT_EQ(match_nodes(doc, "0"), (std::vector<int>{3}));  // the name "0", not node 0
  EXPECT_EQ(match_nodes(doc, "*"), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(match_nodes(doc, "4").empty());
  EXPECT_TRUE(match_nodes(doc, "Leg*").empty());
  EXPECT_FALSE(node_matches(doc, 9, "*"));
  EXPECT_EQ(no_node_matches(doc, "Leg*"), "no joint matches 'Leg*' (and Leg* is not a node index: 4 nodes)");
}

TEST(NodeNames, LabelsQuoteNamesAndNumberUnnamedNodes) {
  const Document doc =
      with_nodes(Json::array({{{"name", "Hip"}}, Json::object(), {{"name", ""}}, {{"name", false}}, 5}));
  EXPECT_EQ(node_label(doc, 0), "'Hip'");
  EXPECT_EQ(node_label(doc, 1), "node 1");
  EXPECT_EQ(node_label(doc, 2), "node 2");
  EXPECT_EQ(node_label(doc, 3), "node 3");
  EXPECT_EQ(node_label(doc, 4), "node 4");
  EXPECT_EQ(node_label(7, ""), "node 7");
  EXPECT_EQ(node_label(7, "Tail"), "'Tail'");
}

TEST(NodeNames, OnlyPlainDecimalNumbersAreIndices) {
  EXPECT_EQ(parse_node_index("0"), 0);
  EXPECT_EQ(parse_node_index("123456789"), 123456789);
  for (const char* bad : {"", "-0", "1.0", "0x10", "1e3", "1 ", "1234567890"})
    EXPECT_FALSE(parse_node_index(bad).has_value()) << bad;
}

}  // namespace
}  // namespace anim
