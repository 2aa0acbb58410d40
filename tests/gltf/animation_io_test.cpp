// Tests for glTF animations <-> Clips: read_clip of every interpolation and path, its rejections,
// write_clip/append_clip accessor reuse, find/select.
#include "libanim/gltf/animation_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/accessor.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::animated_node;
using test::fails_with;
using test::GltfBuilder;
using test::kMoveTimes;
using test::kMoveValues;
using test::no_files;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// One node (0) and an animation whose samplers and channels are given as JSON.
GltfBuilder with_animation(Json samplers, Json channels) {
  GltfBuilder b;
  b.json["nodes"] = Json::array({Json{{"name", "Node"}}});
  b.json["animations"] = Json::array({Json{{"channels", std::move(channels)}, {"samplers", std::move(samplers)}}});
  return b;
}

// animated_node() with its times and values replaced.
GltfBuilder move_with(const std::vector<float>& times, const std::vector<float>& values, const char* type = "VEC3",
                      int components = 3) {
  GltfBuilder b;
  b.json["nodes"] = Json::array({Json{{"name", "Cube"}}});
  b.add_floats(times, "SCALAR", 1, true);
  b.add_floats(values, type, components);
  b.json["animations"] = Json::parse(R"([{"name": "Move",
      "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
      "samplers": [{"input": 0, "output": 1}]}])");
  return b;
}

// ---- read_clip ----

TEST(ReadClip, ReadsALinearTranslation) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  EXPECT_EQ(clip->name, "Move");
  ASSERT_EQ(clip->tracks.size(), 1u);
  const Track& t = clip->tracks[0];
  EXPECT_EQ(t.interpolation, Interpolation::kLinear);
  EXPECT_EQ(t.kind, ValueKind::kVector);
  EXPECT_EQ(t.width, 3);
  EXPECT_EQ(t.times, kMoveTimes);
  EXPECT_EQ(t.values, kMoveValues);
  EXPECT_EQ(t.source, 0);
  ASSERT_EQ(clip->channels.size(), 1u);
  const Channel& c = clip->channels[0];
  EXPECT_EQ(c.track, 0);
  EXPECT_EQ(c.node, 0);
  EXPECT_EQ(c.path, TrackPath::kTranslation);
  EXPECT_EQ(c.source, 0);
}

TEST(ReadClip, ReadsStepScaleAndCubicSplineRotation) {
  GltfBuilder b = with_animation(Json::parse(R"([{"input": 0, "output": 1, "interpolation": "STEP"},
                      {"input": 0, "output": 2, "interpolation": "CUBICSPLINE"}])"),
                                 Json::parse(R"([{"sampler": 1, "target": {"node": 0, "path": "rotation"}},
                      {"sampler": 0, "target": {"node": 0, "path": "scale"}}])"));
  b.add_floats({0.5f, 1.5f}, "SCALAR", 1, true);
  b.add_floats({1, 1, 1, 2, 2, 2}, "VEC3", 3);
  const std::vector<float> cubic = {0, 0,    0, 0, 0, 0, 0, 1, 0.1f, 0, 0, 0,   // key 0: in, value, out
                                    0, 0.2f, 0, 0, 0, 1, 0, 0, 0,    0, 0, 0};  // key 1
  b.add_floats(cubic, "VEC4", 4);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  ASSERT_EQ(clip->tracks.size(), 2u);
  const Track& scale = clip->tracks[0];
  EXPECT_EQ(scale.interpolation, Interpolation::kStep);
  EXPECT_EQ(scale.kind, ValueKind::kVector);
  EXPECT_EQ(scale.width, 3);
  EXPECT_EQ(scale.times, (std::vector<float>{0.5f, 1.5f}));
  EXPECT_EQ(scale.values, (std::vector<float>{1, 1, 1, 2, 2, 2}));
  const Track& rotation = clip->tracks[1];
  EXPECT_EQ(rotation.interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(rotation.kind, ValueKind::kQuaternion);
  EXPECT_EQ(rotation.width, 4);
  EXPECT_EQ(rotation.values, cubic);
  EXPECT_EQ(rotation.source, 1);
  ASSERT_EQ(clip->channels.size(), 2u);
  EXPECT_EQ(clip->channels[0].track, 1);
  EXPECT_EQ(clip->channels[0].path, TrackPath::kRotation);
  EXPECT_EQ(clip->channels[1].track, 0);
  EXPECT_EQ(clip->channels[1].path, TrackPath::kScale);
  EXPECT_EQ(clip->channels[1].source, 1);
}

