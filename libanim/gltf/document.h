// The glTF document as libanim holds it: the JSON tree, kept whole so that everything a tool does not
// edit passes through, plus the bytes of every buffer and external image.
// Invariants: buffers[i] holds the bytes of json["buffers"][i] (at least byteLength of them);
// image_bytes[i] holds the bytes of image i when it has a uri (a file or a data URI; empty for
// bufferView images);
// parse_document has checked every buffer, bufferView and accessor reference and range, so readers
// may index buffers without further bounds checks.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libanim/core/result.h"

namespace anim {

// Object keys keep their input order, so an edited file still reads like its input.
using Json = nlohmann::ordered_json;
using Bytes = std::vector<std::uint8_t>;

enum class FileFormat {
  kGlb,       // binary container: JSON chunk + one BIN chunk holding every buffer and image
  kGltf,      // JSON with the buffer in a .bin file beside it; images as files beside it
  kEmbedded,  // JSON only: buffer and images as base64 data URIs
};

struct Document {
  Json json;
  std::vector<Bytes> buffers;
  std::vector<Bytes> image_bytes;
  // How the input came: GLB; a .gltf whose buffers and images are all data URIs (kEmbedded); or
  // any other .gltf (kGltf).
  FileFormat source_format = FileFormat::kGltf;
  // Which accessors and bufferViews something referenced when the file was read: the writer drops
  // only what was referenced then and is not now (data an edit left unreferenced), never objects
  // that the input itself left unused.
  std::vector<bool> accessor_used_at_load;
  std::vector<bool> buffer_view_used_at_load;
  // The buffer that add_buffer_view appends new data to, created on first use (-1 before).
  int new_data_buffer = -1;
};

// Reads the bytes of a URI relative to the input (a file beside it); given by the caller because
// libanim does no file I/O of its own.
using UriReader = std::function<Result<Bytes>(const std::string& relative_path)>;

// Parses a .glb or .gltf (format told by the bytes: GLB magic "glTF", else JSON), loading external
// buffers and images through read_uri. Errors name the JSON pointer of the offending object.
Result<Document> parse_document(std::span<const std::uint8_t> bytes, const UriReader& read_uri);
// The same, reusing the input's storage for a GLB's BIN chunk instead of copying it.
Result<Document> parse_document(Bytes&& bytes, const UriReader& read_uri);

// How write_document hands over a file's bytes.
enum class OutputBytes {
  kJoined,  // OutputFile::bytes is the whole file
  kPieces,  // bytes is the part the writer made (GLB header and JSON); `tail` spans the buffers' data
};

struct WriteOptions {
  FileFormat format = FileFormat::kGlb;
  std::string bin_name = "out.bin";  // file name of the buffer for kGltf, relative to the output
  // kPieces lets a caller write a large file piece after piece (tools/common/output_target.h) instead
  // of holding a second, joined copy of every buffer while it writes.
  OutputBytes bytes = OutputBytes::kJoined;
};

// A file to write: the main document has an empty relative_path; side files (the .bin and images of
// kGltf) are named relative to the main file's folder. Its bytes are `bytes` followed by every span
// of `tail` (empty unless OutputBytes::kPieces): views into `storage`, the document's buffers and
// images that the file keeps alive, and into static zero padding.
struct OutputFile {
  std::string relative_path;
  Bytes bytes;
  std::vector<std::span<const std::uint8_t>> tail = {};
  std::shared_ptr<const std::vector<Bytes>> storage = {};
  std::size_t size() const;
};

// Serialises the document: drops what edits left unreferenced, packs every bufferView into one
// buffer (4-byte aligned, in index order) and lays buffers and images out as the format asks.
// Deterministic: the same document gives the same bytes, joined or in pieces. Consumes `doc` (it is
// renumbered).
Result<std::vector<OutputFile>> write_document(Document&& doc, const WriteOptions& options);

// ---- small helpers shared by the glTF readers and writers ----

// Any JSON text (a glTF, or a side file such as a mix spec); kBadInput "invalid JSON: <where and why>".
Result<Json> parse_json_text(std::span<const std::uint8_t> text);

// "/accessors/3" style pointer building.
std::string pointer_to(const char* collection, std::size_t index);

// Number of objects in a top-level array ("nodes", "accessors", ...), 0 when absent.
std::size_t count_of(const Json& json, const char* collection);

// bufferView.target of index data (ELEMENT_ARRAY_BUFFER); 0 writes no target.
inline constexpr int kElementArrayBuffer = 34963;

// Appends a bufferView holding `data` (in a buffer created for new data, 4-byte aligned) and
// returns its index; `target` (e.g. kElementArrayBuffer) is written when it is not 0.
int add_buffer_view(Document& doc, std::span<const std::uint8_t> data, int target = 0);

// Bytes appended to a buffer: where they lie.
struct BufferRange {
  int buffer = -1;
  std::size_t offset = 0, length = 0;
};

// Appends an empty buffer of its own (for data written piece by piece, such as bake-skin's frames)
// with `capacity` bytes reserved, so that it does not move while it grows up to that size. Returns
// its index.
int add_buffer(Document& doc, std::size_t capacity);

// Appends `data` to buffer `buffer` (one add_buffer made) as it is, without padding, and updates its
// byteLength.
BufferRange append_to_buffer(Document& doc, int buffer, std::span<const std::uint8_t> data);

// Appends a bufferView over `range` (bytes already in their buffer) and returns its index.
int add_buffer_view(Document& doc, const BufferRange& range);

// The bytes of bufferView `index` (validated by parse_document or created by add_buffer_view).
std::span<const std::uint8_t> buffer_view_bytes(const Document& doc, int index);

// The bytes of image `index` (in range): its file or data URI (read at load through the UriReader's
// folder policy), else its bufferView; empty for an image left unread (a remote URL).
std::span<const std::uint8_t> image_data(const Document& doc, std::size_t index);

}  // namespace anim
