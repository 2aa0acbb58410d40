// anim-info's operation: a JSON summary of a document's skins, animations, scenes, nodes, meshes,
// materials, images, extensions and byte sizes.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// Schema (all times in seconds, lengths in the file's units, sizes in bytes). Keys are only ever
// added, never renamed or given a new meaning: scripts read them.
// The schema with each key's meaning is docs/info.md; in short:
// { "input" (the input's name as the caller gives it; "" when none is given),
//   "skins": [{ "index", "name", "joints": [{ "node", "name", "parent" (joint index or -1),
//                                            "parent_node" (that joint's node or -1), "length" }] }],
//   "animations": [{ "index", "name", "start_s", "end_s", "duration_s",
//                    "tracks": [{ "node", "node_name", "path", "pointer"?, "interpolation", "keys",
//                                 "start_s", "end_s" }],
//                    "mode": "cycle" | "action" | null, "weight": number | null,
//                    (mode and weight: the extras.anim_tools play info, null when the file has none)
//                    "bytes" (its samplers' distinct input and output accessors, count x element
//                             size each: what gltf-transform inspect shows as its size) }],
//   "meshes": [{ "index", "name", "primitives", "draco",
//                "vertices" (POSITION count summed over the primitives), "indices" (index count summed;
//                0 for unindexed primitives), "morph_targets" (per primitive; glTF makes them equal) }],
//   "draco": bool,
//   "asset": { "version", "generator" } (strings, "" when absent),
//   "extensionsUsed": [string], "extensionsRequired": [string],
//   "scene": default scene index or -1, "scenes": [{ "index", "name", "nodes": [root node index] }],
//   "node_count", "hierarchy_depth" (nodes on the longest root-to-leaf path; 0 without nodes),
//   "materials": [{ "index", "name" }], "texture_count",
//   "images": [{ "index", "name", "mimeType" (declared, else sniffed from the bytes, else ""),
//                "bytes", "width", "height" (from the PNG or JPEG header; null when unknown) }],
//   "sizes": { "json" (the JSON re-serialised without whitespace: the input's own layout may differ,
//                      and an embedded file's data URIs count here),
//              "buffers": [{ "index", "name", "bytes" (byteLength) }], "buffers_total",
//              "images_total" (every image's bytes, in a buffer or not) } }
Result<Json> summarize(const Document& doc, const std::string& input = "");

// A short human-readable table of the same summary (without the input's name: a caller that shows
// several heads each with it).
std::string summary_text(const Json& summary);

struct ImageSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// Width and height from a PNG's IHDR or a JPEG's first SOF marker, reading only the header (the bytes
// are untrusted: every read is bounds-checked, and nullopt means "not a PNG/JPEG, or too short").
std::optional<ImageSize> image_size(std::span<const std::uint8_t> bytes);

// The image type told by the magic bytes (PNG, JPEG, WebP, KTX2: gltf/uri.h image_mime); "" otherwise.
std::string sniff_image_mime(std::span<const std::uint8_t> bytes);

}  // namespace anim
