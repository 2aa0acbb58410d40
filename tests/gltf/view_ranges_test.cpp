// Tests for libanim/gltf/view_ranges: the bytes of each bufferView that accessors still read, the
// views kept whole, and the accessors moved with their bytes.
#include "libanim/gltf/view_ranges.h"

#include <vector>

#include <gtest/gtest.h>

namespace anim {
namespace {

Json scalar_floats(int view, std::size_t offset, std::size_t count) {
  Json a = {{"bufferView", view}, {"componentType", 5126}, {"count", count}, {"type", "SCALAR"}};
  if (offset != 0) a["byteOffset"] = offset;
  return a;
}

std::vector<std::pair<std::size_t, std::size_t>> spans(const std::vector<ViewRange>& ranges) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const ViewRange& r : ranges) out.push_back({r.begin, r.end});
  return out;
}

using Spans = std::vector<std::pair<std::size_t, std::size_t>>;

TEST(UsedViewRanges, KeepsOnlyWhatAccessorsReadAndTheirAlignment) {
  // View 0 (100 bytes): floats at [8, 16) and [40, 52): the head, the middle and the tail are dead.
  Json json = {{"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 100}}})},
               {"accessors", Json::array({scalar_floats(0, 8, 2), scalar_floats(0, 40, 3)})}};
  const auto ranges = used_view_ranges(json);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(spans(ranges[0]), (Spans{{8, 16}, {40, 52}}));
}

TEST(UsedViewRanges, AViewItsAccessorsCoverStaysWholeSoUntouchedFilesKeepTheirBytes) {
  // Two SHORT accessors of 3 elements (6 bytes) with 2 bytes of padding between and after them.
  Json shorts = {{"bufferView", 0}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}};
  Json second = shorts;
  second["byteOffset"] = 8;
  Json json = {{"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 16}}})},
               {"accessors", Json::array({shorts, second})}};
  EXPECT_EQ(spans(used_view_ranges(json)[0]), (Spans{{0, 16}}));
}

TEST(UsedViewRanges, OverlappingAccessorsAndSparseDataCount) {
  Json sparse = scalar_floats(0, 0, 4);
  sparse["sparse"] = {{"count", 2},
                      {"indices", {{"bufferView", 1}, {"byteOffset", 4}, {"componentType", 5121}}},
                      {"values", {{"bufferView", 1}, {"byteOffset", 12}}}};
  Json json = {
      {"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 16}}, Json{{"buffer", 0}, {"byteLength", 64}}})},
      {"accessors", Json::array({sparse, scalar_floats(0, 4, 2)})}};
  const auto ranges = used_view_ranges(json);
  EXPECT_EQ(spans(ranges[0]), (Spans{{0, 16}}));
  // Indices: 2 bytes at 4 (to 8 with alignment); values: 8 bytes at 12.
  EXPECT_EQ(spans(ranges[1]), (Spans{{4, 8}, {12, 20}}));
}

TEST(UsedViewRanges, ViewsOthersNameInterleavedOrUnreadAreKeptWhole) {
  Json json = {{"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 64}},
                                            Json{{"buffer", 0}, {"byteLength", 64}, {"byteStride", 12}},
                                            Json{{"buffer", 0}, {"byteLength", 64}}})},
               {"images", Json::array({Json{{"bufferView", 0}, {"mimeType", "image/png"}}})},
               {"accessors", Json::array({scalar_floats(0, 0, 1), scalar_floats(1, 0, 1)})}};
  const auto ranges = used_view_ranges(json);
  EXPECT_EQ(spans(ranges[0]), (Spans{{0, 64}})) << "an image names it";
  EXPECT_EQ(spans(ranges[1]), (Spans{{0, 64}})) << "it interleaves";
  EXPECT_EQ(spans(ranges[2]), (Spans{{0, 64}})) << "nothing reads it: it passes through";
}