// A mesh with two morph targets; its weights animated with `interpolation` over two keys.
GltfBuilder morph_weights(const char* interpolation, const std::vector<float>& values) {
  GltfBuilder b;
  const int position = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
  const int target = b.add_floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  b.json["meshes"] = Json::array(
      {Json{{"primitives",
             Json::array({Json{{"attributes", {{"POSITION", position}}},
                               {"targets", Json::array({Json{{"POSITION", target}}, Json{{"POSITION", target}}})}}})},
            {"weights", {0.0, 0.0}}}});
  b.json["nodes"] = Json::array({Json{{"mesh", 0}}});
  const int input = b.add_floats({0, 1}, "SCALAR", 1, true);
  const int output = b.add_floats(values, "SCALAR", 1);
  b.json["animations"] = Json::array({Json{
      {"channels", Json::array({Json{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})},
      {"samplers", Json::array({Json{{"input", input}, {"output", output}, {"interpolation", interpolation}}})}}});
  return b;
}

TEST(ReadClip, ReadsMorphWeightsWithOneComponentPerTarget) {
  ANIM_ASSERT_PARSES(doc, morph_weights("LINEAR", {0, 1, 0.5f, 0.25f}).glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  const Track& t = clip->tracks.at(0);
  EXPECT_EQ(t.width, 2);
  EXPECT_EQ(t.kind, ValueKind::kVector);
  EXPECT_EQ(t.values, (std::vector<float>{0, 1, 0.5f, 0.25f}));
  EXPECT_EQ(clip->channels.at(0).path, TrackPath::kWeights);
}

TEST(ReadClip, ReadsCubicSplineMorphWeights) {
  const std::vector<float> values = {0, 0, 0, 1, 0.5f, 0.5f, -1, -1, 0.25f, 0.75f, 0, 0};
  ANIM_ASSERT_PARSES(doc, morph_weights("CUBICSPLINE", values).glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  const Track& t = clip->tracks.at(0);
  EXPECT_EQ(t.interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(t.width, 2);
  EXPECT_EQ(t.values, values);
  EXPECT_EQ(t.key_value(1)[0], 0.25f);
  EXPECT_EQ(t.key_value(1)[1], 0.75f);
}

TEST(ReadClip, ReadsAPointerChannelWithoutANode) {
  GltfBuilder b = with_animation(Json::parse(R"([{"input": 0, "output": 1}])"), Json::parse(R"([{"sampler": 0,
      "target": {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/nodes/0/scale"}}}}])"));
  b.add_floats({0, 1}, "SCALAR", 1, true);
  b.add_floats({1, 1, 1, 2, 2, 2}, "VEC3", 3);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  EXPECT_EQ(clip->channels.at(0).node, -1);
  EXPECT_EQ(clip->channels.at(0).path, TrackPath::kPointer);
  EXPECT_EQ(clip->tracks.at(0).width, 3);
}

// Bad key times are refused at load (validate_test.cpp); read_clip checks them again for documents
// whose bytes changed in memory, tested by writing them into the parsed buffer.
void set_time(Document& doc, std::size_t key, float t) { std::memcpy(doc.buffers[0].data() + key * 4, &t, 4); }

TEST(ReadClip, RejectsKeyTimesThatDoNotIncrease) {
  ANIM_ASSERT_PARSES(doc, move_with(kMoveTimes, kMoveValues).glb(), no_files());
  set_time(doc, 2, 1.0f);
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/accessors/0",
                         "/animations/0/samplers/0: key 2: time 1 is not greater than the previous 1"));
}

TEST(ReadClip, RejectsANonFiniteKeyTime) {
  ANIM_ASSERT_PARSES(doc, move_with(kMoveTimes, kMoveValues).glb(), no_files());
  set_time(doc, 1, kInf);
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/accessors/0",
                         "/animations/0/samplers/0: key 1: time inf is not finite"));
}

TEST(ReadClip, RejectsANaNKeyValue) {
  std::vector<float> values = kMoveValues;
  values[4] = kNaN;
  // Refused at load (validate_test.cpp: accessor data must be finite) ...
  auto refused = parse_document(move_with(kMoveTimes, values).glb(), no_files());
  EXPECT_TRUE(fails_with(refused, ErrorCode::kBadInput, "/accessors/1", "element 1 component 1 is NaN"));
  // ... and read_clip still checks a document edited in memory.
  ANIM_ASSERT_PARSES(doc, move_with(kMoveTimes, kMoveValues).glb(), no_files());
  const Json& view = doc.json["bufferViews"][doc.json["accessors"][1]["bufferView"].get<int>()];
  const std::size_t at = view.value("byteOffset", std::size_t{0}) +
                         doc.json["accessors"][1].value("byteOffset", std::size_t{0}) + 4 * sizeof(float);
  std::memcpy(doc.buffers[view["buffer"].get<std::size_t>()].data() + at, &kNaN, sizeof(float));
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/accessors/1",
                         "/animations/0/samplers/0: key 1: component 1 of the value is nan"));
}

