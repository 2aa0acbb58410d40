// Parsing .gltf/.glb bytes into a Document, with every buffer, bufferView and accessor range checked.
#include "libanim/gltf/document.h"

#include <cstring>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/references.h"
#include "libanim/gltf/uri.h"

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
  if (bytes.size() < 20) return bad("truncated GLB: " + std::to_string(bytes.size()) + " bytes, too short for a header");
  const std::uint32_t version = read_u32(bytes.data() + 4);
  const std::uint32_t length = read_u32(bytes.data() + 8);
  if (version != 2) return make_error(ErrorCode::kUnsupported, "GLB version " + std::to_string(version) + " (only 2 is glTF 2.0)");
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

// A non-negative integer property, or `fallback` when absent; an error when present but wrong.
Result<std::size_t> get_size(const Json& object, const char* key, const std::string& where, std::size_t fallback,
                             bool required = false) {
  auto it = object.find(key);
  if (it == object.end()) {
    if (required) return bad(std::string("missing required property '") + key + "'", where);
    return fallback;
  }
  if (!it->is_number_integer() || it->get<long long>() < 0)
    return bad(std::string("'") + key + "' must be a non-negative integer", where + "/" + key);
  return it->get<std::size_t>();
}

Result<std::size_t> get_index(const Json& object, const char* key, const std::string& where, std::size_t count) {
  auto value = get_size(object, key, where, 0, true);
  if (!value) return value.error();
  if (*value >= count)
    return bad(std::string("'") + key + "' " + std::to_string(*value) + " is out of range (" + std::to_string(count) +
                   " available)",
               where + "/" + key);
  return *value;
}

Result<void> check_asset(const Json& json) {
  auto asset = json.find("asset");
  if (asset == json.end() || !asset->is_object()) return bad("missing required object 'asset'", "/asset");
  auto version = asset->find("version");
  if (version == asset->end() || !version->is_string()) return bad("missing asset.version", "/asset/version");
  const auto& v = version->get_ref<const std::string&>();
  if (v.empty() || v[0] != '2') return make_error(ErrorCode::kUnsupported, "glTF version " + v + " (need 2.x)", "/asset/version");
  return {};
}

Result<void> load_buffers(Document& doc, const GlbChunks& glb, bool is_glb, const UriReader& read_uri, Bytes* owned) {
  const std::size_t n = count_of(doc.json, "buffers");
  doc.buffers.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("buffers", i);
    const Json& buffer = doc.json["buffers"][i];
    if (!buffer.is_object()) return bad("a buffer must be an object", where);
    auto length = get_size(buffer, "byteLength", where, 0, true);
    if (!length) return length.error();
    auto uri = buffer.find("uri");
    if (uri == buffer.end()) {
      if (!is_glb || i != 0 || !glb.has_bin) return bad("buffer has no uri and there is no GLB BIN chunk for it", where);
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
    } else if (!uri->is_string()) {
      return bad("'uri' must be a string", where + "/uri");
    } else if (is_data_uri(uri->get_ref<const std::string&>())) {
      auto data = decode_data_uri(uri->get_ref<const std::string&>());
      if (!data) return bad("malformed base64 data URI", where + "/uri");
      doc.buffers[i] = std::move(*data);
    } else {
      const auto& u = uri->get_ref<const std::string&>();
      if (!is_relative_uri(u)) return make_error(ErrorCode::kUnsupported, "buffer uri '" + u + "' is not a relative file reference", where + "/uri");
      auto data = read_uri(percent_decode(u));
      if (!data) return make_error(data.error().code, data.error().message, where + "/uri");
      doc.buffers[i] = std::move(*data);
    }
    if (doc.buffers[i].size() < *length)
      return bad("buffer holds " + std::to_string(doc.buffers[i].size()) + " bytes but byteLength is " +
                     std::to_string(*length),
                 where);
  }
  return {};
}

