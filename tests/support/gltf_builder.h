// The one builder of test files: glTF documents and GLB containers built in code (GltfBuilder, which
// support/fixtures.h builds the command-line fixture with too), in-memory URI readers, error checks. Invariant:
// GltfBuilder keeps every bufferView of its one buffer 4-byte aligned and omits byteOffset 0, the layout write_document
// produces, so a parsed-then-written builder document keeps its JSON unchanged.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/uri.h"

namespace anim::test {

inline constexpr std::uint32_t kMagicGltf = 0x46546C67;  // "glTF"
inline constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

inline void put_u32(Bytes& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

inline std::uint32_t get_u32(const Bytes& bytes, std::size_t offset) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

template <typename T>
Bytes to_bytes(const std::vector<T>& values) {
  Bytes out(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

inline Bytes text_bytes(const std::string& text) { return Bytes(text.begin(), text.end()); }
inline std::string bytes_text(const Bytes& bytes) { return std::string(bytes.begin(), bytes.end()); }

inline std::vector<float> floats_of(const Bytes& bytes, std::size_t offset, std::size_t count) {
  std::vector<float> out(count);
  std::memcpy(out.data(), bytes.data() + offset, count * sizeof(float));
  return out;
}

// One GLB chunk; declared_length overrides the length written in its header (to build broken files).
struct GlbChunk {
  std::uint32_t type = kChunkJson;
  Bytes data;
  std::optional<std::uint32_t> declared_length;
};

// A GLB container of exactly these chunks (each padded to 4 bytes: JSON with spaces, others with zeros).
inline Bytes glb_of_chunks(const std::vector<GlbChunk>& chunks, std::uint32_t version = 2,
                           std::optional<std::uint32_t> declared_total = std::nullopt) {
  Bytes body;
  for (const GlbChunk& chunk : chunks) {
    Bytes data = chunk.data;
    while (data.size() % 4 != 0) data.push_back(chunk.type == kChunkJson ? ' ' : 0);
    put_u32(body, chunk.declared_length.value_or(static_cast<std::uint32_t>(data.size())));
    put_u32(body, chunk.type);
    body.insert(body.end(), data.begin(), data.end());
  }
  Bytes out;
  put_u32(out, kMagicGltf);
  put_u32(out, version);
  put_u32(out, declared_total.value_or(static_cast<std::uint32_t>(12 + body.size())));
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

// A well-formed GLB: the JSON chunk, then a BIN chunk when `bin` is not empty.
inline Bytes make_glb(const Json& json, const Bytes& bin) {
  std::vector<GlbChunk> chunks{{kChunkJson, text_bytes(json.dump()), std::nullopt}};
  if (!bin.empty()) chunks.push_back({kChunkBin, bin, std::nullopt});
  return glb_of_chunks(chunks);
}

// A glTF document under construction: JSON plus the bytes of buffer 0.
struct GltfBuilder {
  Json json = Json{{"asset", {{"version", "2.0"}}}};
  Bytes bin;

  GltfBuilder() = default;
  explicit GltfBuilder(Json start) : json(std::move(start)) {}

  // A bufferView over `data`, appended to buffer 0 at the next 4-byte boundary.
  int add_view(const Bytes& data, std::optional<int> byte_stride = std::nullopt) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    Json view = Json{{"buffer", 0}};
    if (!bin.empty()) view["byteOffset"] = bin.size();
    view["byteLength"] = data.size();
    if (byte_stride) view["byteStride"] = *byte_stride;
    bin.insert(bin.end(), data.begin(), data.end());
    return push("bufferViews", std::move(view));
  }

  // An accessor over a bufferView (no bufferView when `view` is negative).
  int add_accessor(int view, int component_type, const char* type, std::size_t count, std::size_t byte_offset = 0,
                   bool normalized = false) {
    Json acc = Json::object();
    if (view >= 0) acc["bufferView"] = view;
    if (byte_offset != 0) acc["byteOffset"] = byte_offset;
    acc["componentType"] = component_type;
    if (normalized) acc["normalized"] = true;
    acc["count"] = count;
    acc["type"] = type;
    return push("accessors", std::move(acc));
  }

  // A tightly packed FLOAT accessor in a bufferView of its own; min/max as glTF requires for inputs.
  int add_floats(const std::vector<float>& values, const char* type, int components, bool with_min_max = false) {
    const int view = add_view(to_bytes(values));
    const int index = add_accessor(view, 5126, type, values.size() / components);
    if (with_min_max) {
      std::vector<float> lo(values.begin(), values.begin() + components), hi = lo;
      for (std::size_t i = 0; i < values.size(); ++i) {
        lo[i % components] = std::min(lo[i % components], values[i]);
        hi[i % components] = std::max(hi[i % components], values[i]);
      }
      json["accessors"][index]["max"] = hi;
      json["accessors"][index]["min"] = lo;
    }
    return index;
  }

  int push(const char* collection, Json item) {
    Json& items = json[collection];
    if (!items.is_array()) items = Json::array();
    items.push_back(std::move(item));
    return static_cast<int>(items.size() - 1);
  }

  // The JSON with buffer 0 declared (as a GLB BIN chunk, a data URI or a file uri).
  Json with_buffer(std::optional<std::string> uri) const {
    Json out = json;
    if (bin.empty()) return out;
    Json buffer = Json::object();
    if (uri) buffer["uri"] = *uri;
    buffer["byteLength"] = bin.size();
    out["buffers"] = Json::array({buffer});
    return out;
  }
  Bytes glb() const { return make_glb(with_buffer(std::nullopt), bin); }
  Bytes embedded() const { return text_bytes(with_buffer(make_data_uri("application/octet-stream", bin)).dump()); }
  Bytes gltf(const std::string& bin_uri) const { return text_bytes(with_buffer(bin_uri).dump()); }
};

// A minimal valid glTF: one node "Cube" (node 0, in scene 0) whose translation animation "Move"
// has 3 LINEAR keys at 0, 1, 2 s. Accessor 0 holds the times, accessor 1 the VEC3 values.
inline const std::vector<float> kMoveTimes = {0.0f, 1.0f, 2.0f};
inline const std::vector<float> kMoveValues = {0, 0, 0, 1, 2, 3, 2, 4, 6};
inline GltfBuilder animated_node() {
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0}}}});
  b.json["nodes"] = Json::array({Json{{"name", "Cube"}}});
  const int input = b.add_floats(kMoveTimes, "SCALAR", 1, true);
  const int output = b.add_floats(kMoveValues, "VEC3", 3);
  b.json["animations"] = Json::array(
      {Json{{"name", "Move"},
            {"channels", Json::array({Json{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}})},
            {"samplers", Json::array({Json{{"input", input}, {"output", output}}})}}});
  return b;
}

