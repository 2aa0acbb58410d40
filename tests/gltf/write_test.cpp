// Tests for write_document: GLB/gltf/embedded layout, round trips that keep every JSON property, determinism, pruning
// and renumbering.
#include "libanim/gltf/document.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/uri.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::animated_node;
using test::bytes_text;
using test::get_u32;
using test::GltfBuilder;
using test::kChunkBin;
using test::kChunkJson;
using test::kMagicGltf;
using test::memory_files;
using test::no_files;
using test::text_bytes;
using test::to_bytes;

const Bytes kPng = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 1, 2, 3};  // 11 bytes: not a multiple of 4
const Bytes kJpeg = {0xFF, 0xD8, 0xFF, 0xE0, 7, 7};

std::vector<OutputFile> write_ok(Document doc, FileFormat format, std::string bin_name = "out.bin") {
  WriteOptions options;
  options.format = format;
  options.bin_name = std::move(bin_name);
  auto files = write_document(std::move(doc), options);
  EXPECT_TRUE(files) << files.error().message;
  return files ? std::move(*files) : std::vector<OutputFile>{};
}

// The JSON chunk of a GLB, parsed.
Json glb_json(const Bytes& glb) {
  const std::uint32_t length = get_u32(glb, 12);
  return Json::parse(glb.begin() + 20, glb.begin() + 20 + length);
}

// The payload of a GLB's BIN chunk (with its padding), empty when there is none.
Bytes glb_bin(const Bytes& glb) {
  const std::size_t at = 20 + get_u32(glb, 12);
  if (at >= glb.size()) return {};
  const std::uint32_t length = get_u32(glb, at);
  return Bytes(glb.begin() + at + 8, glb.begin() + at + 8 + length);
}

// A document that uses a bit of everything a tool must pass through untouched.
GltfBuilder rich_document() {
  GltfBuilder b(Json::parse(R"({
    "asset": {"version": "2.0", "generator": "anim-tools tests", "copyright": "\u00a9 2024 Test \"Quotes\"",
              "extras": {"build": 7}},
    "extensionsUsed": ["KHR_animation_pointer", "KHR_materials_emissive_strength", "VENDOR_unknown_thing"],
    "extensions": {"VENDOR_unknown_thing": {"settings": [1, 2.5, "three"], "nested": {"deep": null}}},
    "scene": 0,
    "scenes": [{"name": "Main", "nodes": [0], "extras": {"lit": true}}],
    "nodes": [{"name": "Cube", "mesh": 0, "translation": [1, 2, 3], "extras": {"tag": "root"},
               "extensions": {"VENDOR_unknown_thing": {"id": 42}}}],
    "materials": [{"name": "Glow", "emissiveFactor": [1, 0.5, 0],
                   "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4.5}}}],
    "extras": {"top": "level", "number": 0.1}
  })"));
  const int input = b.add_floats({0, 0.5f, 1}, "SCALAR", 1, true);
  const int translation = b.add_floats({0, 0, 0, 0, 1, 0, 0, 2, 0}, "VEC3", 3);
  const int strength = b.add_floats({1, 4.5f, 1}, "SCALAR", 1);
  const int position = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
  b.json["meshes"] = Json::array(
      {Json{{"name", "Tri"},
            {"primitives",
             Json::array({Json{{"attributes", {{"POSITION", position}}}, {"material", 0}, {"extras", {{"p", 1}}}}})}}});
  b.json["animations"] = Json::parse(R"([{
    "name": "Pulse",
    "channels": [
      {"sampler": 0, "target": {"node": 0, "path": "translation"}, "extras": {"c": 0}},
      {"sampler": 1, "target": {"path": "pointer", "extensions": {"KHR_animation_pointer":
        {"pointer": "/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength"}}}}
    ],
    "samplers": [{"input": 0, "output": 1, "interpolation": "LINEAR", "extras": {"s": 0}},
                 {"input": 0, "output": 2, "interpolation": "STEP"}],
    "extras": {"take": 3}
  }])");
  EXPECT_EQ(input, 0);
  EXPECT_EQ(translation, 1);
  EXPECT_EQ(strength, 2);
  return b;
}

TEST(WriteDocument, GlbRoundTripKeepsEveryJsonProperty) {
  const GltfBuilder b = rich_document();
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].relative_path, "");
  ANIM_ASSERT_PARSES(again, files[0].bytes, no_files());
  EXPECT_EQ(again.json, b.with_buffer(std::nullopt)) << again.json.dump(2);
  ASSERT_EQ(again.buffers.size(), 1u);
  EXPECT_EQ(again.buffers[0], b.bin);
  EXPECT_EQ(again.json["asset"]["copyright"], "\u00a9 2024 Test \"Quotes\"");
  EXPECT_EQ(again.json["animations"][0]["channels"][1]["target"]["extensions"]["KHR_animation_pointer"]["pointer"],
            "/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength");
}

