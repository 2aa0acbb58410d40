// Tests for parse_document: .gltf and .glb input, external and embedded data, and one test per rejection (code, JSON
// pointer, message).
#include "libanim/gltf/document.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/uri.h"
#include "support/gltf_builder.h"

namespace anim {
namespace {

using test::animated_node;
using test::fails_with;
using test::glb_of_chunks;
using test::GlbChunk;
using test::GltfBuilder;
using test::kChunkBin;
using test::kChunkJson;
using test::memory_files;
using test::no_files;
using test::text_bytes;
using test::to_bytes;

Result<Document> parse_text(const std::string& text, const UriReader& reader = no_files()) {
  return parse_document(text_bytes(text), reader);
}

Result<Document> parse_json(const Json& json, const UriReader& reader = no_files()) {
  return parse_text(json.dump(), reader);
}

// ---- accepted input ----

TEST(ParseDocument, ReadsAGlbWithItsBinChunk) {
  const GltfBuilder b = animated_node();
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(doc.source_format, FileFormat::kGlb);
  ASSERT_EQ(doc.buffers.size(), 1u);
  EXPECT_EQ(doc.buffers[0], b.bin);
  EXPECT_EQ(doc.json, b.with_buffer(std::nullopt));
  EXPECT_EQ(doc.accessor_used_at_load, (std::vector<bool>{true, true}));
  EXPECT_EQ(doc.buffer_view_used_at_load, (std::vector<bool>{true, true}));
  EXPECT_EQ(doc.new_data_buffer, -1);
  EXPECT_EQ(*read_accessor_floats(doc, 0), test::kMoveTimes);
  EXPECT_EQ(*read_accessor_floats(doc, 1), test::kMoveValues);
}

TEST(ParseDocument, ReadsAGltfWithAnEmbeddedBuffer) {
  const GltfBuilder b = animated_node();
  ANIM_ASSERT_PARSES(doc, b.embedded(), no_files());
  EXPECT_EQ(doc.source_format, FileFormat::kEmbedded);
  ASSERT_EQ(doc.buffers.size(), 1u);
  EXPECT_EQ(doc.buffers[0], b.bin);
  EXPECT_EQ(*read_accessor_floats(doc, 1), test::kMoveValues);
}

TEST(ParseDocument, ReadsAnExternalBufferThroughTheReaderWithThePathPercentDecoded) {
  const GltfBuilder b = animated_node();
  std::vector<std::string> asked;
  const UriReader reader = [&](const std::string& path) -> Result<Bytes> {
    asked.push_back(path);
    if (path == "anim data.bin") return b.bin;
    return make_error(ErrorCode::kIo, "no " + path);
  };
  ANIM_ASSERT_PARSES(doc, b.gltf("anim%20data.bin"), reader);
  EXPECT_EQ(asked, (std::vector<std::string>{"anim data.bin"}));
  EXPECT_EQ(doc.buffers[0], b.bin);
  EXPECT_EQ(doc.json["buffers"][0]["uri"], "anim%20data.bin");  // the JSON is kept as written
}

TEST(ParseDocument, AcceptsABufferLongerThanItsByteLength) {
  GltfBuilder b = animated_node();
  Json json = b.with_buffer("data.bin");
  Bytes longer = b.bin;
  longer.insert(longer.end(), {1, 2, 3, 4});
  ANIM_ASSERT_PARSES(doc, text_bytes(json.dump()), memory_files({{"data.bin", longer}}));
  EXPECT_EQ(doc.buffers[0], longer);
}

TEST(ParseDocument, LoadsImagesFromFilesAndDataUrisButNotFromUrls) {
  GltfBuilder b;
  const int view = b.add_view({0x89, 'P', 'N', 'G', 1});
  b.json["images"] = Json::array({Json{{"uri", "textures/skin%20a.png"}},
                                  Json{{"uri", make_data_uri("image/png", std::vector<std::uint8_t>{0x89, 'P'})}},
                                  Json{{"uri", "https://example.com/far.png"}},
                                  Json{{"bufferView", view}, {"mimeType", "image/png"}}});
  std::vector<std::string> asked;
  const UriReader reader = [&](const std::string& path) -> Result<Bytes> {
    asked.push_back(path);
    return Bytes{0xFF, 0xD8, 0xFF};
  };
  ANIM_ASSERT_PARSES(doc, b.glb(), reader);
  EXPECT_EQ(asked, (std::vector<std::string>{"textures/skin a.png"}));
  ASSERT_EQ(doc.image_bytes.size(), 4u);
  EXPECT_EQ(doc.image_bytes[0], (Bytes{0xFF, 0xD8, 0xFF}));
  EXPECT_EQ(doc.image_bytes[1], (Bytes{0x89, 'P'}));
  EXPECT_TRUE(doc.image_bytes[2].empty());
  EXPECT_TRUE(doc.image_bytes[3].empty());
  EXPECT_EQ(doc.buffer_view_used_at_load, (std::vector<bool>{true}));
}

TEST(ParseDocument, RecordsWhatWasUnusedAtLoad) {
  GltfBuilder b = animated_node();
  b.add_floats({7, 8}, "SCALAR", 1);  // accessor 2 and its view 2: referenced by nothing but each other
  b.add_view({1, 2, 3, 4});           // view 3: referenced by nothing
  ANIM_ASSERT_PARSES(doc, b.glb(), no_files());
  EXPECT_EQ(doc.accessor_used_at_load, (std::vector<bool>{true, true, false}));
  EXPECT_EQ(doc.buffer_view_used_at_load, (std::vector<bool>{true, true, true, false}));
}

TEST(ParseDocument, IgnoresBytesAfterTheGlbLengthAndUnknownChunks) {
  const GltfBuilder b = animated_node();
  Bytes glb = glb_of_chunks({{kChunkJson, text_bytes(b.with_buffer(std::nullopt).dump()), std::nullopt},
                             {kChunkBin, b.bin, std::nullopt},
                             {0x12345678, {9, 9, 9, 9}, std::nullopt}});
  glb.insert(glb.end(), {0xDE, 0xAD});
  ANIM_ASSERT_PARSES(doc, glb, no_files());
  EXPECT_EQ(doc.buffers[0], b.bin);
}

TEST(ParseDocument, AcceptsAGlbWithoutBinChunk) {
  const Json json = {{"asset", {{"version", "2.0"}}}, {"nodes", Json::array({Json{{"name", "A"}}})}};
  ANIM_ASSERT_PARSES(doc, test::make_glb(json, {}), no_files());
  EXPECT_EQ(doc.json, json);
  EXPECT_TRUE(doc.buffers.empty());
}

TEST(ParseDocument, AcceptsAMinorVersionOf2) {
  ANIM_ASSERT_PARSES(doc, text_bytes(R"({"asset": {"version": "2.1"}})"), no_files());
  EXPECT_EQ(doc.json["asset"]["version"], "2.1");
}

// ---- container and JSON rejections ----

TEST(ParseDocument, RejectsEmptyInput) {
  EXPECT_TRUE(fails_with(parse_document(Bytes{}, no_files()), ErrorCode::kBadInput, "",
                         "empty input (expected .gltf JSON or .glb bytes)"));
}

TEST(ParseDocument, RejectsAGlbTooShortForItsHeader) {
  Bytes glb = glb_of_chunks({});
  ASSERT_EQ(glb.size(), 12u);
  EXPECT_TRUE(fails_with(parse_document(glb, no_files()), ErrorCode::kBadInput, "",
                         "truncated GLB: 12 bytes, too short for a header"));
}

TEST(ParseDocument, RejectsAGlbWhoseHeaderSaysMoreBytesThanGiven) {
  const Bytes whole = animated_node().glb();
  const Bytes cut(whole.begin(), whole.end() - 8);
  EXPECT_TRUE(fails_with(
      parse_document(cut, no_files()), ErrorCode::kBadInput, "",
      "truncated GLB: header says " + std::to_string(whole.size()) + " bytes, got " + std::to_string(cut.size())));
}

TEST(ParseDocument, RejectsAGlbWhoseJsonChunkIsCutOff) {
  const Bytes json = text_bytes(R"({"asset":{"version":"2.0"}})");  // 27 bytes, padded to 28
  const Bytes glb = glb_of_chunks({{kChunkJson, json, 1000}});
  EXPECT_TRUE(fails_with(parse_document(glb, no_files()), ErrorCode::kBadInput, "",
                         "truncated GLB: chunk 0 says 1000 bytes, 28 remain"));
}

TEST(ParseDocument, RejectsAGlbWhoseBinChunkIsCutOff) {
  const GltfBuilder b = animated_node();
  const Bytes glb = glb_of_chunks({{kChunkJson, text_bytes(b.with_buffer(std::nullopt).dump()), std::nullopt},
                                   {kChunkBin, b.bin, static_cast<std::uint32_t>(b.bin.size() + 4)}});
  EXPECT_TRUE(fails_with(parse_document(glb, no_files()), ErrorCode::kBadInput, "",
                         "truncated GLB: chunk 1 says " + std::to_string(b.bin.size() + 4) + " bytes, " +
                             std::to_string(b.bin.size()) + " remain"));
}

TEST(ParseDocument, RejectsAGlbWhoseChunkHeaderIsCutOff) {
  Bytes glb = glb_of_chunks({{kChunkJson, text_bytes(R"({"asset":{"version":"2.0"}})"), std::nullopt}});
  glb.insert(glb.end(), {8, 0, 0, 0});  // half a chunk header, counted in the total length
  glb[8] = static_cast<std::uint8_t>(glb.size());
  EXPECT_TRUE(fails_with(parse_document(glb, no_files()), ErrorCode::kBadInput, "",
                         "truncated GLB: chunk header 1 is cut off"));
}

TEST(ParseDocument, RejectsGlbVersion1) {
  const Bytes glb = glb_of_chunks({{kChunkJson, text_bytes(R"({"asset":{"version":"2.0"}})"), std::nullopt}}, 1);
  EXPECT_TRUE(
      fails_with(parse_document(glb, no_files()), ErrorCode::kUnsupported, "", "GLB version 1 (only 2 is glTF 2.0)"));
}

TEST(ParseDocument, RejectsAGlbWhoseFirstChunkIsNotJson) {
  const GltfBuilder b = animated_node();
  const Bytes glb = glb_of_chunks(
      {{kChunkBin, b.bin, std::nullopt}, {kChunkJson, text_bytes(b.with_buffer(std::nullopt).dump()), std::nullopt}});
  EXPECT_TRUE(
      fails_with(parse_document(glb, no_files()), ErrorCode::kBadInput, "", "GLB: the first chunk is not JSON"));
}

TEST(ParseDocument, RejectsInvalidJson) {
  auto result = parse_text(R"({"asset": {"version": "2.0"},)");
  EXPECT_TRUE(fails_with(result, ErrorCode::kBadInput, "", "invalid JSON: "));
  ASSERT_FALSE(result);
  // nlohmann's "[json.exception.parse_error.101]" prefix is noise to a user; the rest says where.
  EXPECT_EQ(result.error().message.find("[json.exception"), std::string::npos) << result.error().message;
  EXPECT_NE(result.error().message.find("parse error"), std::string::npos) << result.error().message;
}

TEST(ParseDocument, RejectsInvalidJsonInAGlb) {
  const Bytes glb = glb_of_chunks({{kChunkJson, text_bytes("{nope"), std::nullopt}});
  EXPECT_TRUE(fails_with(parse_document(glb, no_files()), ErrorCode::kBadInput, "", "invalid JSON: "));
}

TEST(ParseDocument, RejectsJsonThatIsNotAnObject) {
  EXPECT_TRUE(fails_with(parse_text("[1, 2]"), ErrorCode::kBadInput, "", "the glTF JSON is not an object"));
  EXPECT_TRUE(fails_with(parse_text(R"("glTF")"), ErrorCode::kBadInput, "", "the glTF JSON is not an object"));
}

TEST(ParseDocument, RejectsAMissingAsset) {
  EXPECT_TRUE(
      fails_with(parse_text(R"({"nodes": []})"), ErrorCode::kBadInput, "/asset", "missing required object 'asset'"));
  EXPECT_TRUE(
      fails_with(parse_text(R"({"asset": "2.0"})"), ErrorCode::kBadInput, "/asset", "missing required object 'asset'"));
}

TEST(ParseDocument, RejectsAMissingAssetVersion) {
  EXPECT_TRUE(fails_with(parse_text(R"({"asset": {"generator": "x"}})"), ErrorCode::kBadInput, "/asset/version",
                         "missing asset.version"));
  EXPECT_TRUE(fails_with(parse_text(R"({"asset": {"version": 2}})"), ErrorCode::kBadInput, "/asset/version",
                         "missing asset.version"));
}

TEST(ParseDocument, RejectsGltf1AsUnsupported) {
  EXPECT_TRUE(fails_with(parse_text(R"({"asset": {"version": "1.0"}})"), ErrorCode::kUnsupported, "/asset/version",
                         "glTF version 1.0 (need 2.x)"));
}

TEST(ParseDocument, RejectsMeshoptCompressionAsUnsupported) {
  Json json = animated_node().with_buffer(make_data_uri("application/octet-stream", animated_node().bin));
  json["extensionsUsed"] = Json::array({"KHR_materials_unlit", "EXT_meshopt_compression"});
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kUnsupported, "/extensionsUsed",
                         "EXT_meshopt_compression is not supported (decompress the file first)"));
  json["extensionsUsed"] = Json::array({"KHR_meshopt_compression"});
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kUnsupported, "/extensionsUsed",
                         "KHR_meshopt_compression is not supported"));
}