TEST(UsedViewRanges, AnExtensionWhoseReferencesAreUnknownKeepsEveryViewWhole) {
  Json json = {{"extensionsUsed", Json::array({"VENDOR_unknown"})},
               {"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 64}}})},
               {"accessors", Json::array({scalar_floats(0, 8, 1)})}};
  EXPECT_EQ(spans(used_view_ranges(json)[0]), (Spans{{0, 64}}));
}

TEST(MoveAccessors, EachAccessorFollowsItsRange) {
  Json json = {{"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 100}}})},
               {"accessors", Json::array({scalar_floats(0, 8, 2), scalar_floats(0, 44, 1), scalar_floats(0, 40, 3)})}};
  auto ranges = used_view_ranges(json);
  ASSERT_EQ(spans(ranges[0]), (Spans{{8, 16}, {40, 52}}));
  ranges[0][0].new_begin = 0;
  ranges[0][1].new_begin = 8;
  move_accessors(json, ranges);
  EXPECT_EQ(json["accessors"][0]["byteOffset"], 0);
  EXPECT_EQ(json["accessors"][1]["byteOffset"], 12);
  EXPECT_EQ(json["accessors"][2]["byteOffset"], 8);
}

TEST(MoveAccessors, AnAccessorThatDoesNotMoveIsNotTouched) {
  Json json = {{"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", 8}}})},
               {"accessors", Json::array({scalar_floats(0, 0, 2)})}};
  const auto ranges = used_view_ranges(json);
  move_accessors(json, ranges);
  EXPECT_FALSE(json["accessors"][0].contains("byteOffset"));
}

Json plain_view(std::size_t offset, std::size_t length) {
  Json v = {{"buffer", 1}, {"byteLength", length}};
  if (offset != 0) v["byteOffset"] = offset;
  return v;
}

TEST(JoinNewViews, BackToBackViewsMadeSinceLoadBecomeOne) {
  // View 0 came with the file; views 1-3 were appended one after another (3 padded to 4 bytes).
  Json json = {
      {"bufferViews",
       Json::array({Json{{"buffer", 0}, {"byteLength", 8}}, plain_view(0, 8), plain_view(8, 6), plain_view(16, 12)})},
      {"accessors",
       Json::array({scalar_floats(0, 0, 2), scalar_floats(1, 0, 2), scalar_floats(2, 0, 1), scalar_floats(3, 4, 2)})},
      {"animations", Json::parse(R"([{"samplers": [{"input": 1, "output": 2}, {"input": 3, "output": 0}]}])")}};
  ASSERT_TRUE(join_new_views(json, 1));
  ASSERT_EQ(json["bufferViews"].size(), 2u);
  EXPECT_EQ(json["bufferViews"][0], (Json{{"buffer", 0}, {"byteLength", 8}})) << "the input's view is not joined";
  EXPECT_EQ(json["bufferViews"][1], plain_view(0, 28));
  const Json& acc = json["accessors"];
  EXPECT_EQ(acc[1]["bufferView"], 1);
  EXPECT_EQ(acc[2]["bufferView"], 1);
  EXPECT_EQ(acc[2]["byteOffset"], 8);
  EXPECT_EQ(acc[3]["bufferView"], 1);
  EXPECT_EQ(acc[3]["byteOffset"], 20);
}

TEST(JoinNewViews, ViewsWithMoreThanBytesOrAGapOrAnotherBufferStayApart) {
  Json target = plain_view(8, 8);
  target["target"] = 34962;
  Json json = {
      {"bufferViews", Json::array({plain_view(0, 8), target, plain_view(32, 8), plain_view(40, 8)})},
      {"accessors",
       Json::array({scalar_floats(0, 0, 2), scalar_floats(1, 0, 2), scalar_floats(2, 0, 2), scalar_floats(3, 0, 2)})},
      {"images", Json::array({Json{{"bufferView", 3}, {"mimeType", "image/png"}}})},
      {"animations", Json::parse(R"([{"samplers": [{"input": 0, "output": 1}, {"input": 2, "output": 3}]}])")}};
  ASSERT_TRUE(join_new_views(json, 0));
  EXPECT_EQ(json["bufferViews"].size(), 4u) << json.dump();
}

TEST(JoinNewViews, AVertexAttributesViewsStayApart) {
  // Two POSITION-like accessors in back-to-back views: glTF wants a view each (or a byteStride).
  Json json = {{"bufferViews", Json::array({plain_view(0, 12), plain_view(12, 12)})},
               {"accessors", Json::array({scalar_floats(0, 0, 3), scalar_floats(1, 0, 3)})},
               {"meshes",
                Json::parse(R"([{"primitives": [{"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 1}}]}])")},
               {"animations", Json::parse(R"([{"samplers": [{"input": 0, "output": 1}]}])")}};
  ASSERT_TRUE(join_new_views(json, 0));
  EXPECT_EQ(json["bufferViews"].size(), 2u) << "an accessor a mesh uses too is not only a key";
}

}  // namespace
}  // namespace anim