TEST(WriteDocument, GlbRoundTripOfAnEditedClipKeepsPointerChannelsAndExtras) {
  GltfBuilder b = rich_document();
  b.json["extensionsUsed"] = Json::array({"KHR_animation_pointer", "KHR_materials_emissive_strength"});
  b.json.erase("extensions");
  b.json["nodes"][0].erase("extensions");
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  for (Track& track : clip->tracks)
    for (float& t : track.times) t *= 2.0f;
  write_clip(doc, 0, *clip);
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  ANIM_ASSERT_PARSES(again, files[0].bytes, no_files());
  Json expected = b.json["animations"][0];
  expected["samplers"][0]["input"] = 3;  // the old times are dropped; the new ones come last
  expected["samplers"][1]["input"] = 3;
  expected["samplers"][0]["output"] = 0;
  expected["samplers"][1]["output"] = 1;
  EXPECT_EQ(again.json["animations"][0], expected) << again.json["animations"][0].dump(2);
  EXPECT_EQ(again.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"], 2);
  EXPECT_EQ(again.json["asset"], b.json["asset"]);
  EXPECT_EQ(again.json["materials"], b.json["materials"]);
  EXPECT_EQ(again.json["extras"], b.json["extras"]);
  EXPECT_EQ(*read_accessor_floats(again, 3), (std::vector<float>{0, 1, 2}));
}

TEST(WriteDocument, IsByteIdenticalWhenWrittenTwice) {
  GltfBuilder b = rich_document();
  b.json["images"] = Json::array({Json{{"uri", "skin.png"}}});
  ANIM_ASSERT_PARSES(doc, b.glb(), memory_files({{"skin.png", kPng}}));
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].values[4] = 1.25f;
  write_clip(doc, 0, *clip);
  for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf, FileFormat::kEmbedded}) {
    const auto first = write_ok(doc, format);
    const auto second = write_ok(doc, format);
    ASSERT_EQ(first.size(), second.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(first[i].relative_path, second[i].relative_path);
      EXPECT_EQ(first[i].bytes, second[i].bytes) << "file " << i << " of format " << static_cast<int>(format);
    }
  }
}

TEST(WriteDocument, RewritingItsOwnOutputGivesTheSameBytes) {
  GltfBuilder b = rich_document();
  ANIM_ASSERT_PARSES(doc, b.embedded(), no_files());
  const auto first = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(first.size(), 1u);
  ANIM_ASSERT_PARSES(again, first[0].bytes, no_files());
  const auto second = write_ok(std::move(again), FileFormat::kGlb);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(first[0].bytes, second[0].bytes);
}

TEST(WriteDocument, GlbContainerIsAlignedAndPadded) {
  GltfBuilder b;
  b.add_accessor(b.add_view({1, 2, 3}), 5121, "SCALAR", 3);  // a 3-byte buffer: BIN needs 1 byte of padding
  b.json["nodes"] = Json::array({Json{{"name", "x"}}});      // JSON text whose length is not a multiple of 4 either
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  const Bytes& glb = files[0].bytes;
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(get_u32(glb, 0), kMagicGltf);
  EXPECT_EQ(get_u32(glb, 4), 2u);
  EXPECT_EQ(get_u32(glb, 8), glb.size());
  const std::uint32_t json_length = get_u32(glb, 12);
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(get_u32(glb, 16), kChunkJson);
  const std::string json_text(glb.begin() + 20, glb.begin() + 20 + json_length);
  const std::string dumped = glb_json(glb).dump();
  ASSERT_LE(dumped.size(), json_text.size());
  EXPECT_EQ(json_text.substr(0, dumped.size()), dumped);
  EXPECT_EQ(json_text.substr(dumped.size()), std::string(json_text.size() - dumped.size(), ' '));
  const std::size_t bin_at = 20 + json_length;
  EXPECT_EQ(get_u32(glb, bin_at), 4u);
  EXPECT_EQ(get_u32(glb, bin_at + 4), kChunkBin);
  EXPECT_EQ(glb_bin(glb), (Bytes{1, 2, 3, 0}));
  EXPECT_EQ(glb.size(), bin_at + 8 + 4);
  EXPECT_EQ(glb_json(glb)["buffers"], Json::parse(R"([{"byteLength": 3}])"));
}

