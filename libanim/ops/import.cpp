// anim-import's operation: format detection, the units rule, and the one ImportedMotion -> glTF step.
#include "libanim/ops/import.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_insert.h"
#include "libanim/import/bvh.h"
#include "libanim/ops/common.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/retime.h"
#include "libanim/track/track.h"

namespace anim {
namespace {

Result<void> check_options(const ImportOptions& options) {
  if (options.fps && !(std::isfinite(*options.fps) && *options.fps > 0))
    return usage_error("`fps` must be a positive number, not " + format_quantity(*options.fps));
  if (options.scale && !(std::isfinite(*options.scale) && *options.scale > 0))
    return usage_error("`scale` must be a positive number, not " + format_quantity(*options.scale));
  return {};
}

bool starts_with(std::span<const std::uint8_t> bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() &&
         std::string_view(reinterpret_cast<const char*>(bytes.data()), prefix.size()) == prefix;
}

// The format's reader, or why there is none.
Result<ImportedMotion> read_motion(std::span<const std::uint8_t> bytes, ImportReport& report) {
  if (looks_like_bvh(bytes)) {
    report.format = "BVH";
    return parse_bvh(bytes);
  }
  if (bytes.empty()) return bad_input_error("empty input: expected a BVH file (HIERARCHY ...)");
  return unsupported_error(
      "not a BVH, FBX or Collada file (it does not start with HIERARCHY, Kaydara FBX Binary, ; FBX or <COLLADA): "
      "anim-import reads those");
}

// FBX (binary or ASCII) or Collada, told by the first bytes.
std::optional<SceneFormat> scene_format(std::span<const std::uint8_t> bytes) {
  if (starts_with(bytes, "Kaydara FBX Binary") || starts_with(bytes, "; FBX")) return SceneFormat::kFbx;
  const std::string_view head(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 1024));
  if (head.find("<COLLADA") != std::string_view::npos) return SceneFormat::kCollada;
  return std::nullopt;
}

Result<ImportReport> import_scene(Document& doc, std::span<const std::uint8_t> bytes, SceneFormat format,
                                  const ImportOptions& options) {
  ImportReport report;
  report.format = format == SceneFormat::kFbx ? "FBX" : "Collada";
  if (!options.read_scene) return unsupported_error(report.format + " is read by anim-import only (no scene reader)");
  ANIM_TRY_ASSIGN(ImportedScene scene, options.read_scene(bytes, format));
  ANIM_TRY(scene_to_document(doc, std::move(scene), options, report));
  return report;
}

// Key times k * frame_time_s as floats, strictly increasing.
Result<std::vector<float>> file_key_times(const ImportedMotion& motion) {
  std::vector<float> times(motion.frames);
  for (std::size_t k = 0; k < motion.frames; ++k) {
    times[k] = static_cast<float>(static_cast<double>(k) * motion.frame_time_s);
    if (k > 0 && !(times[k] > times[k - 1]))
      return bad_input_error("Frame Time: " + format_quantity(motion.frame_time_s, 9) +
                             " s is too short for float key times at frame " + std::to_string(k));
  }
  return times;
}

Json node_json(const ImportedJoint& joint, double scale) {
  Json node = {{"name", joint.name}};
  const glm::dvec3 t = joint.offset * scale;
  if (t != glm::dvec3(0.0)) node["translation"] = Json::array({t.x, t.y, t.z});
  return node;
}

void add_nodes(Document& doc, const ImportedMotion& motion, double scale) {
  Json nodes = Json::array();
  std::vector<int> parents;
  for (const ImportedJoint& joint : motion.joints) {
    nodes.push_back(node_json(joint, scale));
    parents.push_back(joint.parent);
  }
  Json roots = link_children(nodes, parents);
  doc.json["scene"] = 0;
  doc.json["scenes"] = Json::array({{{"nodes", std::move(roots)}}});
  doc.json["nodes"] = std::move(nodes);
}

// Every length times `scale` must stay a float (glTF's node translations and keys are float32).
Result<void> check_scaled_lengths(const ImportedMotion& motion, double scale) {
  double largest = 0;
  for (const ImportedJoint& joint : motion.joints)
    for (int c = 0; c < 3; ++c) largest = std::max(largest, std::fabs(joint.offset[c]));
  for (const std::vector<float>& t : motion.translations)
    for (const float v : t) largest = std::max(largest, static_cast<double>(std::fabs(v)));
  if (largest * scale <= static_cast<double>(std::numeric_limits<float>::max())) return {};
  return bad_input_error("a length of " + format_quantity(largest) + " times `scale` " + format_quantity(scale) +
                         " leaves float range");
}

}  // namespace

