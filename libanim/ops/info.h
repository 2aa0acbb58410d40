// anim-info's operation: a JSON summary of a document's skins, animations and meshes.
#pragma once

#include <string>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// Schema (all times in seconds, lengths in the file's units):
// { "skins": [{ "index", "name", "joints": [{ "node", "name", "parent" (joint index or -1), "length" }] }],
//   "animations": [{ "index", "name", "start_s", "end_s", "duration_s",
//                    "tracks": [{ "node", "node_name", "path", "pointer"?, "interpolation", "keys",
//                                 "start_s", "end_s" }] }],
//   "meshes": [{ "index", "name", "primitives", "draco" }],
//   "draco": bool }
Result<Json> summarize(const Document& doc);

// A short human-readable table of the same summary.
std::string summary_text(const Json& summary);

}  // namespace anim
