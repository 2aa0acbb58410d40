// anim-compress's operation: remove keyframes (and optionally quantise rotations and morph weights to
// 16 bits, morph weights to 8 where that holds the bound) so that what a viewer sees, every node's
// world position and a point `distance` away from it, stays within a world-space tolerance of the
// original at every instant.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "libanim/core/limits.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// Defaults, as fractions of the model's size (model_size in libanim/gltf/scene_io.h): the tolerance
// and the distance of the far point at which rotation error is measured (ozz-animation's and ACL's
// "virtual vertex").
inline constexpr double kDefaultCompressToleranceFraction = 1e-4;
inline constexpr double kDefaultCompressDistanceFraction = 0.1;

// Instants per second at which the result is checked against the original, besides every key time
// and the middle between neighbouring instants (the rate the error is measured at in docs/compress.md).
inline constexpr double kCompressCheckRateHz = 240;

struct CompressOptions {
  std::string animation;                      // name or index; empty: every animation
  std::optional<double> tolerance;            // world units (> 0); default: a fraction of the model's size
  std::optional<double> distance;             // world units (>= 0); default: a fraction of the model's size
  std::optional<double> angle_tolerance_deg;  // also bound every node's world rotation error (> 0)
  bool quantize = false;                      // rotations and morph weights as normalised shorts (weights: or bytes)
  // Where keys were removed, rotation keys stay at most kMaxKeyAngle_deg apart (slerp samples added),
  // so players that lerp quaternion components play within kPlayerAgreement_deg of the slerp
  // (docs/players.md); false lets kept keys be any angle apart (smaller, for slerping players).
  bool lerp_players = true;
  // Memory the check may keep of the original's world matrices between attempts (kMaxCompressCacheBytes
  // in libanim/core/limits.h); instants past it are recomputed on every attempt, with the same result.
  std::size_t cache_bytes = kMaxCompressCacheBytes;
};

struct CompressedAnimation {
  int index = -1;
  std::string name;
  std::size_t tracks_before = 0, tracks_after = 0;  // channels
  std::size_t keys_before = 0, keys_after = 0;      // over every sampler
  std::size_t bytes_before = 0, bytes_after = 0;    // animation_data_bytes (gltf/animation_io.h)
  double max_error = 0;     // world units: the largest transform_error over nodes and instants checked
  int max_error_node = -1;  // where and when it is
  std::string max_error_node_name;
  double max_error_time_s = 0;
  double max_angle_error_deg = 0;  // the largest world rotation error of a node
  double max_morph_error = 0;      // bound on the vertex displacement from changed morph weights,
  int max_morph_error_node = -1;   // at which node's mesh and when (-1: no weight changed)
  std::string max_morph_error_node_name;
  double max_morph_error_time_s = 0;
  bool morph_weights = false;  // the animation has morph-weight channels
  bool unchanged = false;      // no reduction held the bound: the animation is as it was
};

struct CompressReport {
  double model_size = 0;
  double tolerance = 0;
  double distance = 0;
  std::optional<double> angle_tolerance_deg;
  bool quantize = false;
  std::vector<CompressedAnimation> animations;
  double max_error = 0;           // over every animation
  std::vector<Warning> warnings;  // an animation left unchanged, a tolerance larger than the model
  // The sizes of the files, which the caller that reads and writes them fills in (anim-compress:
  // the input as read and the output as written); unset, the report leaves them out.
  std::optional<std::size_t> input_file_bytes, output_file_bytes;
};

// Compresses each selected animation. Per track, keys are removed greedily within a tolerance that
// the world-space tolerance is split into along the hierarchy (libanim/compress/world_error.h);
// the whole result is then sampled against the original (every key time, kCompressCheckRateHz, and
// the middles between) and the split is widened by bisection while the measured error stays
// within the tolerance, narrowed when it does not. Kept exactly: the first and last key time of
// the animation, STEP jumps, seams (keys closer than kSeamGapS). Constant tracks equal to the
// node's rest value within their tolerance are dropped; other constant tracks keep one key.
// Rotation intervals that replace several original ones are then kept at most kMaxKeyAngle_deg
// wide with slerp samples (options.lerp_players). Tracks of KHR_animation_pointer channels and
// unknown paths pass through unchanged.
// Errors: kUsage for a tolerance, distance or angle tolerance out of range, an unknown animation;
// kBadInput for malformed animation or node data.
Result<CompressReport> compress(Document& doc, const CompressOptions& options);

// The report as JSON (anim-compress --report): the settings, then per animation keys, channels and
// bytes before and after, and the largest errors measured with where and when; the file sizes when
// they are set.
std::string compress_report_json(const CompressReport& report);

}  // namespace anim
