// Joining tracks end to end in time (concatenation) and merging their keys on one timeline
// (interleaving), the paper's two ways to put tracks together.
// Invariants: inputs are valid tracks (see track.h) of one width and kind; results are valid tracks;
// key times are computed in double and rounded to float once; quaternion keys taken from different
// tracks are sign-aligned with the key before them (q and -q are one rotation), so CUBICSPLINE
// curves do not swing through zero.
#pragma once

#include <optional>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/track/track.h"

namespace anim {

// STEP < LINEAR < CUBICSPLINE: the one that can hold both. Tracks of different interpolation are
// converted to it before they are joined.
Interpolation common_interpolation(Interpolation a, Interpolation b);

// Rewrites the track in `target` interpolation without changing its curve, where `target` is at
// least as general as the track's (see common_interpolation):
// - STEP -> LINEAR or CUBICSPLINE: each change of value gets a second key one float step before it
//   holding the previous value, so the curve differs from the step only inside that float step;
// - LINEAR -> CUBICSPLINE: tangents are the slopes of the neighbouring segments, which gives the
//   same curve for vectors; rotations become normalised Hermite curves through the same keys, which
//   differ from slerp by a small fraction of the angle between two keys.
// Precondition: the track is valid and `target` == common_interpolation(track.interpolation, target).
void convert_interpolation(Track& track, Interpolation target);

// One part of a concatenated track: `track`'s keys shifted by shift_s, played over the result-time
// span [start_s, end_s]; or, with no track, the value held from the part before (the initial value
// for the first parts) over that span.
struct TrackPiece {
  const Track* track = nullptr;
  double shift_s = 0.0;
  double start_s = 0.0;
  double end_s = 0.0;
};

// Joins the pieces in order (their spans increasing, each start >= the previous end). Inside a span
// the result equals the piece's track (glTF holds before its first key and after its last), or the
// held value. Between spans (a gap) the curve goes from the last value of one piece to the first of
// the next by the result's interpolation (LINEAR blends, STEP holds, CUBICSPLINE eases with zero
// tangents). Where a span starts exactly where the previous ended and the two values differ, the
// later piece wins at that time and the earlier one keeps its value up to one float step before it;
// equal values at such a seam become one key. Interior keys that repeat a constant value are dropped.
// `initial` is the value held before any piece has a track (the rest pose), `width` floats.
// Precondition: at least one piece has a track; all tracks valid, of `width` and `kind`.
Track concat_tracks(const std::vector<TrackPiece>& pieces, const std::vector<float>& initial, ValueKind kind);

// Which key stays when two interleaved tracks have a key at the same time.
enum class Prefer { kLater, kFirst };

// The keys of all tracks on one timeline (no shift), ordered by time; keys at equal times keep the
// one of the later track (or of the first, with Prefer::kFirst). CUBICSPLINE keys keep their own
// tangents. Precondition: at least one track; all valid, of one width and kind.
Track interleave_tracks(const std::vector<const Track*>& tracks, Prefer prefer);

// A one-key track holding `value` (width value.size()) at time_s.
Track constant_track(const std::vector<float>& value, float time_s, ValueKind kind);

}  // namespace anim