// A UriReader over in-memory files; a missing file is kIo, as a reader of real files reports it.
inline UriReader memory_files(std::map<std::string, Bytes> files) {
  return [files = std::move(files)](const std::string& path) -> Result<Bytes> {
    auto it = files.find(path);
    if (it == files.end()) return make_error(ErrorCode::kIo, "cannot open '" + path + "': no such file");
    return it->second;
  };
}
inline UriReader no_files() { return memory_files({}); }

inline Bytes read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A UriReader of the files beside `main_file`.
inline UriReader files_beside(const std::filesystem::path& main_file) {
  const std::filesystem::path folder = main_file.parent_path();
  return [folder](const std::string& relative) -> Result<Bytes> {
    const auto path = folder / relative;
    if (!std::filesystem::is_regular_file(path)) return make_error(ErrorCode::kIo, "cannot open '" + relative + "'");
    return read_file_bytes(path);
  };
}

// Checks a failed result: its code, its JSON pointer, and that the message holds `message_part`.
template <typename T>
::testing::AssertionResult fails_with(const Result<T>& result, ErrorCode code, const std::string& pointer,
                                      const std::string& message_part) {
  if (result) return ::testing::AssertionFailure() << "succeeded, expected an error at '" << pointer << "'";
  const Error& e = result.error();
  if (e.code != code || e.pointer != pointer || e.message.find(message_part) == std::string::npos)
    return ::testing::AssertionFailure() << "got code " << static_cast<int>(e.code) << " at '" << e.pointer
                                         << "': " << e.message << "\nexpected code " << static_cast<int>(code)
                                         << " at '" << pointer << "' with a message holding '" << message_part << "'";
  return ::testing::AssertionSuccess();
}

}  // namespace anim::test

// Parses `bytes` into a Document named `var`, failing the test (with the error) when parsing fails.
#define ANIM_ASSERT_PARSES(var, bytes, reader)                                                       \
  auto var##_parsed = ::anim::parse_document((bytes), (reader));                                     \
  ASSERT_TRUE(var##_parsed) << var##_parsed.error().pointer << ": " << var##_parsed.error().message; \
  ::anim::Document& var = *var##_parsed
