// Parsing .gltf/.glb bytes into a Document: split the container, parse the JSON, validate it
// (validate_structure.cpp), then load the buffers and images it names.
#include "libanim/gltf/document.h"

#include <cstring>

#include "libanim/core/limits.h"
#include "libanim/gltf/json_text.h"
#include "libanim/gltf/references.h"
#include "libanim/gltf/uri.h"
#include "libanim/gltf/validate.h"

namespace anim {
namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

std::uint32_t read_u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

Error bad(std::string message, std::string pointer = {}) {
  return make_error(ErrorCode::kBadInput, std::move(message), std::move(pointer));
}

// nlohmann's messages start with "[json.exception.parse_error.101] "; the id is noise to a user.
std::string strip_json_exception_id(const std::string& what) {
  const auto close = what.find("] ");
  return what.front() == '[' && close != std::string::npos ? what.substr(close + 2) : what;
}

struct GlbChunks {
  std::span<const std::uint8_t> json;
  std::span<const std::uint8_t> bin;
  bool has_bin = false;
};

Result<GlbChunks> split_glb(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 20)
    return bad("truncated GLB: " + std::to_string(bytes.size()) + " bytes, too short for a header");
  const std::uint32_t version = read_u32(bytes.data() + 4);
  const std::uint32_t length = read_u32(bytes.data() + 8);
  if (version != 2)
    return make_error(ErrorCode::kUnsupported, "GLB version " + std::to_string(version) + " (only 2 is glTF 2.0)");
  if (length > bytes.size())
    return bad("truncated GLB: header says " + std::to_string(length) + " bytes, got " + std::to_string(bytes.size()));
  bytes = bytes.first(length);
  GlbChunks chunks;
  std::size_t offset = 12;
  int index = 0;
  while (offset < bytes.size()) {
    if (bytes.size() - offset < 8) return bad("truncated GLB: chunk header " + std::to_string(index) + " is cut off");
    const std::uint32_t chunk_length = read_u32(bytes.data() + offset);
    const std::uint32_t chunk_type = read_u32(bytes.data() + offset + 4);
    if (bytes.size() - offset - 8 < chunk_length)
      return bad("truncated GLB: chunk " + std::to_string(index) + " says " + std::to_string(chunk_length) +
                 " bytes, " + std::to_string(bytes.size() - offset - 8) + " remain");
    const auto data = bytes.subspan(offset + 8, chunk_length);
    if (index == 0 && chunk_type != kGlbChunkJson) return bad("GLB: the first chunk is not JSON");
    if (index == 0) chunks.json = data;
    if (index == 1 && chunk_type == kGlbChunkBin) {
      chunks.bin = data;
      chunks.has_bin = true;
    }
    offset += 8 + ((chunk_length + 3) & ~3u);
    ++index;
  }
  if (index == 0) return bad("GLB has no JSON chunk");
  return chunks;
}

Result<Json> parse_gltf_json(std::span<const std::uint8_t> text) {
  auto json = parse_json_text(text);
  if (json && !json->is_object()) return bad("the glTF JSON is not an object");
  return json;
}

Result<void> check_asset(const Json& json) {
  auto asset = json.find("asset");
  if (asset == json.end() || !asset->is_object()) return bad("missing required object 'asset'", "/asset");
  auto version = asset->find("version");
  if (version == asset->end() || !version->is_string()) return bad("missing asset.version", "/asset/version");
  const auto& v = version->get_ref<const std::string&>();
  if (v.empty() || v[0] != '2')
    return make_error(ErrorCode::kUnsupported, "glTF version " + v + " (need 2.x)", "/asset/version");
  return {};
}

// What the reader may still decode into memory beyond the input's own bytes (kMaxDecodedBytes in all).
struct DecodeBudget {
  std::size_t left = kMaxDecodedBytes;

  // kUnsupported rather than kBadInput: a file over the budget can be valid glTF; the bound is ours.
  Result<void> spend(std::size_t bytes, const std::string& where) {
    if (bytes > left)
      return make_error(ErrorCode::kUnsupported,
                        "the file decodes to more than " + std::to_string(kMaxDecodedBytes) +
                            " bytes beyond its own (kMaxDecodedBytes): " + std::to_string(bytes) + " more here, " +
                            std::to_string(left) + " left",
                        where);
    left -= bytes;
    return {};
  }
};

