// The bytes of each bufferView that something still references, so that the writer lays out only
// those (no output holds a byte nothing references) and moves the accessors with them.
// Invariant: a view whose used ranges cover it (alignment padding aside) is kept whole, so the bytes
// of a file no edit touched are written as they were read.
#pragma once

#include <cstddef>
#include <vector>

#include "libanim/gltf/document.h"

namespace anim {

// A byte range [begin, end) of a bufferView, and where it starts in the view as written.
struct ViewRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t new_begin = 0;  // set by the writer
};

// Per bufferView, the ranges to write, in increasing order, each start 4-byte aligned within the view
// (an accessor's offset keeps its alignment) and each end rounded up to 4 bytes (within the view).
// A view is written whole (one range [0, byteLength)) when anything but accessors references it
// (images, Draco primitives, extensions), when its accessors interleave (byteStride), when an
// extension the reference engine does not know is used, or when no accessor references it (a view
// nothing referenced at load passes through). Otherwise: the union of the elements its accessors
// read (main and sparse data), with gaps of fewer than 4 bytes (alignment padding) kept.
std::vector<std::vector<ViewRange>> used_view_ranges(Json& json);

// Joins runs of bufferViews made since load (index >= `loaded_views`) that lie back to back in one
// buffer (add_buffer_view's: gaps of alignment padding only), hold only `buffer`, `byteOffset` and
// `byteLength`, and that only animation keys use (accessors of animation samplers and nothing else:
// vertex attributes must keep views of their own): each run becomes its first view, its accessors'
// offsets moved, the others removed and every view reference renumbered. An op that writes one
// accessor per track then costs one view, not one per track (about 50 bytes of JSON each). Views of
// the input are never joined, so a file no edit touched keeps its bytes.
Result<void> join_new_views(Json& json, std::size_t loaded_views);

// Points every accessor (main and sparse data) at its bytes' new offset within its view after the
// writer placed `ranges` (new_begin set); an accessor whose offset does not move is left as it is.
void move_accessors(Json& json, const std::vector<std::vector<ViewRange>>& ranges);

}  // namespace anim