TEST(ParseDocument, RejectsACollectionThatIsNotAnArray) {
  Json json = {{"asset", {{"version", "2.0"}}}, {"accessors", Json::object()}};
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors", "'accessors' must be an array"));
}

TEST(ParseDocument, ReportsAPropertyOfTheWrongJsonTypeWithItsPointer) {
  Json json = animated_node().with_buffer(make_data_uri("application/octet-stream", animated_node().bin));
  json["accessors"][1]["normalized"] = "yes";
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/1/normalized",
                         "'normalized' must be true or false, not a string"));
}

// ---- buffers ----

TEST(ParseDocument, RejectsABufferWithoutByteLength) {
  Json json = animated_node().with_buffer(make_data_uri("application/octet-stream", animated_node().bin));
  json["buffers"][0].erase("byteLength");
  EXPECT_TRUE(
      fails_with(parse_json(json), ErrorCode::kBadInput, "/buffers/0", "missing required property 'byteLength'"));
}

TEST(ParseDocument, RejectsANegativeByteLength) {
  Json json = animated_node().with_buffer(make_data_uri("application/octet-stream", animated_node().bin));
  json["buffers"][0]["byteLength"] = -4;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/buffers/0/byteLength",
                         "'byteLength' must be a non-negative integer"));
}

