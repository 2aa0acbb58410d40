// Serialising a Document: drop what edits orphaned, pack bufferViews into one buffer, lay out images.
#include <algorithm>
#include <cstring>
#include <memory>

#include "libanim/gltf/document.h"
#include "libanim/gltf/json_text.h"
#include "libanim/gltf/object_refs.h"
#include "libanim/gltf/references.h"
#include "libanim/gltf/uri.h"
#include "libanim/gltf/view_ranges.h"

namespace anim {
namespace {

// What the padding between and after buffer pieces is made of (at most 3 bytes at a time).
constexpr std::uint8_t kZeros[4] = {};

// Flags objects referenced at load (or created since) that nothing references now.
std::vector<bool> orphaned(Json& json, ObjectKind kind, const std::vector<bool>& used_at_load) {
  const std::vector<bool> used = referenced_objects(json, kind);
  std::vector<bool> drop(used.size(), false);
  for (std::size_t i = 0; i < used.size(); ++i) drop[i] = !used[i] && (i >= used_at_load.size() || used_at_load[i]);
  return drop;
}

// Drops the accessors, then the bufferViews, that an edit orphaned (never one something references,
// so the reference engine cannot refuse). Returns how many of the views read at load remain.
Result<std::size_t> prune(Document& doc) {
  const std::size_t loaded = doc.buffer_view_used_at_load.size();
  if (!references_fully_known(doc.json)) return loaded;  // an unknown extension may reference them
  ANIM_TRY(remove_objects(doc.json, ObjectKind::kAccessor,
                          orphaned(doc.json, ObjectKind::kAccessor, doc.accessor_used_at_load)));
  const std::vector<bool> drop = orphaned(doc.json, ObjectKind::kBufferView, doc.buffer_view_used_at_load);
  ANIM_TRY(remove_objects(doc.json, ObjectKind::kBufferView, drop));
  return loaded -
         static_cast<std::size_t>(std::count(drop.begin(), drop.begin() + std::min(loaded, drop.size()), true));
}

// Where each piece of the one output buffer comes from: every bufferView in index order (then, for
// GLB, every image that had a uri), each start 4-byte aligned.
struct BufferLayout {
  struct Piece {
    std::span<const std::uint8_t> bytes;
    std::size_t offset;
  };
  std::vector<Piece> pieces;
  std::size_t size = 0;