TEST(WriteDocument, GlbWithoutDataHasNoBinChunkAndNoBuffers) {
  const Json json = {{"asset", {{"version", "2.0"}}}, {"nodes", Json::array({Json{{"name", "Only"}}})}};
  ANIM_ASSERT_PARSES(doc, text_bytes(json.dump()), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  const Bytes& glb = files[0].bytes;
  EXPECT_EQ(glb.size(), 20u + get_u32(glb, 12));
  EXPECT_EQ(glb_json(glb), json);
}

TEST(WriteDocument, AnUnknownExtensionDisablesPruning) {
  GltfBuilder b = animated_node();
  b.json["extensionsUsed"] = Json::array({"VENDOR_references_accessors"});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].times = {0.0f, 2.0f, 4.0f};
  write_clip(doc, 0, *clip);
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  ANIM_ASSERT_PARSES(out, files[0].bytes, no_files());
  // The old input accessor is kept where it was: the extension might still reference it.
  ASSERT_EQ(out.json["accessors"].size(), 3u);
  EXPECT_EQ(out.json["bufferViews"].size(), 3u);
  EXPECT_EQ(*read_accessor_floats(out, 0), test::kMoveTimes);
  EXPECT_EQ(out.json["animations"][0]["samplers"][0]["input"], 2);
  EXPECT_EQ(*read_accessor_floats(out, 2), (std::vector<float>{0, 2, 4}));
}

TEST(WriteDocument, KnownExtensionsDoNotDisablePruning) {
  GltfBuilder b = animated_node();
  b.json["extensionsUsed"] = Json::array({"KHR_materials_unlit", "KHR_texture_transform"});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip);
  clip->tracks[0].times = {0.0f, 2.0f, 4.0f};
  write_clip(doc, 0, *clip);
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ANIM_ASSERT_PARSES(out, files.at(0).bytes, no_files());
  ASSERT_EQ(out.json["accessors"].size(), 2u);
  EXPECT_EQ(out.json["animations"][0]["samplers"][0], (Json{{"input", 1}, {"output", 0}}));
  EXPECT_EQ(*read_accessor_floats(out, 1), (std::vector<float>{0, 2, 4}));
  EXPECT_EQ(*read_accessor_floats(out, 0), test::kMoveValues);
}

TEST(WriteDocument, KeepsAccessorsAndBufferViewsUnusedAtLoad) {
  GltfBuilder b = animated_node();
  const int unused_accessor = b.add_floats({7, 8}, "SCALAR", 1);
  const int unused_view = b.add_view({1, 2, 3, 4, 5});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ANIM_ASSERT_PARSES(out, files.at(0).bytes, no_files());
  ASSERT_EQ(out.json["accessors"].size(), 3u);
  ASSERT_EQ(out.json["bufferViews"].size(), 4u);
  EXPECT_EQ(*read_accessor_floats(out, unused_accessor), (std::vector<float>{7, 8}));
  const auto view = buffer_view_bytes(out, unused_view);
  EXPECT_EQ(Bytes(view.begin(), view.end()), (Bytes{1, 2, 3, 4, 5}));
  EXPECT_EQ(out.json, b.with_buffer(std::nullopt));
}