// Reads every buffer's bytes (validate_gltf_json has checked the JSON): the GLB BIN chunk, a data
// URI, or a file through read_uri; files count against the decode budget.
Result<void> load_buffers(Document& doc, const GlbChunks& glb, bool is_glb, const UriReader& read_uri, Bytes* owned,
                          DecodeBudget& budget) {
  const std::size_t n = count_of(doc.json, "buffers");
  doc.buffers.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("buffers", i);
    const Json& buffer = doc.json["buffers"][i];
    const std::size_t length = buffer["byteLength"].get<std::size_t>();
    auto uri = buffer.find("uri");
    if (uri == buffer.end()) {
      if (!is_glb || i != 0 || !glb.has_bin)
        return bad("buffer has no uri and there is no GLB BIN chunk for it", where);
      if (owned) {
        // The BIN chunk moves to the front of the input's own storage: no second copy of the data.
        const auto offset = static_cast<std::size_t>(glb.bin.data() - owned->data());
        const std::size_t size = glb.bin.size();
        std::memmove(owned->data(), owned->data() + offset, size);
        owned->resize(size);
        doc.buffers[i] = std::move(*owned);
      } else {
        doc.buffers[i].assign(glb.bin.begin(), glb.bin.end());
      }
    } else if (is_data_uri(uri->get_ref<const std::string&>())) {
      auto data = decode_data_uri(uri->get_ref<const std::string&>());
      if (!data) return bad("malformed base64 data URI", where + "/uri");
      doc.buffers[i] = std::move(*data);
    } else {
      const auto& u = uri->get_ref<const std::string&>();
      // Valid glTF, but anim-tools never fetch from the network: unsupported, not bad input.
      if (is_remote_uri(u))
        return make_error(ErrorCode::kUnsupported,
                          "buffer uri names a resource that is not a file beside the asset ('" +
                              u.substr(0, std::min<std::size_t>(u.find(':'), 32)) + ":'); only local files are read",
                          where + "/uri");
      auto path = uri_file_path(u);
      if (!path) return make_error(path.error().code, path.error().message, where + "/uri");
      auto data = read_uri(*path);
      if (!data) return make_error(data.error().code, data.error().message, where + "/uri");
      ANIM_TRY(budget.spend(data->size(), where + "/uri"));
      doc.buffers[i] = std::move(*data);
    }
    if (doc.buffers[i].size() < length)
      return bad("buffer holds " + std::to_string(doc.buffers[i].size()) + " bytes but byteLength is " +
                     std::to_string(length),
                 where);
  }
  return {};
}

// Reads every image that has a uri (validate_gltf_json has checked the JSON); files count against
// the decode budget.
Result<void> load_images(Document& doc, const UriReader& read_uri, DecodeBudget& budget) {
  const std::size_t n = count_of(doc.json, "images");
  doc.image_bytes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("images", i);
    const Json& image = doc.json["images"][i];
    auto uri = image.find("uri");
    if (uri == image.end()) continue;
    const auto& u = uri->get_ref<const std::string&>();
    if (is_data_uri(u)) {
      auto data = decode_data_uri(u);
      if (!data) return bad("malformed base64 data URI", where + "/uri");
      doc.image_bytes[i] = std::move(*data);
      continue;
    }
    if (is_remote_uri(u)) continue;  // an http(s) (or other non-file) URL stays as it is, unread
    auto path = uri_file_path(u);
    if (!path) return make_error(path.error().code, path.error().message, where + "/uri");
    auto data = read_uri(*path);
    if (!data) return make_error(data.error().code, data.error().message, where + "/uri");
    ANIM_TRY(budget.spend(data->size(), where + "/uri"));
    doc.image_bytes[i] = std::move(*data);
  }
  return {};
}

// A .gltf whose buffers and images all come as data URIs (at least one), none from a file.
bool is_embedded(const Json& json) {
  bool any_data = false;
  for (const char* collection : {"buffers", "images"}) {
    const auto items = json.find(collection);
    if (items == json.end() || !items->is_array()) continue;
    for (const Json& item : *items) {
      const auto uri = item.find("uri");
      if (uri == item.end() || !uri->is_string()) continue;
      if (!is_data_uri(uri->get_ref<const std::string&>())) return false;
      any_data = true;
    }
  }
  return any_data;
}

std::vector<bool> used_flags(Json& json, std::size_t count, void (*walk)(Json&, const std::function<void(Json&)>&)) {
  std::vector<bool> used(count, false);
  walk(json, [&](Json& ref) {
    const auto i = ref.get<long long>();
    if (i >= 0 && static_cast<std::size_t>(i) < count) used[i] = true;
  });
  return used;
}

}  // namespace

Result<Json> parse_json_text(std::span<const std::uint8_t> text) {
  // The fast reader gives nlohmann's DOM for the texts it takes (json_text.h); every other text,
  // every error among them, goes to nlohmann for its DOM or its message.
  if (auto fast = read_json_fast(text)) return std::move(*fast);
  // nlohmann's parser, serialiser and copies recurse once per level: refuse deep nesting first.
  ANIM_TRY(check_json_depth(text));
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {
    return bad("invalid JSON: " + strip_json_exception_id(e.what()));
  }
}

std::string pointer_to(const char* collection, std::size_t index) {
  return std::string("/") + collection + "/" + std::to_string(index);
}

std::size_t count_of(const Json& json, const char* collection) {
  auto it = json.find(collection);
  return it != json.end() && it->is_array() ? it->size() : 0;
}

