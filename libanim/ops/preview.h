// anim-preview's operation: pictures of an animation. Poses of one animation sampled at some instants,
// drawn as a contact sheet (one labelled cell per pose, in a grid) or as one onion-skin strip (poses
// side by side along the motion, fading from light to dark), encoded as PNG.
// Invariants of the result: one camera for every pose (an orthographic view framed on the union of
// every pose's screen bounds, glTF's +Y up), so cells are comparable; the same document and options
// always give the same bytes; the document is not changed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/progress.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/render/camera.h"
#include "libanim/render/image.h"

namespace anim {

// What each pose shows.
enum class PreviewDraw {
  kSkeleton,  // joints as dots (roots as squares, end joints as larger dots), bones as lines, on a ground grid
  kMesh,      // the meshes, skinned and morphed at the pose, flat-shaded and depth-tested
  kBoth,      // the skeleton drawn over the meshes
};

enum class PreviewLayout {
  kSheet,     // one cell per pose, `columns` to a row, each labelled with its time
  kStrip,     // every pose in one image of `width` x `height`, offset along the view's x axis
  kAnimated,  // an animated PNG (APNG): one `width` x `height` frame per pose, at `fps`, looping
};

// Bounds of what a preview may ask for (refused with a usage error naming the option).
inline constexpr int kMinPreviewCellPixels = 16;
inline constexpr int kMaxPreviewCellPixels = 4096;                      // a cell's width or height
inline constexpr std::size_t kMaxPreviewPixels = std::size_t{1} << 25;  // a whole sheet: 32 Mi pixels
inline constexpr int kMaxPreviewFrames = 1024;
inline constexpr int kDefaultPreviewFrames = 8;
// Vertices skinned over all poses (poses x vertices of every mesh): 2^31, as bake-skin's bound.
inline constexpr double kMaxPreviewVertexWork = 2147483648.0;
// A mesh encloses the rest of the scene when, on each axis, the rest's bounds stay this fraction of
// the mesh's extent inside its bounds on both sides (so the rest spans at most 60% of it).
inline constexpr float kPreviewEnclosingGap = 0.2f;

// The ground grid under the poses: lines every `step` over [x0, x1] x [z0, z1] at height y.
struct PreviewGround {
  float y = 0, x0 = 0, x1 = 0, z0 = 0, z1 = 0, step = 1;
  bool present = false;
};

// Where the poses are seen from: the camera of a cell and the ground drawn in it.
struct PreviewFraming {
  render::OrthoCamera camera;
  PreviewGround ground;
};

struct PreviewOptions {
  std::string animation;  // name or index; empty: the file's only animation (a file with none: the rest pose)
  // `frames` poses evenly spaced over the animation, its first and last instants included (default
  // kDefaultPreviewFrames; one pose of a file without animations); or the instants `times_s`.
  std::optional<int> frames;
  std::vector<double> times_s;
  // The span `frames` (or kAnimated's `fps`) samples: from `from_s` to `to_s` in seconds, each inside
  // the animation (left out: its start or end); not with `times_s`.
  std::optional<double> from_s, to_s;
  render::ViewKind view = render::ViewKind::kThreeQuarter;
  std::optional<glm::vec3> view_direction;  // from the subject towards the camera; replaces `view`
  // A cell of the sheet (kSheet) or the whole image (kStrip), in pixels (`size`: each
  // kMinPreviewCellPixels..kMaxPreviewCellPixels).
  int width = 256, height = 256;
  int columns = 4;  // cells per row (kSheet); fewer when there are fewer poses
  PreviewDraw draw = PreviewDraw::kBoth;
  // Nodes left out of the picture (their meshes and joints, and their descendants'): patterns as
  // node_matches takes them (a glob on names, or a node index). `only`, when given, draws only the
  // nodes it matches and their descendants. A pattern that matches no node is a usage error.
  std::vector<std::string> hide, only;
  PreviewLayout layout = PreviewLayout::kSheet;
  // kAnimated: frames per second shown (0.1..100); without `frames` or `times_s`, the poses are the
  // animation sampled at this rate (its first and last instants included).
  double fps = 15;
  // Draw with this framing instead of framing the poses (a report's `framing`: one pose redrawn
  // matches its cell; two files drawn alike compare). Its camera's cell size must equal `size`.
  std::optional<PreviewFraming> framing;
  ProgressFn progress;  // poses drawn so far
};

struct PreviewReport {
  render::Image image;            // the picture (opaque RGBA)
  std::vector<std::uint8_t> png;  // its PNG bytes
  std::vector<double> times_s;    // the instant of each pose (empty for the rest pose)
  int animation = -1;             // -1: the rest pose
  int columns = 1, rows = 1;      // the sheet's grid (1 x 1 for a strip or an animation)
  PreviewFraming framing;         // the camera of every cell (pixels within a cell) and its ground
  std::vector<int> joints;        // nodes drawn as joints: the skins' joints, or every node without skins
  // Per pose: each joint's world position, and where it is drawn in the image (pixels, cell and
  // strip offsets included).
  std::vector<std::vector<glm::vec3>> joint_world;
  std::vector<std::vector<glm::vec2>> joint_pixels;
  std::size_t triangles = 0;  // triangles of every mesh, per pose
  // Mesh nodes left out because each encloses the rest of the scene (a sky box: its bounds over every
  // pose hold the other meshes' and the skins' joints, with kPreviewEnclosingGap to spare on every
  // side). A node an `only` pattern names itself is never left out.
  std::vector<int> left_out;
  // kStrip: seen from the other side (the view turned 180 degrees about +Y) so that the poses run
  // left to right, along their travel or, in place, the way the subject faces (glTF's +Z).
  bool turned = false;
  // Said with -v: what of the materials is not drawn and why (a KTX2 or WebP image, a remote one, a
  // Draco primitive's quantised TEXCOORD_n); those primitives take their factor colour.
  std::vector<std::string> notes;
  std::vector<Warning> warnings;
};

// The pixel rectangle of cell `index` of a sheet (row-major, `columns` to a row).
render::Rect preview_cell(const PreviewOptions& options, int columns, std::size_t index);

// The preview of `doc`. Errors: kUsage for an unknown `animation` (or a missing one of several), a
// `size` outside its bounds or a sheet over kMaxPreviewPixels, `frames` outside 1..kMaxPreviewFrames,
// `frames` with `times_s`, `from_s`/`to_s` with `times_s`, outside the animation or not from before to, `fps` outside
// 0.1..100, a non-finite instant, more than kMaxPreviewFrames instants,
// `columns` outside 1..kMaxPreviewFrames, a zero or non-finite `view_direction`, more than kMaxPreviewVertexWork vertex
// updates (the estimate in the message), a `hide` or `only` pattern that matches no node, or patterns that leave
// nothing to draw; kBadInput for a mesh the skinning reads cannot take (see
// read_skinned_primitive), a joint or vertex index out of range; kUnsupported for a document with nothing to draw (no
// nodes). Warnings: instants outside the animation (drawn clamped), primitives that are not triangles (skipped),
// a texture image that is damaged, truncated or past the texture bounds (kMaxTextureSide, kMaxTexturePixels,
// kMaxTextureTotalPixels), or a texCoord the primitive has no TEXCOORD_n for (the factor colour drawn instead).
Result<PreviewReport> preview(const Document& doc, const PreviewOptions& options);

}  // namespace anim