TEST(ParseDocument, RejectsABufferShorterThanItsByteLength) {
  const GltfBuilder b = animated_node();
  Json json = b.with_buffer(make_data_uri("application/octet-stream", b.bin));
  json["buffers"][0]["byteLength"] = b.bin.size() + 1;
  EXPECT_TRUE(fails_with(
      parse_json(json), ErrorCode::kBadInput, "/buffers/0",
      "buffer holds " + std::to_string(b.bin.size()) + " bytes but byteLength is " + std::to_string(b.bin.size() + 1)));
}

TEST(ParseDocument, RejectsAGlbBinChunkShorterThanTheBuffer) {
  const GltfBuilder b = animated_node();
  Json json = b.with_buffer(std::nullopt);
  json["buffers"][0]["byteLength"] = b.bin.size() + 8;
  EXPECT_TRUE(fails_with(
      parse_document(test::make_glb(json, b.bin), no_files()), ErrorCode::kBadInput, "/buffers/0",
      "buffer holds " + std::to_string(b.bin.size()) + " bytes but byteLength is " + std::to_string(b.bin.size() + 8)));
}

TEST(ParseDocument, RejectsAMissingBinFileWithTheReadersError) {
  const GltfBuilder b = animated_node();
  EXPECT_TRUE(fails_with(parse_document(b.gltf("missing.bin"), no_files()), ErrorCode::kIo, "/buffers/0/uri",
                         "cannot open 'missing.bin': no such file"));
}

