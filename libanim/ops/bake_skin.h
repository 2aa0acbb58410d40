// bake-skin's operation: skinned meshes posed at one instant written as plain meshes, or a whole
// animation baked into morph-target vertex animation.
// Invariants of the result: every baked node keeps its own transform, loses its "skin" and renders
// where the skinned mesh rendered at that instant (vertices are expressed in the node's space via
// glTF's joint matrix inverse(node global) * joint global * inverse bind); baked primitives have no
// JOINTS_n/WEIGHTS_n; a mesh shared by several baked nodes is baked once per node.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/progress.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/draco.h"
#include "libanim/skin/skin.h"

namespace anim {

enum class BakeMode {
  kInstant,  // one pose: static meshes
  kFrames,   // every 1/fps of the animation: one morph target per frame and a weights channel
};

// The default of BakeSkinOptions::max_size_bytes: 256 MB (10^6 bytes each).
inline constexpr std::size_t kDefaultBakeMaxSizeBytes = std::size_t{256} * 1000 * 1000;

struct BakeSkinOptions {
  // Name or index; empty: the rest pose (node transforms as given), or, for time_s and kFrames, which
  // need an animation, the file's only one.
  std::string animation;
  std::optional<double> time_s;  // instant to bake (default: the animation's start)
  BakeMode mode = BakeMode::kInstant;
  double fps = 30;  // frames per second for kFrames
  // kFrames: the span of the animation to bake, in seconds (unset: the animation's start, its end);
  // both inside the animation, from_s < to_s.
  std::optional<double> from_s, to_s;
  bool no_normals = false;  // kFrames: morph targets of POSITION only (the base keeps its normals)
  // kFrames: refuse, with the estimate, output of more new bytes than this (1 to kMaxBakeBytes).
  std::size_t max_size_bytes = kDefaultBakeMaxSizeBytes;
  SkinMethod method = SkinMethod::kLinear;
  std::string mesh;                         // bake only skinned nodes whose mesh has this name; empty: all
  std::optional<DracoEncodeOptions> draco;  // compress the baked primitives (kInstant only)
  int threads = 0;                          // 0: the hardware's count
  ProgressFn progress;                      // kFrames: frames baked so far, from the calling thread
};

struct BakeSkinReport {
  struct Entry {
    int node = -1;
    int source_mesh = -1;
    int baked_mesh = -1;  // index in the document after the bake (before the writer renumbers)
    std::size_t vertices = 0;
    std::size_t targets = 0;  // kFrames: morph targets written (frames equal to the base get none)
  };
  std::vector<Entry> baked;
  int animation = -1;           // the animation posed or baked, as the input numbers it; -1: the rest pose
  std::string animation_label;  // and as messages name it ("'Walk'", "#2"), read before the bake's edits
  double time_s = 0;            // the instant baked (kInstant), after clamping
  std::size_t frame_count = 0;  // kFrames: frames baked (the first is the base mesh)
  std::vector<Warning> warnings;
};

// Bakes the selected skinned nodes, and the nodes whose mesh has morph targets and no skin (by
// their weights alone, in the node's space; kFrames keeps those as they are, with a warning: their
// weights animation already is vertex animation). kFrames: the frames of frame_times(from_s, to_s,
// fps); the first is the mesh, every later frame that differs from it a morph target (POSITION, and
// NORMAL/TANGENT unless no_normals) named in the mesh's extras.targetNames; a frame equal to the
// first gets no target and all-zero weights at its key, so the weights channel still plays every
// frame. time_s and kFrames without `animation` take the file's only one. Errors: kUsage for option
// values (fps, threads, time_s or kFrames without an animation in a file that has none or several
// (the message lists them), draco with kFrames, from_s/to_s/no_normals without kFrames, from_s/to_s outside the
// animation or not from_s < to_s, max_size_bytes outside 1..kMaxBakeBytes, an unknown animation or
// mesh name) and for kFrames asking for more than kMaxKeysPerTrack frames, kMaxBakeVertexWork
// vertex updates or max_size_bytes of output (the estimate in the message, checked before anything
// is allocated); kBadInput for a joint index out of range, an accessor reference past the end or
// of the wrong type, influences or targets whose counts differ from POSITION's, a non-finite morph
// weight, or a mesh node whose global transform is singular; kUnsupported for a document with
// nothing to bake (no skin, no morph targets), Draco output of non-triangle primitives or Draco
// primitives with morph targets.
// Warnings (in the report): a time outside the animation (clamped), vertices whose weights sum to 0
// (they keep their unskinned position), morph-only meshes kept by kFrames, mesh extras that are no
// object (targetNames not written).
// Messages name option fields in backquotes (`fps`, `animation`, `time_s`, `draco`, `threads`,
// `from_s`, `to_s`, `no_normals`, `max_size_bytes`; `frames` stands for mode kFrames) for the tool
// to map to its flags.
Result<BakeSkinReport> bake_skin(Document& doc, const BakeSkinOptions& options);

}  // namespace anim