TEST(ReadClip, RejectsASamplerIndexOutOfRange) {
  // Refused at load (validate_test.cpp); read_clip still checks a document edited in memory.
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  doc.json["animations"][0]["channels"][0]["sampler"] = 1;
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/channels/0/sampler",
                         "'sampler' does not name a sampler of this animation"));
}

TEST(ReadClip, RejectsAChannelNodeOutOfRange) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  doc.json["animations"][0]["channels"][0]["target"]["node"] = 1;
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/channels/0/target/node",
                         "'node' is not a node of this file"));
}

TEST(ReadClip, RefusesAChannelWithoutNodeAsUnsupportedAndWithoutTargetAsBadInput) {
  GltfBuilder b = animated_node();
  b.json["animations"][0]["channels"][0]["target"].erase("node");
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kUnsupported, "/animations/0/channels/0/target",
                         "channel target has no 'node'"));
  doc.json["animations"][0]["channels"][0].erase("target");
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/channels/0", "missing 'target'"));
}

TEST(ReadClip, RejectsAnUnknownInterpolation) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  doc.json["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH";
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/samplers/0/interpolation",
                         "unknown interpolation 'SMOOTH'"));
}

TEST(ReadClip, RejectsAnOutputCountThatDoesNotMatchTheKeys) {
  ANIM_ASSERT_PARSES(doc, move_with(kMoveTimes, kMoveValues).glb(), no_files());
  doc.json["accessors"][1]["count"] = 2;
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/samplers/0/output",
                         "output accessor has 2 elements, expected 3 for 3 keys"));
  // CUBICSPLINE needs three elements per key.
  ANIM_ASSERT_PARSES(cubic, move_with(kMoveTimes, kMoveValues).glb(), no_files());
  cubic.json["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
  EXPECT_TRUE(fails_with(read_clip(cubic, 0), ErrorCode::kBadInput, "/animations/0/samplers/0/output",
                         "output accessor has 3 elements, expected 9 for 3 keys"));
}

TEST(ReadClip, RejectsAnInputThatIsNotFloatScalar) {
  ANIM_ASSERT_PARSES(doc, move_with({0, 1, 2, 3, 4, 5}, std::vector<float>(18, 0.0f)).glb(), no_files());
  doc.json["accessors"][0]["type"] = "VEC2";
  doc.json["accessors"][0]["count"] = 3;
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/accessors/0",
                         "sampler input must be a SCALAR FLOAT accessor"));
  GltfBuilder b = move_with(kMoveTimes, kMoveValues);
  b.add_accessor(b.add_view(test::to_bytes(std::vector<std::uint16_t>{0, 1, 2})), 5123, "SCALAR", 3);
  ANIM_ASSERT_PARSES(ushort, b.glb(), no_files());
  ushort.json["animations"][0]["samplers"][0]["input"] = 2;
  EXPECT_TRUE(fails_with(read_clip(ushort, 0), ErrorCode::kBadInput, "/accessors/2",
                         "sampler input must be a SCALAR FLOAT accessor"));
}