Result<std::size_t> motion_to_document(Document& doc, ImportedMotion&& motion, double scale, const std::string& name,
                                       std::optional<double> fps) {
  ANIM_TRY_ASSIGN(const std::vector<float> times, file_key_times(motion));
  doc.json = Json::object();
  doc.json["asset"] = {{"version", "2.0"}, {"generator", "anim-tools anim-import"}};
  add_nodes(doc, motion, scale);
  Clip clip;
  clip.name = name;
  const auto add = [&](std::size_t joint, Track track, TrackPath path) {
    clip.channels.push_back({static_cast<int>(clip.tracks.size()), static_cast<int>(joint), path, -1});
    clip.tracks.push_back(std::move(track));
  };
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    if (j < motion.rotations.size() && !motion.rotations[j].empty())
      add(j, linear_track(times, ValueKind::kQuaternion, 4, std::move(motion.rotations[j])), TrackPath::kRotation);
    if (j < motion.translations.size() && !motion.translations[j].empty()) {
      std::vector<float> values = std::move(motion.translations[j]);
      for (float& v : values) v = static_cast<float>(v * scale);
      add(j, linear_track(times, ValueKind::kVector, 3, std::move(values)), TrackPath::kTranslation);
    }
  }
  if (fps) ANIM_TRY(resample(clip, *fps));
  const std::size_t keys = clip.tracks.empty() ? 0 : clip.tracks.front().key_count();
  append_clip(doc, clip);
  return keys;
}

LengthUnit guess_length_unit(double height) {
  static constexpr LengthUnit kUnits[] = {
      {"centimetres", 0.01}, {"inches", 0.0254}, {"the CMU database's units", 0.0254 / 0.45}, {"millimetres", 0.001}};
  constexpr double kPersonM = 1.7;
  LengthUnit best = kUnits[0];
  for (const LengthUnit& unit : kUnits)
    if (std::abs(std::log(height * unit.metres / kPersonM)) < std::abs(std::log(height * best.metres / kPersonM)))
      best = unit;
  return best;
}

Result<ImportReport> import_motion(Document& doc, std::span<const std::uint8_t> bytes, const ImportOptions& options) {
  ANIM_TRY(check_options(options));
  if (const std::optional<SceneFormat> format = scene_format(bytes)) return import_scene(doc, bytes, *format, options);
  ImportReport report;
  ANIM_TRY_ASSIGN(ImportedMotion motion, read_motion(bytes, report));
  report.joints = motion.joints.size();
  report.frames = motion.frames;
  report.frame_time_s = motion.frame_time_s;
  report.height = rest_height(motion);
  report.scale = options.scale.value_or(1.0);
  if (!options.scale && report.height > kCentimetreHeight) {
    const LengthUnit unit = guess_length_unit(report.height);
    report.scale = unit.metres;
    report.warnings.push_back(
        make_warning("the skeleton is " + format_quantity(report.height, 4) + " units tall: taken as " + unit.name +
                     " (`scale` " + format_quantity(unit.metres, 6) + "); give `scale` 1 to keep the file's units"));
  }
  const std::string name = !options.name.empty()          ? options.name
                           : !options.source_name.empty() ? options.source_name
                                                          : std::string("motion");
  ANIM_TRY(check_scaled_lengths(motion, report.scale));
  ANIM_TRY_ASSIGN(report.keys, motion_to_document(doc, std::move(motion), report.scale, name, options.fps));
  write_play_info(doc, 0, options.play);
  return report;
}

}  // namespace anim
