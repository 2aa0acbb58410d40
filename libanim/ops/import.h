// anim-import's operation: a motion or scene file of another format (BVH; FBX and Collada through a
// scene reader) into a new glTF document holding the skeleton as nodes and the motion as animations
// (and, from a scene, its skinned meshes, materials and textures).
// Invariants: the document is built through the glTF layer (nodes as JSON, keys through
// append_clip), so its bytes are made by gltf/ alone; lengths are in metres after the units rule.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/play_info.h"
#include "libanim/import/motion.h"
#include "libanim/import/scene.h"

namespace anim {

// A skeleton taller than this, in a format whose units say nothing (BVH), is not taken as metres:
// guess_length_unit names the unit it is taken in.
inline constexpr double kCentimetreHeight = 10.0;

// A length unit a BVH file may be in, with its size in metres.
struct LengthUnit {
  const char* name;
  double metres;
};

// The unit, among centimetres, inches, the CMU database's (1/0.45 inch: its BVH conversions, a
// person some 30 units tall) and millimetres, that makes `height` (in the file's units, over
// kCentimetreHeight) nearest a person's 1.7 m on a log scale: 10-45 units CMU's, 45-107 inches,
// 107-538 centimetres, above that millimetres. A guess, said on stderr with how to override it.
LengthUnit guess_length_unit(double height);

// Reads a scene file (FBX, Collada) into plain data: read_assimp_scene (libanim/import/assimp_scene.h),
// which only anim-import links, so that this op does not pull assimp into every tool.
using SceneReader = std::function<Result<ImportedScene>(std::span<const std::uint8_t>, SceneFormat)>;

struct ImportOptions {
  std::string name;             // the animation's name; empty: `source_name`, else "motion"
  std::string source_name;      // what the input is called (its file name without extension)
  std::optional<double> fps;    // resample onto start + i / fps; unset: keys at the file's frames
  std::optional<double> scale;  // length factor (> 0); unset: 1, or guess_length_unit's past kCentimetreHeight
  PlayInfo play;                // how a player plays the take: an action (weight 4) unless asked
  SceneReader read_scene;       // unset: FBX and Collada are refused (kUnsupported)
  UriReader read_uri;           // a scene's external textures (paths inside the asset's folder); unset: left out
};

struct ImportReport {
  std::vector<Warning> warnings;  // the units rule's choice
  std::string format;             // "BVH", "FBX", "Collada"
  std::size_t joints = 0;         // nodes made, End Sites included (a scene: every node)
  std::size_t meshes = 0;         // a scene's meshes, skinned ones included
  std::size_t skins = 0;
  std::size_t animations = 0;
  std::size_t frames = 0;  // the file's frames (a scene: the most keys of one track)
  std::size_t keys = 0;    // keys per track written (a scene: the most)
  double frame_time_s = 0;
  double height = 0;  // rest_height in the file's units
  double scale = 1;   // the factor applied
};

// Builds `doc` (empty on entry) from the bytes of a motion file, its format told by the bytes.
// Errors: kUsage for `fps` or `scale` not positive and finite; the format's parse errors (kBadInput
// with "line N" as the pointer for BVH); kUnsupported for a format anim-import does not read (FBX
// and Collada without `read_scene`).
Result<ImportReport> import_motion(Document& doc, std::span<const std::uint8_t> bytes, const ImportOptions& options);

// The document of any importer's result: node j is joint j (roots in the one scene), translations
// scaled by `scale`; one LINEAR animation `name` with a rotation track per rotating joint and a
// translation track per moving one, keys at k * frame_time_s or, with `fps`, resampled.
// Consumes the motion's keys. Returns the keys per track.
Result<std::size_t> motion_to_document(Document& doc, ImportedMotion&& motion, double scale, const std::string& name,
                                       std::optional<double> fps);

// The document of a scene reader's result (already in metres and glTF's axes; lengths times
// `options.scale` when given): node i is scene node i, then a root node per skinned mesh (with its
// skin); one LINEAR animation per scene animation (its name kept; unnamed: `name`, `source_name` or
// "animation"), resampled with `fps`; materials as pbrMetallicRoughness base colours (metallic 0),
// images in the buffer. Fills the report's counts and warnings.
Result<void> scene_to_document(Document& doc, ImportedScene&& scene, const ImportOptions& options,
                               ImportReport& report);

}  // namespace anim