  std::size_t add(std::span<const std::uint8_t> bytes) {
    const std::size_t offset = (size + 3) & ~std::size_t{3};
    pieces.push_back({bytes, offset});
    size = offset + bytes.size();
    return offset;
  }
  // The buffer as spans, `size` bytes in all: each piece, after the zero padding that aligns it.
  void append_spans(std::vector<std::span<const std::uint8_t>>& out) const {
    std::size_t at = 0;
    for (const Piece& p : pieces) {
      if (p.offset > at) out.emplace_back(kZeros, p.offset - at);
      if (!p.bytes.empty()) out.push_back(p.bytes);
      at = p.offset + p.bytes.size();
    }
  }
};

// The file's bytes joined into `bytes` (OutputBytes::kJoined), in one allocation of its size.
void join(OutputFile& file) {
  file.bytes.reserve(file.size());
  for (const auto& piece : file.tail) file.bytes.insert(file.bytes.end(), piece.begin(), piece.end());
  file.tail.clear();
  file.storage.reset();
}

// Lays out every bufferView in the output buffer, only the bytes something references
// (used_view_ranges), and points the bufferViews and accessors at them. The spans stay valid while
// doc.buffers is not modified.
BufferLayout layout_buffer_views(Document& doc) {
  BufferLayout layout;
  auto views = doc.json.find("bufferViews");
  if (views == doc.json.end()) return layout;
  std::vector<std::vector<ViewRange>> ranges = used_view_ranges(doc.json);
  for (std::size_t v = 0; v < views->size(); ++v) {
    Json& view = (*views)[v];
    const Bytes& source = doc.buffers[view["buffer"].get<std::size_t>()];
    const std::span<const std::uint8_t> bytes =
        std::span(source).subspan(view.value("byteOffset", std::size_t{0}), view["byteLength"].get<std::size_t>());
    std::size_t start = 0;
    for (std::size_t k = 0; k < ranges[v].size(); ++k) {
      ViewRange& r = ranges[v][k];
      const std::size_t at = layout.add(bytes.subspan(r.begin, r.end - r.begin));
      if (k == 0) start = at;
      r.new_begin = at - start;
    }
    view["buffer"] = 0;
    if (start == 0)
      view.erase("byteOffset");
    else
      view["byteOffset"] = start;
    const std::size_t length =
        ranges[v].empty() ? 0 : ranges[v].back().new_begin + (ranges[v].back().end - ranges[v].back().begin);
    if (length != bytes.size()) view["byteLength"] = length;
  }
  move_accessors(doc.json, ranges);
  return layout;
}

// GLB: images given by uri move into the buffer, as bufferViews with a mimeType.
void layout_images(Document& doc, BufferLayout& layout) {
  for (std::size_t i = 0; i < doc.image_bytes.size(); ++i) {
    const Bytes& image = doc.image_bytes[i];
    if (image.empty()) continue;
    Json& j = doc.json["images"][i];
    const std::size_t offset = layout.add(image);
    Json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", image.size()}};
    if (offset == 0) view.erase("byteOffset");
    Json& views = doc.json["bufferViews"];
    if (!views.is_array()) views = Json::array();
    views.push_back(std::move(view));
    if (!j.contains("mimeType")) {
      const std::string& uri = j["uri"].get_ref<const std::string&>();
      const std::string declared = data_uri_mime(uri);
      j["mimeType"] = declared.rfind("image/", 0) == 0 ? declared : image_mime(image, uri);
    }
    j.erase("uri");
    j["bufferView"] = views.size() - 1;
  }
}

std::string percent_encode_path(std::string_view path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

// A side-file path that stays inside the output folder, whatever the uri says: the decoded uri
// split at '/' and '\\' (a Windows separator), each segment stripped of NUL and control characters,
// empty and "." segments dropped, "dir/.." folded and a ".." with nothing left to fold dropped, so
// the result is relative, has no "." or ".." segment and names a file ("image" when nothing is left).
std::string safe_relative_path(const std::string& uri) {
  const std::string decoded = percent_decode(uri);
  std::vector<std::string> segments;
  std::string segment;
  const auto end_segment = [&] {
    if (segment == "..") {
      if (!segments.empty()) segments.pop_back();
    } else if (!segment.empty() && segment != ".") {
      segments.push_back(segment);
    }
    segment.clear();
  };
  for (const char c : decoded) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\') {
      end_segment();
    } else if (u >= 0x20 && u != 0x7F) {
      segment += c;
    }
  }
  end_segment();
  std::string path;
  for (const auto& s : segments) path += (path.empty() ? "" : "/") + s;
  return path.empty() ? std::string("image") : path;
}

// The file name a side file of an image stored in a bufferView gets: its name (unsafe characters
// replaced) or "<output stem>-image<i>" (unique to this output in a folder shared with others), with
// the extension of its mimeType unless the name already ends with it.
std::string image_file_name(const Json& image, std::size_t index, const std::string& stem) {
  std::string name;
  if (auto it = image.find("name"); it != image.end() && it->is_string())
    for (const char c : it->get_ref<const std::string&>()) {
      const auto u = static_cast<unsigned char>(c);
      name += (u < 0x20 || u == 0x7F || c == '/' || c == '\\' || c == ':') ? '_' : c;
    }
  if (name.empty() || name == "." || name == "..") name = stem + "-image" + std::to_string(index);
  std::string mime;
  if (auto it = image.find("mimeType"); it != image.end() && it->is_string()) mime = it->get<std::string>();
  const std::string ext = mime == "image/png"    ? ".png"
                          : mime == "image/jpeg" ? ".jpg"
                          : mime == "image/webp" ? ".webp"
                          : mime == "image/ktx2" ? ".ktx2"
                                                 : ".bin";
  const bool has_ext = name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0;
  return has_ext ? name : name + ext;
}

// .gltf output: images stored in bufferViews (a GLB's) become files beside the .bin, as a glTF with
// external files is expected to look; the bufferViews left unreferenced are dropped by prune.
void unpack_buffer_view_images(Document& doc, const std::string& bin_name) {
  const std::string stem = bin_name.substr(0, bin_name.rfind('.'));
  const std::size_t n = count_of(doc.json, "images");
  if (doc.image_bytes.size() < n) doc.image_bytes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Json& image = doc.json["images"][i];
    auto view_ref = image.find("bufferView");
    if (view_ref == image.end() || !view_ref->is_number_unsigned() || image.contains("uri")) continue;
    const auto v = view_ref->get<std::size_t>();
    if (v >= count_of(doc.json, "bufferViews")) continue;
    const Json& view = doc.json["bufferViews"][v];
    const auto buffer = view.value("buffer", std::size_t{0});
    const auto offset = view.value("byteOffset", std::size_t{0});
    const auto length = view.value("byteLength", std::size_t{0});
    if (buffer >= doc.buffers.size() || offset > doc.buffers[buffer].size() ||
        length > doc.buffers[buffer].size() - offset)
      continue;  // validate refused this at load; never read past the buffer
    const auto begin = doc.buffers[buffer].begin() + static_cast<std::ptrdiff_t>(offset);
    doc.image_bytes[i].assign(begin, begin + static_cast<std::ptrdiff_t>(length));
    image["uri"] = percent_encode_path(image_file_name(image, i, stem));
    image.erase("bufferView");
  }
}