Result<void> check_buffer_views(const Document& doc) {
  const std::size_t n = count_of(doc.json, "bufferViews");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("bufferViews", i);
    const Json& view = doc.json["bufferViews"][i];
    if (!view.is_object()) return bad("a bufferView must be an object", where);
    auto buffer = get_index(view, "buffer", where, doc.buffers.size());
    if (!buffer) return buffer.error();
    auto offset = get_size(view, "byteOffset", where, 0);
    if (!offset) return offset.error();
    auto length = get_size(view, "byteLength", where, 0, true);
    if (!length) return length.error();
    if (*offset + *length > doc.buffers[*buffer].size())
      return bad("bufferView [" + std::to_string(*offset) + ", " + std::to_string(*offset + *length) +
                     ") lies outside its buffer of " + std::to_string(doc.buffers[*buffer].size()) + " bytes",
                 where);
    if (view.contains("byteStride")) {
      auto stride = get_size(view, "byteStride", where, 0);
      if (!stride) return stride.error();
      if (*stride < 4 || *stride > 252 || *stride % 4 != 0)
        return bad("byteStride must be a multiple of 4 in [4, 252]", where + "/byteStride");
    }
  }
  return {};
}

Result<void> check_accessors(const Document& doc) {
  const std::size_t n = count_of(doc.json, "accessors");
  const std::size_t views = count_of(doc.json, "bufferViews");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("accessors", i);
    const Json& acc = doc.json["accessors"][i];
    if (!acc.is_object()) return bad("an accessor must be an object", where);
    auto count = get_size(acc, "count", where, 0, true);
    if (!count) return count.error();
    if (*count == 0) return bad("'count' must be at least 1", where + "/count");
    if (!acc.contains("componentType") || !acc["componentType"].is_number_integer())
      return bad("missing required property 'componentType'", where);
    if (!acc.contains("type") || !acc["type"].is_string()) return bad("missing required property 'type'", where);
    if (acc.contains("bufferView")) {
      auto view = get_index(acc, "bufferView", where, views);
      if (!view) return view.error();
    }
    auto layout = accessor_layout(doc.json, i);
    if (!layout) return layout.error();
    // An accessor without a bufferView reads as zeros: bound what it may make a reader allocate.
    constexpr std::size_t kMaxImplicitBytes = std::size_t{1} << 31;
    if (!acc.contains("bufferView") && *count > kMaxImplicitBytes / layout->element_size)
      return make_error(ErrorCode::kUnsupported, "accessor without a bufferView is larger than 2 GiB", where + "/count");
    if (acc.contains("bufferView")) {
      const Json& view = doc.json["bufferViews"][acc["bufferView"].get<std::size_t>()];
      auto offset = get_size(acc, "byteOffset", where, 0);
      if (!offset) return offset.error();
      const std::size_t end = layout->count - 1 > (view.value("byteLength", std::size_t{0}) / layout->stride) ? SIZE_MAX : *offset + (layout->count - 1) * layout->stride + layout->element_size;
      const std::size_t view_length = view.value("byteLength", std::size_t{0});
      if (end > view_length)
        return bad("accessor needs bytes up to " + std::to_string(end) + " but its bufferView " +
                       std::to_string(acc["bufferView"].get<std::size_t>()) + " has " + std::to_string(view_length),
                   where);
    }
    if (acc.contains("sparse")) {
      const Json& sparse = acc["sparse"];
      if (!sparse.is_object()) return bad("'sparse' must be an object", where + "/sparse");
      for (const char* part : {"indices", "values"}) {
        const std::string pw = where + "/sparse/" + part;
        if (!sparse.contains(part) || !sparse[part].is_object()) return bad("missing sparse." + std::string(part), pw);
        auto view = get_index(sparse[part], "bufferView", pw, views);
        if (!view) return view.error();
      }
      auto sc = get_size(sparse, "count", where + "/sparse", 0, true);
      if (!sc) return sc.error();
    }
  }
  return {};
}

Result<void> load_images(Document& doc, const UriReader& read_uri) {
  const std::size_t n = count_of(doc.json, "images");
  doc.image_bytes.resize(n);
  const std::size_t views = count_of(doc.json, "bufferViews");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to("images", i);
    const Json& image = doc.json["images"][i];
    if (!image.is_object()) return bad("an image must be an object", where);
    if (image.contains("bufferView")) {
      auto view = get_index(image, "bufferView", where, views);
      if (!view) return view.error();
    }
    auto uri = image.find("uri");
    if (uri == image.end()) continue;
    if (!uri->is_string()) return bad("'uri' must be a string", where + "/uri");
    const auto& u = uri->get_ref<const std::string&>();
    if (is_data_uri(u)) {
      auto data = decode_data_uri(u);
      if (!data) return bad("malformed base64 data URI", where + "/uri");
      doc.image_bytes[i] = std::move(*data);
      continue;
    }
    if (!is_relative_uri(u)) continue;  // an absolute URL stays as it is
    auto data = read_uri(percent_decode(u));
    if (!data) return make_error(data.error().code, data.error().message, where + "/uri");
    doc.image_bytes[i] = std::move(*data);
  }
  return {};
}