TEST(WriteDocument, DropsWhatAnEditOrphanedAndRenumbersEveryReference) {
  GltfBuilder b;
  b.json["extensionsUsed"] = Json::array({"EXT_mesh_gpu_instancing"});
  const int times = b.add_floats({0, 1, 2}, "SCALAR", 1, true);                     // accessor 0, view 0
  const int image_view = b.add_view(kPng);                                          // view 1
  const int position = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);  // accessor 1, view 2
  const int indices = b.add_accessor(b.add_view(to_bytes(std::vector<std::uint16_t>{0, 1, 2})), 5123, "SCALAR", 3);
  const int target = b.add_accessor(-1, 5126, "VEC3", 3);                          // accessor 3, sparse
  const int sparse_indices = b.add_view({1});                                      // view 4
  const int sparse_values = b.add_view(to_bytes(std::vector<float>{0, 0.5f, 0}));  // view 5
  b.json["accessors"][target]["sparse"] = {{"count", 1},
                                           {"indices", {{"bufferView", sparse_indices}, {"componentType", 5121}}},
                                           {"values", {{"bufferView", sparse_values}}}};
  std::vector<float> identity(16, 0.0f);
  identity[0] = identity[5] = identity[10] = identity[15] = 1.0f;
  const int ibm = b.add_floats(identity, "MAT4", 16);                       // accessor 4, view 6
  const int output = b.add_floats({0, 0, 0, 1, 1, 1, 2, 2, 2}, "VEC3", 3);  // accessor 5, view 7
  const int instances = b.add_floats({0, 0, 0, 5, 0, 0}, "VEC3", 3);        // accessor 6, view 8
  const int unused = b.add_floats({42}, "SCALAR", 1);                       // accessor 7, view 9
  ASSERT_EQ(std::vector<int>({times, image_view, position, indices, target, sparse_indices, sparse_values, ibm, output,
                              instances, unused}),
            std::vector<int>({0, 1, 1, 2, 3, 4, 5, 4, 5, 6, 7}));
  b.json["images"] = Json::array({Json{{"bufferView", image_view}, {"mimeType", "image/png"}}});
  b.json["meshes"] =
      Json::array({Json{{"primitives", Json::array({Json{{"attributes", {{"POSITION", position}}},
                                                         {"indices", indices},
                                                         {"targets", Json::array({Json{{"POSITION", target}}})}}})}}});
  b.json["nodes"] =
      Json::array({Json{{"name", "Body"},
                        {"mesh", 0},
                        {"skin", 0},
                        {"children", {1}},
                        {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", instances}}}}}}}},
                   Json{{"name", "Joint"}}});
  b.json["skins"] = Json::array({Json{{"inverseBindMatrices", ibm}, {"joints", {1}}}});
  b.json["animations"] = Json::array(
      {Json{{"channels", Json::array({Json{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}}})},
            {"samplers", Json::array({Json{{"input", times}, {"output", output}}})}}});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());

  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip) << clip.error().message;
  clip->tracks[0].times = {0.0f, 0.5f, 3.0f};  // new times orphan accessor 0 and view 0
  write_clip(doc, 0, *clip);
  EXPECT_EQ(doc.json["accessors"].size(), 9u);
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  ANIM_ASSERT_PARSES(out, files[0].bytes, no_files());
  const Json& j = out.json;

  // Accessors 1..8 become 0..7; views 1..10 become 0..9.
  ASSERT_EQ(j["accessors"].size(), 8u);
  ASSERT_EQ(j["bufferViews"].size(), 10u);
  EXPECT_EQ(j["meshes"][0]["primitives"][0]["attributes"]["POSITION"], 0);
  EXPECT_EQ(j["meshes"][0]["primitives"][0]["indices"], 1);
  EXPECT_EQ(j["meshes"][0]["primitives"][0]["targets"][0]["POSITION"], 2);
  EXPECT_EQ(j["skins"][0]["inverseBindMatrices"], 3);
  EXPECT_EQ(j["animations"][0]["samplers"][0]["output"], 4);
  EXPECT_EQ(j["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"], 5);
  EXPECT_EQ(j["animations"][0]["samplers"][0]["input"], 7);
  EXPECT_EQ(j["images"][0]["bufferView"], 0);
  EXPECT_EQ(j["accessors"][0]["bufferView"], 1);
  EXPECT_EQ(j["accessors"][1]["bufferView"], 2);
  EXPECT_FALSE(j["accessors"][2].contains("bufferView"));
  EXPECT_EQ(j["accessors"][2]["sparse"]["indices"]["bufferView"], 3);
  EXPECT_EQ(j["accessors"][2]["sparse"]["values"]["bufferView"], 4);
  EXPECT_EQ(j["accessors"][3]["bufferView"], 5);
  EXPECT_EQ(j["accessors"][4]["bufferView"], 6);
  EXPECT_EQ(j["accessors"][5]["bufferView"], 7);
  EXPECT_EQ(j["accessors"][6]["bufferView"], 8);  // unused at load: kept
  EXPECT_EQ(j["accessors"][7]["bufferView"], 9);
  EXPECT_EQ(j["accessors"][7]["min"], Json::array({0.0}));
  EXPECT_EQ(j["accessors"][7]["max"], Json::array({3.0}));

  // The data moved with the references.
  const auto image = buffer_view_bytes(out, 0);
  EXPECT_EQ(Bytes(image.begin(), image.end()), kPng);
  EXPECT_EQ(*read_accessor_floats(out, 0), (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  EXPECT_EQ(*read_accessor_uints(out, 1), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(*read_accessor_floats(out, 2), (std::vector<float>{0, 0, 0, 0, 0.5f, 0, 0, 0, 0}));
  EXPECT_EQ(*read_accessor_floats(out, 3), identity);
  EXPECT_EQ(*read_accessor_floats(out, 5), (std::vector<float>{0, 0, 0, 5, 0, 0}));
  EXPECT_EQ(*read_accessor_floats(out, 6), (std::vector<float>{42}));
  auto again = read_clip(out, 0);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->tracks[0].times, (std::vector<float>{0, 0.5f, 3}));
  EXPECT_EQ(again->tracks[0].values, (std::vector<float>{0, 0, 0, 1, 1, 1, 2, 2, 2}));

  // The old times are gone from the buffer: it holds exactly the kept views, each 4-byte aligned.
  std::size_t packed = 0;
  for (const Json& view : j["bufferViews"]) packed = (packed + 3) / 4 * 4 + view["byteLength"].get<std::size_t>();
  EXPECT_EQ(j["buffers"][0]["byteLength"], packed);
}

TEST(WriteDocument, PacksBufferViewsFromSeveralBuffersInto4ByteAlignedSlots) {
  // Views at unaligned offsets in two input buffers.
  Bytes first(16), second = {100, 101, 102, 103, 104};
  for (std::size_t i = 0; i < first.size(); ++i) first[i] = static_cast<std::uint8_t>(i + 1);
  Json json = Json::parse(R"({
    "asset": {"version": "2.0"},
    "bufferViews": [
      {"buffer": 0, "byteLength": 3},
      {"buffer": 0, "byteOffset": 3, "byteLength": 5},
      {"buffer": 1, "byteOffset": 1, "byteLength": 1},
      {"buffer": 0, "byteOffset": 9, "byteLength": 7}
    ],
    "accessors": [
      {"bufferView": 0, "componentType": 5121, "count": 3, "type": "SCALAR"},
      {"bufferView": 1, "componentType": 5121, "count": 5, "type": "SCALAR"},
      {"bufferView": 2, "componentType": 5121, "count": 1, "type": "SCALAR"},
      {"bufferView": 3, "componentType": 5121, "count": 7, "type": "SCALAR"}
    ]
  })");
  json["buffers"] = Json::array(
      {Json{{"name", "main"},
            {"uri", make_data_uri("application/octet-stream", first)},
            {"byteLength", 16},
            {"extras", {{"k", "v"}}}},
       Json{{"name", "second"}, {"uri", make_data_uri("application/octet-stream", second)}, {"byteLength", 5}}});
  ANIM_ASSERT_PARSES(doc, text_bytes(json.dump()), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ANIM_ASSERT_PARSES(out, files.at(0).bytes, no_files());
  const Json& j = out.json;
  EXPECT_EQ(j["bufferViews"], Json::parse(R"([
      {"buffer": 0, "byteLength": 3},
      {"buffer": 0, "byteOffset": 4, "byteLength": 5},
      {"buffer": 0, "byteOffset": 12, "byteLength": 1},
      {"buffer": 0, "byteOffset": 16, "byteLength": 7}])"));
  // One buffer, with the first input buffer's name and extras.
  EXPECT_EQ(j["buffers"], Json::parse(R"([{"name": "main", "extras": {"k": "v"}, "byteLength": 23}])"));
  // The BIN chunk as read back: 23 bytes of data plus one byte of chunk padding.
  EXPECT_EQ(out.buffers[0], (Bytes{1, 2, 3, 0, 4, 5, 6, 7, 8, 0, 0, 0, 101, 0, 0, 0, 10, 11, 12, 13, 14, 15, 16, 0}));
  EXPECT_EQ(*read_accessor_uints(out, 1), (std::vector<std::uint32_t>{4, 5, 6, 7, 8}));
  EXPECT_EQ(*read_accessor_uints(out, 2), (std::vector<std::uint32_t>{101}));
  EXPECT_EQ(*read_accessor_uints(out, 3), (std::vector<std::uint32_t>{10, 11, 12, 13, 14, 15, 16}));
}

// Images of every kind: file, file outside the folder, percent-encoded file, data URI, URL, bufferView.
GltfBuilder document_with_images() {
  GltfBuilder b = animated_node();
  const int view = b.add_view(kJpeg);
  b.json["images"] = Json::array(
      {Json{{"uri", "textures/skin.png"}}, Json{{"uri", "../outside.jpg"}, {"name", "outside"}},
       Json{{"uri", "my%20tex.png"}, {"mimeType", "image/png"}}, Json{{"uri", make_data_uri("image/png", kPng)}},
       Json{{"uri", "https://example.com/far.png"}}, Json{{"bufferView", view}, {"mimeType", "image/jpeg"}}});
  return b;
}

UriReader image_files() {
  return memory_files({{"textures/skin.png", kPng}, {"../outside.jpg", kJpeg}, {"my tex.png", kPng}});
}

TEST(WriteDocument, GltfFormatWritesTheBinAndImagesAsSideFiles) {
  const GltfBuilder b = document_with_images();
  ANIM_ASSERT_PARSES(doc, b.glb(), image_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGltf, "scene data.bin");
  ASSERT_EQ(files.size(), 6u);
  EXPECT_EQ(files[0].relative_path, "");
  EXPECT_EQ(files[1].relative_path, "scene data.bin");
  EXPECT_EQ(files[2].relative_path, "textures/skin.png");
  EXPECT_EQ(files[3].relative_path, "outside.jpg");  // kept inside the output folder
  EXPECT_EQ(files[4].relative_path, "my tex.png");
  EXPECT_EQ(files[2].bytes, kPng);
  EXPECT_EQ(files[3].bytes, kJpeg);
  EXPECT_EQ(files[4].bytes, kPng);
  EXPECT_EQ(files[5].relative_path, "scene data-image5.jpg");  // the GLB's bufferView image: output and index
  EXPECT_EQ(files[5].bytes, kJpeg);

  const std::string text = bytes_text(files[0].bytes);
  EXPECT_EQ(text.substr(0, 14), "{\n  \"asset\": {");
  EXPECT_EQ(text.back(), '\n');
  const Json j = Json::parse(text);
  EXPECT_EQ(j["buffers"], (Json::array({Json{{"uri", "scene%20data.bin"}, {"byteLength", files[1].bytes.size()}}})));
  EXPECT_EQ(j["images"][0], (Json{{"uri", "textures/skin.png"}}));
  EXPECT_EQ(j["images"][1], (Json{{"uri", "outside.jpg"}, {"name", "outside"}}));
  EXPECT_EQ(j["images"][2], (Json{{"uri", "my%20tex.png"}, {"mimeType", "image/png"}}));
  EXPECT_EQ(j["images"][3], b.json["images"][3]);  // a data URI stays embedded
  EXPECT_EQ(j["images"][4], b.json["images"][4]);
  EXPECT_EQ(j["images"][5], (Json{{"mimeType", "image/jpeg"}, {"uri", "scene%20data-image5.jpg"}}));
  EXPECT_EQ(j["bufferViews"].size(), 2u);  // the image's view went with it

  std::map<std::string, Bytes> side;
  for (std::size_t i = 1; i < files.size(); ++i) side[files[i].relative_path] = files[i].bytes;
  ANIM_ASSERT_PARSES(again, files[0].bytes, memory_files(side));
  EXPECT_EQ(*read_accessor_floats(again, 1), test::kMoveValues);
  EXPECT_EQ(again.image_bytes[0], kPng);
  EXPECT_EQ(again.image_bytes[1], kJpeg);
  EXPECT_EQ(again.image_bytes[3], kPng);
  EXPECT_EQ(again.image_bytes[5], kJpeg);
}

// A GLB's images live in its BIN chunk; a .gltf written from it puts each in a file named from
// the image's name (with its mimeType's extension), never on the .bin's name.
TEST(WriteDocument, GltfFormatNamesBufferViewImagesFromTheirNames) {
  GltfBuilder b = animated_node();
  const int png = b.add_view(kPng);
  const int jpeg = b.add_view(kJpeg);
  const int named_like_bin = b.add_view(kPng);
  b.json["images"] = Json::array({Json{{"name", "Fox skin"}, {"bufferView", png}, {"mimeType", "image/png"}},
                                  Json{{"name", "../up/photo.jpg"}, {"bufferView", jpeg}, {"mimeType", "image/jpeg"}},
                                  Json{{"name", "out"}, {"bufferView", named_like_bin}, {"mimeType", "image/png"}}});
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGltf, "out.png");
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[2].relative_path, "Fox skin.png");
  EXPECT_EQ(files[3].relative_path, ".._up_photo.jpg");  // separators replaced: stays in the folder
  EXPECT_EQ(files[4].relative_path, "out-1.png");        // the .bin's name is taken
  const Json j = Json::parse(bytes_text(files[0].bytes));
  EXPECT_EQ(j["images"][0]["uri"], "Fox%20skin.png");
  EXPECT_FALSE(j["images"][0].contains("bufferView"));
  EXPECT_EQ(j["images"][0]["name"], "Fox skin");
  EXPECT_EQ(j["bufferViews"].size(), 2u);  // only the animation's data is left in the .bin
  std::map<std::string, Bytes> side;
  for (std::size_t i = 1; i < files.size(); ++i) side[files[i].relative_path] = files[i].bytes;
  ANIM_ASSERT_PARSES(again, files[0].bytes, memory_files(side));
  EXPECT_EQ(again.image_bytes[0], kPng);
  EXPECT_EQ(again.image_bytes[1], kJpeg);
  // The embedded format keeps them in the buffer: one file, nothing beside it.
  ANIM_ASSERT_PARSES(doc2, b.glb(), no_files());
  EXPECT_EQ(write_ok(std::move(doc2), FileFormat::kEmbedded).size(), 1u);
}