TEST(ParseDocument, RejectsAMalformedDataUri) {
  const GltfBuilder b = animated_node();
  Json json = b.with_buffer("data:application/octet-stream;base64,AAAA!AAA");
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/buffers/0/uri", "malformed base64 data URI"));
  json["buffers"][0]["uri"] = "data:application/octet-stream,AAAA";  // not base64
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/buffers/0/uri", "malformed base64 data URI"));
}

TEST(ParseDocument, RefusesABufferOnTheNetworkAsUnsupported) {
  const GltfBuilder b = animated_node();
  EXPECT_TRUE(fails_with(parse_document(b.gltf("https://example.com/a.bin"), no_files()), ErrorCode::kUnsupported,
                         "/buffers/0/uri", "('https:'); only local files are read"));
  EXPECT_TRUE(fails_with(parse_document(b.gltf("urn:x-buffer:7"), no_files()), ErrorCode::kUnsupported,
                         "/buffers/0/uri", "('urn:')"));
}

TEST(ParseDocument, RejectsAFileSchemeBufferUri) {
  const GltfBuilder b = animated_node();
  EXPECT_TRUE(fails_with(parse_document(b.gltf("file:///etc/passwd"), no_files()), ErrorCode::kBadInput,
                         "/buffers/0/uri", "has a scheme ('file:'); only relative file references are read"));
  EXPECT_TRUE(fails_with(parse_document(b.gltf("FILE:a.bin"), no_files()), ErrorCode::kBadInput, "/buffers/0/uri",
                         "('FILE:')"));
}