// A GLB: its header, the JSON chunk and the BIN chunk's header as bytes, then the buffer's spans
// and the BIN chunk's padding as the tail.
OutputFile glb_file(const std::string& json, const BufferLayout& bin) {
  const std::size_t json_size = (json.size() + 3) & ~std::size_t{3};
  const std::size_t bin_size = (bin.size + 3) & ~std::size_t{3};
  const std::size_t total = 12 + 8 + json_size + (bin.size == 0 ? 0 : 8 + bin_size);
  OutputFile file;
  file.bytes.resize(12 + 8 + json_size + (bin.size == 0 ? 0 : 8));
  std::uint8_t* p = file.bytes.data();
  auto put_u32 = [&p](std::uint32_t v) {
    std::memcpy(p, &v, 4);  // GLB is little-endian, as is every machine this builds for
    p += 4;
  };
  put_u32(0x46546C67);
  put_u32(2);
  put_u32(static_cast<std::uint32_t>(total));
  put_u32(static_cast<std::uint32_t>(json_size));
  put_u32(0x4E4F534A);
  std::copy(json.begin(), json.end(), p);  // text into bytes, no terminator: GLB pads with spaces
  std::memset(p + json.size(), ' ', json_size - json.size());
  p += json_size;
  if (bin.size != 0) {
    put_u32(static_cast<std::uint32_t>(bin_size));
    put_u32(0x004E4942);
    bin.append_spans(file.tail);
    if (bin_size > bin.size) file.tail.emplace_back(kZeros, bin_size - bin.size);
  }
  return file;
}

}  // namespace

Result<std::vector<OutputFile>> write_document(Document&& doc, const WriteOptions& options) {
  std::vector<OutputFile> files(1);
  try {
    if (options.format == FileFormat::kGltf) unpack_buffer_view_images(doc, options.bin_name);
    ANIM_TRY_ASSIGN(const std::size_t loaded_views, prune(doc));
    ANIM_TRY(join_new_views(doc.json, loaded_views));
    BufferLayout layout = layout_buffer_views(doc);
    if (options.format == FileFormat::kGlb) layout_images(doc, layout);

    for (std::size_t i = 0; i < doc.image_bytes.size(); ++i) {
      const Bytes& image = doc.image_bytes[i];
      if (image.empty() || options.format == FileFormat::kGlb) continue;
      Json& j = doc.json["images"][i];
      if (is_data_uri(j["uri"].get_ref<const std::string&>())) continue;  // stays embedded
      if (options.format == FileFormat::kEmbedded) {
        j["uri"] = make_data_uri(j.value("mimeType", image_mime(image, j["uri"].get<std::string>())), image);
      } else {
        std::string path = safe_relative_path(j["uri"].get<std::string>());
        // Two images must not land on one side file (their uris can flatten to the same name).
        auto taken = [&files, &image](const std::string& p) {
          for (const auto& f : files)
            if (f.relative_path == p && f.bytes != image) return true;
          return false;
        };
        const auto dot = path.find_last_of('.');
        const std::string stem = dot == std::string::npos ? path : path.substr(0, dot);
        const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
        for (int k = 1; taken(path) || path == options.bin_name; ++k) path = stem + "-" + std::to_string(k) + ext;
        j["uri"] = percent_encode_path(path);
        bool written = false;
        for (const auto& f : files) written = written || f.relative_path == path;
        if (!written) files.push_back({path, image});
      }
    }

    // One buffer for all data; the first input buffer's name, extras and extensions stay on it.
    Json buffer = Json::object();
    if (auto it = doc.json.find("buffers"); it != doc.json.end() && !it->empty() && (*it)[0].is_object())
      buffer = std::move((*it)[0]);
    buffer.erase("uri");
    buffer.erase("byteLength");
    Bytes packed;  // the buffer as one array, for a data URI
    if (options.format == FileFormat::kEmbedded && layout.size != 0) {
      OutputFile joined;
      layout.append_spans(joined.tail);
      join(joined);
      packed = std::move(joined.bytes);
    }
    if (layout.size == 0) {
      doc.json.erase("buffers");
    } else {
      if (options.format == FileFormat::kEmbedded) buffer["uri"] = make_data_uri("application/octet-stream", packed);
      if (options.format == FileFormat::kGltf) buffer["uri"] = percent_encode_path(options.bin_name);
      buffer["byteLength"] = layout.size;
      doc.json["buffers"] = Json::array({std::move(buffer)});
    }

    // The buffers and images the layout's spans point into; moving the vectors moves no bytes.
    auto storage = std::make_shared<std::vector<Bytes>>(std::move(doc.buffers));
    for (Bytes& image : doc.image_bytes) storage->push_back(std::move(image));
    if (options.format == FileFormat::kGlb) {
      files[0] = glb_file(json_text(doc.json), layout);
      files[0].storage = storage;
    } else {
      const std::string text = json_text(doc.json, 2) + "\n";
      files[0].bytes.assign(text.begin(), text.end());
      if (options.format == FileFormat::kGltf && layout.size != 0) {
        OutputFile bin{options.bin_name, {}, {}, storage};
        layout.append_spans(bin.tail);
        files.insert(files.begin() + 1, std::move(bin));
      }
    }
    if (options.bytes == OutputBytes::kJoined)
      for (OutputFile& file : files) join(file);
  } catch (const Json::exception& e) {
    return make_error(ErrorCode::kInternal, std::string("writing glTF JSON failed: ") + e.what());
  }
  return files;
}

std::size_t OutputFile::size() const {
  std::size_t n = bytes.size();
  for (const auto& piece : tail) n += piece.size();
  return n;
}

}  // namespace anim