// "../a/skin.png" and "../b/skin.png" both have to stay inside the output folder; they must not
// end up as one file, or one image silently replaces the other.
TEST(WriteDocument, GltfFormatGivesDistinctImagesDistinctSideFiles) {
  GltfBuilder b = animated_node();
  b.json["images"] = Json::array({Json{{"uri", "../a/skin.png"}}, Json{{"uri", "../b/skin.png"}}});
  ANIM_ASSERT_PARSES(doc, b.glb(), memory_files({{"../a/skin.png", kPng}, {"../b/skin.png", kJpeg}}));
  const auto files = write_ok(std::move(doc), FileFormat::kGltf);
  ASSERT_EQ(files.size(), 4u);
  EXPECT_NE(files[2].relative_path, files[3].relative_path);
  std::map<std::string, Bytes> side;
  for (std::size_t i = 1; i < files.size(); ++i) side[files[i].relative_path] = files[i].bytes;
  ANIM_ASSERT_PARSES(again, files[0].bytes, memory_files(side));
  EXPECT_EQ(again.image_bytes[0], kPng);
  EXPECT_EQ(again.image_bytes[1], kJpeg);
}

// Side-file names come from untrusted uris: whatever the uri, the name stays inside the output
// folder (no absolute path, no "." or ".." segment, no backslash, control character or NUL).
TEST(WriteDocument, GltfFormatSideFileNamesCannotEscapeTheOutputFolder) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"%2Fproc%2Fself%2Fenviron", "proc/self/environ"},
      {"/etc/passwd", "etc/passwd"},
      {"..%2F..%2Fetc%2Fpasswd", "etc/passwd"},
      {"textures/../../../x.png", "x.png"},
      {"a/./b/../c.png", "a/c.png"},
      {"..\\..\\win\\x.png", "win/x.png"},
      {"sub%5C..%5C..%5Cy.png", "y.png"},
      {"evil%0A%0D%1B%7F.png", "evil.png"},
      {"..", "image"},
      {"%2E%2E/%2E/", "image"},
      {".%01.", "image"},  // ".\x01." is ".." once the control character is gone
  };
  GltfBuilder b = animated_node();
  Json images = Json::array();
  for (const auto& c : cases) images.push_back(Json{{"uri", c.first}});
  b.json["images"] = images;
  // A reader that hands every path the same bytes: the writer alone is under test here.
  const UriReader any_file = [](const std::string&) -> Result<Bytes> { return kPng; };
  ANIM_ASSERT_PARSES(doc, b.glb(), any_file);
  const auto files = write_ok(std::move(doc), FileFormat::kGltf);
  const Json j = Json::parse(bytes_text(files[0].bytes));
  std::vector<std::string> written;
  for (std::size_t i = 2; i < files.size(); ++i) written.push_back(files[i].relative_path);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = percent_decode(j["images"][i]["uri"].get<std::string>());
    // Two cases flatten to the same name ("image"): the later one gets a numbered name instead.
    EXPECT_TRUE(path == cases[i].second ||
                path.rfind(cases[i].second.substr(0, cases[i].second.find('.')) + "-", 0) == 0)
        << cases[i].first << " -> " << path;
    EXPECT_TRUE(path_is_inside(path, "")) << path;
    EXPECT_EQ(path.find('\\'), std::string::npos) << path;
    for (const char c : path) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << path;
  }
  for (const auto& p : written) {
    EXPECT_NE(p.front(), '/') << p;
    EXPECT_EQ(lexically_normal_path(p), p) << "no '.', '..' or empty segment in " << p;
  }
}