TEST(ParseDocument, RejectsABufferWithoutUriOutsideAGlb) {
  const GltfBuilder b = animated_node();
  EXPECT_TRUE(fails_with(parse_json(b.with_buffer(std::nullopt)), ErrorCode::kBadInput, "/buffers/0",
                         "buffer has no uri and there is no GLB BIN chunk for it"));
  // A GLB whose BIN chunk is missing.
  EXPECT_TRUE(fails_with(parse_document(test::make_glb(b.with_buffer(std::nullopt), {}), no_files()),
                         ErrorCode::kBadInput, "/buffers/0", "buffer has no uri and there is no GLB BIN chunk"));
}

// ---- bufferViews ----

Json one_view(std::size_t offset, std::size_t length, std::size_t buffer_bytes = 16) {
  Json json = {{"asset", {{"version", "2.0"}}}};
  json["buffers"] = Json::array(
      {Json{{"uri", make_data_uri("application/octet-stream", Bytes(buffer_bytes, 1))}, {"byteLength", buffer_bytes}}});
  json["bufferViews"] = Json::array({Json{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}}});
  return json;
}

TEST(ParseDocument, AcceptsABufferViewThatEndsAtTheEndOfItsBuffer) {
  auto result = parse_json(one_view(8, 8));
  EXPECT_TRUE(result) << result.error().message;
}

TEST(ParseDocument, RejectsABufferViewOutsideItsBuffer) {
  EXPECT_TRUE(fails_with(parse_json(one_view(8, 12)), ErrorCode::kBadInput, "/bufferViews/0",
                         "bufferView [8, 20) lies outside its buffer of 16 bytes"));
}

TEST(ParseDocument, RejectsABufferViewOfAMissingBuffer) {
  Json json = one_view(0, 4);
  json["bufferViews"][0]["buffer"] = 1;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/bufferViews/0/buffer",
                         "'buffer' 1 is out of range (1 buffers)"));
  json["bufferViews"][0].erase("buffer");
  EXPECT_TRUE(
      fails_with(parse_json(json), ErrorCode::kBadInput, "/bufferViews/0", "missing required property 'buffer'"));
}

TEST(ParseDocument, RejectsABadByteStride) {
  for (const int stride : {0, 2, 6, 256, 254}) {
    Json json = one_view(0, 16);
    json["bufferViews"][0]["byteStride"] = stride;
    EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/bufferViews/0/byteStride",
                           "byteStride must be a multiple of 4 in [4, 252]"))
        << "byteStride " << stride;
  }
  Json json = one_view(0, 16);
  json["bufferViews"][0]["byteStride"] = -4;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/bufferViews/0/byteStride",
                         "'byteStride' must be a non-negative integer"));
  for (const int stride : {4, 252}) {
    json["bufferViews"][0]["byteStride"] = stride;
    EXPECT_TRUE(parse_json(json)) << "byteStride " << stride;
  }
}