Result<void> check_draco_views(const Document& doc) {
  const std::size_t views = count_of(doc.json, "bufferViews");
  const std::size_t meshes = count_of(doc.json, "meshes");
  for (std::size_t m = 0; m < meshes; ++m) {
    const Json& mesh = doc.json["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      const Json& prim = mesh["primitives"][p];
      if (!prim.is_object() || !prim.contains("extensions")) continue;
      const Json& ext = prim["extensions"];
      if (!ext.is_object() || !ext.contains("KHR_draco_mesh_compression")) continue;
      const std::string where =
          pointer_to("meshes", m) + "/primitives/" + std::to_string(p) + "/extensions/KHR_draco_mesh_compression";
      auto view = get_index(ext["KHR_draco_mesh_compression"], "bufferView", where, views);
      if (!view) return view.error();
    }
  }
  return {};
}

std::vector<bool> used_flags(Json& json, std::size_t count,
                             void (*walk)(Json&, const std::function<void(Json&)>&)) {
  std::vector<bool> used(count, false);
  walk(json, [&](Json& ref) {
    const auto i = ref.get<long long>();
    if (i >= 0 && static_cast<std::size_t>(i) < count) used[i] = true;
  });
  return used;
}

}  // namespace

Result<Json> parse_json_text(std::span<const std::uint8_t> text) {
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
    for (const char* collection : {"buffers", "bufferViews", "accessors", "images", "meshes", "nodes",
                                   "animations", "skins"}) {
      auto it = doc.json.find(collection);
      if (it != doc.json.end() && !it->is_array()) return bad(std::string("'") + collection + "' must be an array", std::string("/") + collection);
    }
    ANIM_TRY(load_buffers(doc, glb, is_glb, read_uri, owned));
    ANIM_TRY(check_buffer_views(doc));
    ANIM_TRY(check_accessors(doc));
    ANIM_TRY(load_images(doc, read_uri));
    ANIM_TRY(check_draco_views(doc));
    doc.accessor_used_at_load = used_flags(doc.json, count_of(doc.json, "accessors"), for_each_accessor_ref);
    doc.buffer_view_used_at_load = used_flags(doc.json, count_of(doc.json, "bufferViews"), for_each_buffer_view_ref);
  } catch (const Json::exception& e) {
    // A property of the wrong JSON type somewhere the checks above do not look at.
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

int add_buffer_view(Document& doc, std::span<const std::uint8_t> data) {
  if (doc.new_data_buffer < 0) {
    Json& buffers = doc.json["buffers"];
    if (!buffers.is_array()) buffers = Json::array();
    buffers.push_back(Json{{"byteLength", 0}});
    doc.buffers.emplace_back();
    doc.new_data_buffer = static_cast<int>(doc.buffers.size() - 1);
  }
  Bytes& buffer = doc.buffers[doc.new_data_buffer];
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  const std::size_t offset = buffer.size();
  buffer.insert(buffer.end(), data.begin(), data.end());
  doc.json["buffers"][doc.new_data_buffer]["byteLength"] = buffer.size();
  Json& views = doc.json["bufferViews"];
  if (!views.is_array()) views = Json::array();
  views.push_back(Json{{"buffer", doc.new_data_buffer}, {"byteOffset", offset}, {"byteLength", data.size()}});
  return static_cast<int>(views.size() - 1);
}

std::span<const std::uint8_t> buffer_view_bytes(const Document& doc, int index) {
  const Json& view = doc.json["bufferViews"][index];
  const Bytes& buffer = doc.buffers[view["buffer"].get<std::size_t>()];
  const std::size_t offset = view.value("byteOffset", std::size_t{0});
  return std::span(buffer).subspan(offset, view["byteLength"].get<std::size_t>());
}

}  // namespace anim