TEST(ReadClip, RejectsASamplerAccessorOutOfRange) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  doc.json["animations"][0]["samplers"][0]["input"] = 9;
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/samplers/0/input",
                         "'input' 9 is not an accessor"));
  doc.json["animations"][0]["samplers"][0]["input"] = 0;
  doc.json["animations"][0]["samplers"][0].erase("output");
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/samplers/0", "missing 'output'"));
}

TEST(ReadClip, RejectsARotationThatIsNotVec4) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  doc.json["animations"][0]["channels"][0]["target"]["path"] = "rotation";
  EXPECT_TRUE(fails_with(read_clip(doc, 0), ErrorCode::kBadInput, "/animations/0/samplers/0/output",
                         "rotation output must be VEC4"));
}

// ---- write_clip and append_clip ----

TEST(WriteClip, ReusesTheOriginalAccessorsWhenNothingChanged) {
  GltfBuilder b = animated_node();
  b.json["animations"][0]["samplers"][0]["extras"] = {{"kept", true}};
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const Json before = doc.json;
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  write_clip(doc, 0, *clip);
  EXPECT_EQ(doc.json, before) << doc.json["animations"].dump(2);
  EXPECT_EQ(doc.buffers.size(), 1u);  // no new buffer for new data
}

TEST(WriteClip, AppendsOnlyTheAccessorWhoseDataChanged) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].values[8] = 7.5f;
  write_clip(doc, 0, *clip);
  ASSERT_EQ(doc.json["accessors"].size(), 3u);
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0], (Json{{"input", 0}, {"output", 2}}));
  const Json& output = doc.json["accessors"][2];
  EXPECT_EQ(output["type"], "VEC3");
  EXPECT_EQ(output["count"], 3);
  EXPECT_FALSE(output.contains("min"));  // only inputs need min/max
  std::vector<float> expected = kMoveValues;
  expected[8] = 7.5f;
  EXPECT_EQ(*read_accessor_floats(doc, 2), expected);
}

TEST(WriteClip, FloatsAskedToBeNarrowerGetANewAccessorEvenWhenTheirValuesAreEqual) {
  // Weights of exactly 0 and 1: as bytes they decode to the same floats, but take a quarter.
  const GltfBuilder b = morph_weights("LINEAR", {1, 0, 0, 1});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  const Json before = doc.json;
  write_clip(doc, 0, *clip, {OutputStorage::kFloat});
  EXPECT_EQ(doc.json, before) << "floats as floats keep their accessor";
  write_clip(doc, 0, *clip, {OutputStorage::kUnsigned8});
  ASSERT_EQ(doc.json["accessors"].size(), 5u);
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0]["input"], 2) << "the times did not change";
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0]["output"], 4);
  EXPECT_EQ(doc.json["accessors"][4]["componentType"], kComponentUnsignedByte);
  EXPECT_EQ(doc.json["accessors"][4]["normalized"], true);
  EXPECT_EQ(*read_accessor_floats(doc, 4), (std::vector<float>{1, 0, 0, 1}));
  // Written again as shorts, the byte accessor (narrower than shorts, the same values) stays.
  auto bytes = read_clip(doc, 0);
  ASSERT_TRUE(bytes);
  write_clip(doc, 0, *bytes, {OutputStorage::kUnsigned16});
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0]["output"], 4);
  EXPECT_EQ(doc.json["accessors"].size(), 5u);
}

