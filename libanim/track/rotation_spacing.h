// Key spacing of rotation tracks for players that interpolate quaternion components linearly and
// then normalise (nlerp; Blender's glTF importer) where glTF specifies slerp (three.js).
// Invariants: only LINEAR quaternion tracks change; every added key is the track's own slerp
// sampled at the added key's float time, so a slerping player plays the same curve as before; the
// keys are made to lie on one hemisphere (each key's dot product with the one before >= 0), which a
// slerping player cannot tell apart (glTF's slerp takes the shortest path) but nlerp needs.
#pragma once

#include <cstddef>
#include <numbers>
#include <span>
#include <string>

#include "libanim/core/result.h"
#include "libanim/track/track.h"

namespace anim {

// The most that nlerp may turn away from slerp between two keys of a generated track.
inline constexpr double kPlayerAgreement_deg = 0.05;
// The widest rotation between neighbouring keys that keeps nlerp within kPlayerAgreement_deg of
// slerp: nlerp_max_deviation_rad(34 deg) = 0.0482 deg (34.41 deg gives exactly 0.05 deg; the
// margin covers key times rounded to float, which make the parts of an interval slightly unequal).
inline constexpr double kMaxKeyAngle_deg = 34.0;
inline constexpr double kMaxKeyAngle_rad = kMaxKeyAngle_deg * std::numbers::pi / 180.0;

// The largest rotation angle between nlerp and slerp over an interval whose keys are theta_rad
// apart (rotation angle, 0 <= theta < 2 pi), attained at two instants symmetric about the middle:
//   with u = sqrt(4 tan(theta / 4) / theta - 1):  2 atan(u) - (theta / 2) u / tan(theta / 4),
// about theta^3 / (144 sqrt 3) for small angles. Derivation in docs/players.md.
double nlerp_max_deviation_rad(double theta_rad);

// A span of track time (seconds) whose intervals may be spaced (see space_rotation_keys below).
struct TimeSpan {
  double start_s = 0;
  double end_s = 0;
};

// Keys space_rotation_keys would leave on the track (the same `within` semantics), for budgets.
std::size_t spaced_key_count(const Track& track, double max_key_angle_rad = kMaxKeyAngle_rad);

// Makes every interval of a LINEAR rotation track at most max_key_angle_rad wide by inserting
// ceil(angle / max) - 1 keys at equal time steps, each the track's slerp at its float time; an
// interval too short in float time for a key between its ends keeps what fits. Other tracks are
// left alone. Returns the keys added. Errors (kUsage, naming `request`): the result would pass
// kMaxKeysPerTrack. Precondition: the track is valid; max_key_angle_rad > 0.
Result<std::size_t> space_rotation_keys(Track& track, const std::string& request,
                                        double max_key_angle_rad = kMaxKeyAngle_rad);
// The same for the intervals that lie inside one of `within` (both key times in [start_s, end_s],
// compared as float key times): the seams an edit made, leaving the other intervals as they were.
Result<std::size_t> space_rotation_keys(Track& track, std::span<const TimeSpan> within, const std::string& request,
                                        double max_key_angle_rad = kMaxKeyAngle_rad);

// Spaces every LINEAR rotation track of the clip that channels bind to a rotation; returns the keys
// added over the clip.
Result<std::size_t> space_rotation_keys(Clip& clip, const std::string& request,
                                        double max_key_angle_rad = kMaxKeyAngle_rad);

}  // namespace anim