TEST(WriteDocument, GltfFormatNamesTheBinOutBinByDefault) {
  ANIM_ASSERT_PARSES(doc, animated_node().glb(), no_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGltf);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1].relative_path, "out.bin");
  EXPECT_EQ(files[1].bytes, animated_node().bin);
  EXPECT_EQ(Json::parse(bytes_text(files[0].bytes))["buffers"][0]["uri"], "out.bin");
}

TEST(WriteDocument, EmbeddedFormatWritesDataUris) {
  const GltfBuilder b = document_with_images();
  ANIM_ASSERT_PARSES(doc, b.glb(), image_files());
  const auto files = write_ok(std::move(doc), FileFormat::kEmbedded);
  ASSERT_EQ(files.size(), 1u);
  const Json j = Json::parse(bytes_text(files[0].bytes));
  const std::string buffer_uri = j["buffers"][0]["uri"];
  EXPECT_EQ(buffer_uri.rfind("data:application/octet-stream;base64,", 0), 0u) << buffer_uri;
  Bytes packed = b.bin;
  const auto decoded = decode_data_uri(buffer_uri);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(*decoded, packed);
  EXPECT_EQ(j["buffers"][0]["byteLength"], packed.size());
  EXPECT_EQ(j["images"][0]["uri"], make_data_uri("image/png", kPng));    // sniffed
  EXPECT_EQ(j["images"][1]["uri"], make_data_uri("image/jpeg", kJpeg));  // sniffed
  EXPECT_EQ(j["images"][2]["uri"], make_data_uri("image/png", kPng));    // declared
  EXPECT_EQ(j["images"][3], b.json["images"][3]);
  EXPECT_EQ(j["images"][4], b.json["images"][4]);
  EXPECT_EQ(j["images"][5], b.json["images"][5]);
  ANIM_ASSERT_PARSES(again, files[0].bytes, no_files());
  EXPECT_EQ(again.image_bytes[0], kPng);
  EXPECT_EQ(again.image_bytes[1], kJpeg);
}