namespace {

Result<Document> parse(std::span<const std::uint8_t> bytes, const UriReader& read_uri, Bytes* owned) {
  if (bytes.empty()) return bad("empty input (expected .gltf JSON or .glb bytes)");
  Document doc;
  GlbChunks glb;
  const bool is_glb = bytes.size() >= 4 && read_u32(bytes.data()) == kGlbMagic;
  if (is_glb) {
    auto chunks = split_glb(bytes);
    if (!chunks) return chunks.error();
    glb = *chunks;
    doc.source_format = FileFormat::kGlb;
  }
  auto json = parse_gltf_json(is_glb ? glb.json : bytes);
  if (!json) return json.error();
  doc.json = std::move(*json);
  if (!is_glb) doc.source_format = FileFormat::kGltf;
  try {
    ANIM_TRY(check_asset(doc.json));
    if (auto ext = unsupported_extension(doc.json); !ext.empty())
      return make_error(ErrorCode::kUnsupported, std::string(ext) + " is not supported (decompress the file first)",
                        "/extensionsUsed");
    // Everything that needs only the JSON, before any byte is read or allocated for the file's data.
    ANIM_TRY(validate_gltf_json(doc.json));
    DecodeBudget budget;
    auto implicit = implicit_accessor_bytes(doc.json, budget.left);
    if (!implicit) return implicit.error();
    budget.left -= *implicit;
    ANIM_TRY(load_buffers(doc, glb, is_glb, read_uri, owned, budget));
    ANIM_TRY(load_images(doc, read_uri, budget));
    ANIM_TRY(validate_buffer_data(doc));
    doc.accessor_used_at_load = used_flags(doc.json, count_of(doc.json, "accessors"), for_each_accessor_ref);
    doc.buffer_view_used_at_load = used_flags(doc.json, count_of(doc.json, "bufferViews"), for_each_buffer_view_ref);
    if (!is_glb && is_embedded(doc.json)) doc.source_format = FileFormat::kEmbedded;
  } catch (const Json::exception& e) {
    // The last net: a property of the wrong JSON type that validate_gltf_json does not look at.
    return bad("malformed glTF: " + strip_json_exception_id(e.what()));
  }
  return doc;
}

}  // namespace

Result<Document> parse_document(std::span<const std::uint8_t> bytes, const UriReader& read_uri) {
  return parse(bytes, read_uri, nullptr);
}

Result<Document> parse_document(Bytes&& bytes, const UriReader& read_uri) {
  Bytes owned = std::move(bytes);
  return parse(owned, read_uri, &owned);
}

int add_buffer(Document& doc, std::size_t capacity) {
  Json& buffers = doc.json["buffers"];
  if (!buffers.is_array()) buffers = Json::array();
  buffers.push_back(Json{{"byteLength", 0}});
  doc.buffers.emplace_back().reserve(capacity);
  return static_cast<int>(doc.buffers.size() - 1);
}

BufferRange append_to_buffer(Document& doc, int buffer, std::span<const std::uint8_t> data) {
  Bytes& bytes = doc.buffers[buffer];
  const BufferRange range{buffer, bytes.size(), data.size()};
  bytes.insert(bytes.end(), data.begin(), data.end());
  doc.json["buffers"][buffer]["byteLength"] = bytes.size();
  return range;
}

int add_buffer_view(Document& doc, const BufferRange& range) {
  Json& views = doc.json["bufferViews"];
  if (!views.is_array()) views = Json::array();
  views.push_back(Json{{"buffer", range.buffer}, {"byteOffset", range.offset}, {"byteLength", range.length}});
  return static_cast<int>(views.size() - 1);
}

int add_buffer_view(Document& doc, std::span<const std::uint8_t> data, int target) {
  if (doc.new_data_buffer < 0) doc.new_data_buffer = add_buffer(doc, 0);
  Bytes& buffer = doc.buffers[doc.new_data_buffer];
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  const int view = add_buffer_view(doc, append_to_buffer(doc, doc.new_data_buffer, data));
  if (target != 0) doc.json["bufferViews"][view]["target"] = target;
  return view;
}

std::span<const std::uint8_t> buffer_view_bytes(const Document& doc, int index) {
  const Json& view = doc.json["bufferViews"][index];
  const Bytes& buffer = doc.buffers[view["buffer"].get<std::size_t>()];
  const std::size_t offset = view.value("byteOffset", std::size_t{0});
  return std::span(buffer).subspan(offset, view["byteLength"].get<std::size_t>());
}

std::span<const std::uint8_t> image_data(const Document& doc, std::size_t index) {
  if (index < doc.image_bytes.size() && !doc.image_bytes[index].empty()) return doc.image_bytes[index];
  const Json& image = doc.json["images"][index];
  const auto view = image.find("bufferView");
  if (view != image.end() && view->is_number_unsigned() && view->get<std::size_t>() < count_of(doc.json, "bufferViews"))
    return buffer_view_bytes(doc, view->get<int>());
  return {};
}

}  // namespace anim