TEST(WriteClip, WithStorageEqualInputAccessorsAreWrittenOnce) {
  // Translation and scale on two input accessors of the same times (as CesiumMan stores its keys).
  GltfBuilder b = with_animation(Json::parse(R"([{"input": 0, "output": 1}, {"input": 2, "output": 3}])"),
                                 Json::parse(R"([{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                                                 {"sampler": 1, "target": {"node": 0, "path": "scale"}}])"));
  b.add_floats({0, 1}, "SCALAR", 1, true);
  b.add_floats({0, 0, 0, 1, 1, 1}, "VEC3", 3);
  b.add_floats({0, 1}, "SCALAR", 1, true);
  b.add_floats({1, 1, 1, 2, 2, 2}, "VEC3", 3);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  const Json before = doc.json;
  write_clip(doc, 0, *clip);
  EXPECT_EQ(doc.json, before) << "without storage every track keeps its own accessors";
  write_clip(doc, 0, *clip, {OutputStorage::kFloat, OutputStorage::kFloat});
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0]["input"], 0);
  EXPECT_EQ(doc.json["animations"][0]["samplers"][1]["input"], 0) << "the equal second input goes";
  EXPECT_EQ(doc.json["animations"][0]["samplers"][1]["output"], 3);
  EXPECT_EQ(doc.json["accessors"].size(), 4u) << "nothing new written";
}

TEST(WriteClip, NewInputAccessorsGetMinMax) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].times = {0.25f, 1.0f, 4.5f};
  write_clip(doc, 0, *clip);
  ASSERT_EQ(doc.json["accessors"].size(), 3u);
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0], (Json{{"input", 2}, {"output", 1}}));
  const Json& input = doc.json["accessors"][2];
  EXPECT_EQ(input["type"], "SCALAR");
  EXPECT_EQ(input["componentType"], kComponentFloat);
  EXPECT_EQ(input["count"], 3);
  EXPECT_EQ(input["min"], Json::array({0.25}));
  EXPECT_EQ(input["max"], Json::array({4.5}));
  EXPECT_EQ(*read_accessor_floats(doc, 2), (std::vector<float>{0.25f, 1.0f, 4.5f}));
}

TEST(WriteClip, EqualNewKeyTimesShareOneAccessor) {
  // Translation and scale with inputs of their own (equal times), both retimed alike.
  GltfBuilder b = with_animation(Json::parse(R"([{"input": 0, "output": 1}, {"input": 2, "output": 3}])"),
                                 Json::parse(R"([{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                                                 {"sampler": 1, "target": {"node": 0, "path": "scale"}}])"));
  b.add_floats({0, 1}, "SCALAR", 1, true);
  b.add_floats({0, 0, 0, 1, 1, 1}, "VEC3", 3);
  b.add_floats({0, 1}, "SCALAR", 1, true);
  b.add_floats({1, 1, 1, 2, 2, 2}, "VEC3", 3);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  for (Track& track : clip->tracks) track.times = {0.0f, 3.0f};
  write_clip(doc, 0, *clip);
  ASSERT_EQ(doc.json["accessors"].size(), 5u);
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0], (Json{{"input", 4}, {"output", 1}}));
  EXPECT_EQ(doc.json["animations"][0]["samplers"][1], (Json{{"input", 4}, {"output", 3}}));
}

TEST(WriteClip, KeepsSamplerChannelAndAnimationProperties) {
  GltfBuilder b = animated_node();
  b.json["animations"][0] = Json::parse(R"({
    "name": "Move",
    "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation", "extras": {"t": 1}},
                  "extras": {"c": 2}, "extensions": {"VENDOR_channel": {"x": 3}}}],
    "samplers": [{"input": 0, "interpolation": "STEP", "output": 1, "extras": {"s": 4}}],
    "extras": {"a": 5}
  })");
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].times = {0.0f, 0.5f, 1.0f};
  clip->tracks[0].interpolation = Interpolation::kLinear;
  write_clip(doc, 0, *clip);
  Json expected = b.json["animations"][0];
  expected["samplers"][0]["input"] = 2;
  expected["samplers"][0]["interpolation"] = "LINEAR";  // written, as the input had the property
  EXPECT_EQ(doc.json["animations"][0], expected) << doc.json["animations"][0].dump(2);
}

TEST(WriteClip, WritesANonDefaultInterpolationThatWasAbsent) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].interpolation = Interpolation::kStep;
  write_clip(doc, 0, *clip);
  EXPECT_EQ(doc.json["animations"][0]["samplers"][0], (Json{{"input", 0}, {"output", 1}, {"interpolation", "STEP"}}));
}