TEST(WriteDocument, GlbFormatMovesImagesIntoBufferViewsWithMimeTypes) {
  GltfBuilder b = document_with_images();
  b.json["images"].push_back(Json{{"uri", make_data_uri("application/octet-stream", kJpeg)}});
  ANIM_ASSERT_PARSES(doc, b.embedded(), image_files());
  const auto files = write_ok(std::move(doc), FileFormat::kGlb);
  ASSERT_EQ(files.size(), 1u);
  ANIM_ASSERT_PARSES(out, files[0].bytes, no_files());
  const Json& images = out.json["images"];
  ASSERT_EQ(out.json["bufferViews"].size(), 8u);  // 3 of the input, then one per embedded image in order
  EXPECT_EQ(images[0], (Json{{"mimeType", "image/png"}, {"bufferView", 3}}));
  EXPECT_EQ(images[1], (Json{{"name", "outside"}, {"mimeType", "image/jpeg"}, {"bufferView", 4}}));
  EXPECT_EQ(images[2], (Json{{"mimeType", "image/png"}, {"bufferView", 5}}));
  EXPECT_EQ(images[3], (Json{{"mimeType", "image/png"}, {"bufferView", 6}}));  // from the data URI
  EXPECT_EQ(images[4], b.json["images"][4]);                                   // a URL stays a URL
  EXPECT_EQ(images[5], b.json["images"][5]);
  EXPECT_EQ(images[6], (Json{{"mimeType", "image/jpeg"}, {"bufferView", 7}}));  // sniffed past octet-stream
  const std::vector<Bytes> expected = {kPng, kJpeg, kPng, kPng, kJpeg};
  for (int k = 0; k < 5; ++k) {
    const Json& view = out.json["bufferViews"][3 + k];
    EXPECT_EQ(view.value("byteOffset", std::size_t{0}) % 4, 0u);
    const auto bytes = buffer_view_bytes(out, 3 + k);
    EXPECT_EQ(Bytes(bytes.begin(), bytes.end()), expected[k]) << "image view " << 3 + k;
  }
  for (const Bytes& image : out.image_bytes) EXPECT_TRUE(image.empty());
}