// ---- accessors ----

// An embedded document with one bufferView of `view_bytes` and one FLOAT accessor on it.
Json one_accessor(const char* type, std::size_t count, std::size_t view_bytes, std::size_t byte_offset = 0) {
  GltfBuilder b;
  b.add_view(Bytes(view_bytes, 0));
  b.add_accessor(0, 5126, type, count, byte_offset);
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

TEST(ParseDocument, AcceptsAnAccessorThatFillsItsBufferView) {
  auto result = parse_json(one_accessor("VEC3", 3, 40, 4));
  EXPECT_TRUE(result) << result.error().message;
}

TEST(ParseDocument, RejectsAnAccessorOutsideItsBufferView) {
  EXPECT_TRUE(fails_with(parse_json(one_accessor("VEC3", 3, 36, 4)), ErrorCode::kBadInput, "/accessors/0",
                         "3 elements of 12 bytes (stride 12) from byteOffset 4 do not fit: bufferView 0 has 36 bytes"));
}

TEST(ParseDocument, RejectsAnAccessorOutsideItsBufferViewThroughItsStride) {
  Json json = one_accessor("VEC3", 2, 24);
  json["bufferViews"][0]["byteStride"] = 16;  // elements at 0 and 16: bytes up to 28
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0",
                         "2 elements of 12 bytes (stride 16) from byteOffset 0 do not fit: bufferView 0 has 24 bytes"));
}

// (count - 1) * stride + element size wraps to 0 in 64 bits; the range check must still see that
// 2^62 floats do not fit in 4 bytes.
TEST(ParseDocument, RejectsAnAccessorCountWhoseByteSizeOverflows) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["count"] = std::size_t{1} << 62;
  auto result = parse_json(json);
  EXPECT_TRUE(fails_with(result, ErrorCode::kBadInput, "/accessors/0", "bufferView 0 has 4"));
}

TEST(ParseDocument, RejectsAnImplicitAccessorOverTheDecodedBudget) {
  // Without a bufferView the accessor reads as zeros: a huge count must not make readers allocate it.
  Json json = one_accessor("VEC4", 1, 16);
  json["accessors"][0].erase("bufferView");
  json["accessors"][0]["count"] = std::size_t{1} << 40;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kUnsupported, "/accessors/0/count",
                         "would decode to 17592186044416 bytes, more than the limit of 1073741824 (kMaxDecodedBytes)"));
}

TEST(ParseDocument, RejectsAnAccessorOfUnknownType) {
  Json json = one_accessor("VEC3", 1, 12);
  json["accessors"][0]["type"] = "VEC5";
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/type", "unknown type 'VEC5'"));
}

TEST(ParseDocument, RejectsAnAccessorOfUnknownComponentType) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["componentType"] = 5124;
  EXPECT_TRUE(
      fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/componentType", "unknown componentType"));
}

TEST(ParseDocument, RejectsAnAccessorWithoutTypeOrComponentType) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0].erase("componentType");
  EXPECT_TRUE(
      fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0", "missing required property 'componentType'"));
  json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["type"] = 1;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0", "missing required property 'type'"));
}

TEST(ParseDocument, RejectsAnAccessorWithCountZero) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["count"] = 0;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/count", "'count' must be at least 1"));
  json["accessors"][0].erase("count");
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0", "missing required property 'count'"));
}

TEST(ParseDocument, RejectsABufferViewIndexOutOfRange) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["bufferView"] = 3;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/bufferView",
                         "'bufferView' 3 is out of range (1 bufferViews)"));
  json["accessors"][0]["bufferView"] = -1;
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/bufferView",
                         "'bufferView' must be a non-negative integer"));
}

TEST(ParseDocument, RejectsSparseWithoutIndices) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["sparse"] = {{"count", 1}, {"values", {{"bufferView", 0}}}};
  EXPECT_TRUE(
      fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/sparse/indices", "missing sparse.indices"));
}