TEST(WriteClip, DropsTracksAndChannelsTheClipNoLongerHas) {
  GltfBuilder b = with_animation(Json::parse(R"([{"input": 0, "output": 1, "extras": {"first": 1}},
                                                 {"input": 0, "output": 2, "extras": {"second": 2}}])"),
                                 Json::parse(R"([{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                                                 {"sampler": 1, "target": {"node": 0, "path": "scale"}, "extras": {"c": 1}}])"));
  b.add_floats({0, 1}, "SCALAR", 1, true);
  b.add_floats({0, 0, 0, 1, 1, 1}, "VEC3", 3);
  b.add_floats({1, 1, 1, 2, 2, 2}, "VEC3", 3);
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks.erase(clip->tracks.begin());
  clip->channels.erase(clip->channels.begin());
  clip->channels[0].track = 0;
  clip->name = "Scale only";
  write_clip(doc, 0, *clip);
  EXPECT_EQ(doc.json["animations"][0], Json::parse(R"({
    "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}, "extras": {"c": 1}}],
    "samplers": [{"input": 0, "output": 2, "extras": {"second": 2}}],
    "name": "Scale only"})"));
}

TEST(WriteClip, WritesChangedMorphWeightsAsScalars) {
  ANIM_ASSERT_PARSES(doc, morph_weights("LINEAR", {0, 1, 0.5f, 0.25f}).glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].values = {1, 0, 0.75f, 0.5f};
  write_clip(doc, 0, *clip);
  const int output = doc.json["animations"][0]["samplers"][0]["output"];
  EXPECT_EQ(output, 4);
  EXPECT_EQ(doc.json["accessors"][output]["type"].get<std::string>(), "SCALAR");
  EXPECT_EQ(doc.json["accessors"][output]["count"], 4);
  auto again = read_clip(doc, 0);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->tracks[0].width, 2);
  EXPECT_EQ(again->tracks[0].values, (std::vector<float>{1, 0, 0.75f, 0.5f}));
}

TEST(AppendClip, AppendsANewAnimationWithNewAccessors) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  Clip clip;
  clip.name = "Lift";
  Track track;
  track.width = 3;
  track.times = {1.0f, 2.0f};
  track.values = {0, 0, 0, 0, 5, 0};
  clip.tracks.push_back(track);
  clip.channels.push_back(Channel{0, 0, TrackPath::kTranslation, -1});
  EXPECT_EQ(append_clip(doc, clip), 1);
  EXPECT_EQ(doc.json["animations"][1], Json::parse(R"({
    "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
    "samplers": [{"input": 2, "output": 3}],
    "name": "Lift"})"));
  EXPECT_EQ(doc.json["accessors"][2]["min"], Json::array({1.0}));
  EXPECT_EQ(doc.json["accessors"][2]["max"], Json::array({2.0}));
  EXPECT_EQ(doc.json["accessors"][3]["type"], "VEC3");
  auto again = read_clip(doc, 1);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->tracks.at(0).times, track.times);
  EXPECT_EQ(again->tracks.at(0).values, track.values);
}

TEST(AppendClip, AppendsToADocumentWithoutAnimations) {
  GltfBuilder b;
  b.json["nodes"] = Json::array({Json{{"name", "A"}}});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  ANIM_ASSERT_PARSES(source, animated_node().glb(), no_files());
  auto clip = read_clip(source, 0);
  ASSERT_TRUE(clip);
  EXPECT_EQ(append_clip(doc, *clip), 0);
  auto again = read_clip(doc, 0);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->name, "Move");
  EXPECT_EQ(again->tracks.at(0).values, kMoveValues);
}