// OutputBytes::kPieces (how the tools write): every file's bytes then its tail join to the kJoined
// bytes, and the buffer data is not copied: a tail span is either bytes of the document's buffers and
// images (kept alive by `storage`) or at most 3 bytes of zero padding.
TEST(WriteDocument, PiecesJoinToTheJoinedBytesWithoutCopyingTheBuffers) {
  const GltfBuilder b = document_with_images();
  ANIM_ASSERT_PARSES(doc, b.glb(), image_files());
  for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf, FileFormat::kEmbedded}) {
    SCOPED_TRACE(static_cast<int>(format));
    const auto joined = write_ok(doc, format);
    WriteOptions options;
    options.format = format;
    options.bytes = OutputBytes::kPieces;
    auto pieces = write_document(Document(doc), options);
    ASSERT_TRUE(pieces) << pieces.error().message;
    ASSERT_EQ(pieces->size(), joined.size());
    for (std::size_t i = 0; i < joined.size(); ++i) {
      const OutputFile& file = (*pieces)[i];
      EXPECT_EQ(file.relative_path, joined[i].relative_path);
      EXPECT_TRUE(joined[i].tail.empty());
      Bytes all = file.bytes;
      for (const auto& piece : file.tail) {
        all.insert(all.end(), piece.begin(), piece.end());
        bool in_storage = false;
        for (const Bytes& kept : *file.storage)
          in_storage = in_storage || (!kept.empty() && piece.data() >= kept.data() &&
                                      piece.data() + piece.size() <= kept.data() + kept.size());
        const bool padding =
            piece.size() <= 3 && std::all_of(piece.begin(), piece.end(), [](auto c) { return c == 0; });
        EXPECT_TRUE(in_storage || padding) << "a piece of " << piece.size() << " bytes of file " << i;
      }
      EXPECT_EQ(all, joined[i].bytes) << "file " << i;
      EXPECT_EQ(file.size(), joined[i].bytes.size());
    }
    // The buffer's data (a GLB's BIN chunk, a .gltf's .bin) stays in the document's buffers.
    const bool has_bin = format != FileFormat::kEmbedded;
    const OutputFile& bin_file = (*pieces)[format == FileFormat::kGltf ? 1 : 0];
    EXPECT_EQ(!bin_file.tail.empty(), has_bin);
    if (format == FileFormat::kGltf) {
      EXPECT_TRUE(bin_file.bytes.empty());
    }
  }
}

}  // namespace
}  // namespace anim