TEST(ParseDocument, RejectsSparseValuesInAMissingBufferView) {
  Json json = one_accessor("SCALAR", 1, 4);
  json["accessors"][0]["sparse"] = {
      {"count", 1}, {"indices", {{"bufferView", 0}, {"componentType", 5121}}}, {"values", {{"bufferView", 2}}}};
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/sparse/values/bufferView",
                         "'bufferView' 2 is out of range (1 bufferViews)"));
  json["accessors"][0]["sparse"]["values"]["bufferView"] = 0;
  json["accessors"][0]["sparse"].erase("count");
  EXPECT_TRUE(
      fails_with(parse_json(json), ErrorCode::kBadInput, "/accessors/0/sparse", "missing required property 'count'"));
}

// ---- images and Draco ----

TEST(ParseDocument, RejectsAnImageWhoseFileIsMissing) {
  Json json = {{"asset", {{"version", "2.0"}}}, {"images", Json::array({Json{{"uri", "skin.png"}}})}};
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kIo, "/images/0/uri", "cannot open 'skin.png': no such file"));
}

TEST(ParseDocument, RejectsAnImageWithAMalformedDataUri) {
  Json json = {{"asset", {{"version", "2.0"}}}, {"images", Json::array({Json{{"uri", "data:image/png;base64,*"}}})}};
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/images/0/uri", "malformed base64 data URI"));
}

TEST(ParseDocument, RejectsAnImageInAMissingBufferView) {
  Json json = {{"asset", {{"version", "2.0"}}},
               {"images", Json::array({Json{{"bufferView", 0}, {"mimeType", "image/png"}}})}};
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput, "/images/0/bufferView",
                         "'bufferView' 0 is out of range (0 bufferViews)"));
}

TEST(ParseDocument, RejectsADracoPrimitiveInAMissingBufferView) {
  Json json = one_view(0, 4);
  json["meshes"] = Json::array({Json{
      {"primitives",
       Json::array({Json{
           {"attributes", Json::object()},
           {"extensions", {{"KHR_draco_mesh_compression", {{"bufferView", 1}, {"attributes", Json::object()}}}}}}})}}});
  EXPECT_TRUE(fails_with(parse_json(json), ErrorCode::kBadInput,
                         "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/bufferView",
                         "'bufferView' 1 is out of range (1 bufferViews)"));
}

// ---- appended data ----

TEST(AddBuffer, AppendsWithoutPaddingAndViewsTheRange) {
  Document doc;
  doc.json = Json{{"buffers", Json::array({Json{{"byteLength", 4}}})}};
  doc.buffers.push_back(Bytes(4, 0));
  const int buffer = add_buffer(doc, 16);
  EXPECT_EQ(buffer, 1);
  EXPECT_GE(doc.buffers[1].capacity(), 16u);
  const BufferRange a = append_to_buffer(doc, buffer, Bytes{1, 2, 3});
  const BufferRange b = append_to_buffer(doc, buffer, Bytes{4, 5});
  EXPECT_EQ(a.offset, 0u);
  EXPECT_EQ(b.offset, 3u) << "no padding: the caller appends aligned data";
  EXPECT_EQ(doc.json["buffers"][1]["byteLength"], 5);
  const int view = add_buffer_view(doc, b);
  EXPECT_EQ(doc.json["bufferViews"][view].dump(), R"({"buffer":1,"byteOffset":3,"byteLength":2})");
  EXPECT_EQ(Bytes(buffer_view_bytes(doc, view).begin(), buffer_view_bytes(doc, view).end()), (Bytes{4, 5}));
}

TEST(AddBufferView, PadsTheNewDataBufferAndWritesATarget) {
  Document doc;
  const int first = add_buffer_view(doc, Bytes{1, 2, 3});
  const int second = add_buffer_view(doc, Bytes{9, 9}, kElementArrayBuffer);
  EXPECT_EQ(doc.json["bufferViews"][first].dump(), R"({"buffer":0,"byteOffset":0,"byteLength":3})");
  EXPECT_EQ(doc.json["bufferViews"][second].dump(), R"({"buffer":0,"byteOffset":4,"byteLength":2,"target":34963})");
  EXPECT_EQ(doc.json["buffers"][0]["byteLength"], 6);
}

}  // namespace
}  // namespace anim