// glTF requires a weights sampler's output to be SCALAR, one element per target and key; a copied
// clip has no old sampler to take the element type from.
TEST(AppendClip, WritesMorphWeightsAsScalars) {
  ANIM_ASSERT_PARSES(doc, morph_weights("LINEAR", {0, 1, 0.5f, 0.25f}).glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  const int index = append_clip(doc, *clip);
  const int output = doc.json["animations"][index]["samplers"][0]["output"];
  EXPECT_EQ(doc.json["accessors"][output]["type"].get<std::string>(), "SCALAR");
  EXPECT_EQ(doc.json["accessors"][output]["count"], 4);
}

// ---- node_name (find_animation and select_animations: tests/ops/common_test.cpp) ----

TEST(NodeName, NamesNodesAndToleratesBadIndices) {
  Document doc;
  doc.json = Json::parse(R"({"asset": {"version": "2.0"}, "nodes": [{"name": "Hip"}, {}]})");
  EXPECT_EQ(node_name(doc, 0), "Hip");
  EXPECT_EQ(node_name(doc, 1), "");
  EXPECT_EQ(node_name(doc, 2), "");
  EXPECT_EQ(node_name(doc, -1), "");
}

// ---- every animation of every asset ----

std::vector<std::filesystem::path> asset_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(ANIM_ASSETS_DIR)) {
    const auto ext = entry.path().extension();
    if (ext == ".glb" || ext == ".gltf") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(AnimationIoAssets, UnchangedClipsKeepTheirAccessorsAndSurviveAGlbRoundTrip) {
  const auto files = asset_files();
  ASSERT_GE(files.size(), 20u);
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    ANIM_ASSERT_PARSES(doc, test::read_file_bytes(path), test::files_beside(path));
    const std::size_t accessors = doc.json["accessors"].size();
    std::vector<Clip> clips;
    for (int a = 0; a < static_cast<int>(count_of(doc.json, "animations")); ++a) {
      auto clip = read_clip(doc, a);
      ASSERT_TRUE(clip) << a << ": " << clip.error().pointer << ": " << clip.error().message;
      write_clip(doc, a, *clip);
      clips.push_back(std::move(*clip));
    }
    EXPECT_EQ(doc.json["accessors"].size(), accessors);
    auto files_out = write_document(std::move(doc), WriteOptions{});
    ASSERT_TRUE(files_out) << files_out.error().message;
    ASSERT_EQ(files_out->size(), 1u);
    ANIM_ASSERT_PARSES(out, (*files_out)[0].bytes, no_files());
    EXPECT_EQ(out.json["accessors"].size(), accessors);
    ASSERT_EQ(count_of(out.json, "animations"), clips.size());
    for (std::size_t a = 0; a < clips.size(); ++a) {
      auto again = read_clip(out, static_cast<int>(a));
      ASSERT_TRUE(again) << again.error().message;
      ASSERT_EQ(again->tracks.size(), clips[a].tracks.size());
      for (std::size_t t = 0; t < clips[a].tracks.size(); ++t) {
        EXPECT_EQ(again->tracks[t].times, clips[a].tracks[t].times);
        EXPECT_EQ(again->tracks[t].values, clips[a].tracks[t].values);
        EXPECT_EQ(again->tracks[t].width, clips[a].tracks[t].width);
        EXPECT_EQ(again->tracks[t].interpolation, clips[a].tracks[t].interpolation);
      }
      ASSERT_EQ(again->channels.size(), clips[a].channels.size());
      for (std::size_t c = 0; c < clips[a].channels.size(); ++c) {
        EXPECT_EQ(again->channels[c].node, clips[a].channels[c].node);
        EXPECT_EQ(again->channels[c].path, clips[a].channels[c].path);
        EXPECT_EQ(again->channels[c].track, clips[a].channels[c].track);
      }
    }
  }
}

TEST(AnimationIoAssets, ReadsTheRiggedSimpleClip) {
  const std::filesystem::path path = ANIM_ASSETS_DIR "/RiggedSimple/glTF-Binary/RiggedSimple.glb";
  ANIM_ASSERT_PARSES(doc, test::read_file_bytes(path), test::files_beside(path));
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  ASSERT_EQ(clip->channels.size(), 3u);
  ASSERT_EQ(clip->tracks.size(), 3u);
  for (const Channel& c : clip->channels) EXPECT_EQ(c.node, 4);  // Bone.001
  for (const Track& t : clip->tracks) {
    EXPECT_EQ(t.key_count(), 50u);
    EXPECT_EQ(t.interpolation, Interpolation::kLinear);
    EXPECT_NEAR(t.start_s(), 0.0416666f, 1e-6f);
    EXPECT_NEAR(t.end_s(), 2.0833330f, 1e-6f);
  }
}

}  // namespace
}  // namespace anim
