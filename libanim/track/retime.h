// Clip-level time edits (scale, shift, set duration, resample, trim); the document-level tools call these.
// Invariants: every edit takes valid tracks (see track.h) and leaves them valid, except where a
// precondition says otherwise; STEP tracks stay STEP and their values are never blended; key times
// are computed in double and rounded to float once; channels, names and Track::source are kept.
#pragma once

#include "libanim/core/result.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/track.h"

namespace anim {

// Maps every key time t to t * k, pivot at time 0: a clip starting at 1 s with k = 2 starts at
// 2 s, so the hold before the first key scales too. CUBICSPLINE tangents are derivatives per
// second, so they are divided by k and the curve keeps its shape. Precondition: k > 0, finite.
// Keys closer together than float precision at the new times may merge; validate if k is extreme.
void scale_time(Track& track, double k);
void scale_time(Clip& clip, double k);

// Maps every key time t to t + d. The result may have negative times, which glTF forbids: the
// caller rejects them (clip.start_s() + d < 0). Keys closer together than float precision at the
// new times may merge; validate if |d| is large against the times.
void shift_time(Track& track, double d);
void shift_time(Clip& clip, double d);

// Scales the clip (pivot 0, as scale_time) so that end_s() - start_s() == duration_s, up to float
// rounding of the key times. Errors: kUsage when duration_s is not positive and finite or the
// scaled times overflow float; kUnsupported when the clip has zero duration (nothing to scale).
Result<void> set_duration(Clip& clip, double duration_s);

// Largest difference between a resampled curve and the original over the resampled range:
// the largest absolute component difference for vector tracks (in the track's units), and the
// rotation angle between the two rotations for quaternion tracks.
struct ResampleError {
  double max_vector_error = 0.0;
  double max_rotation_error_rad = 0.0;
};

// Replaces the keys by keys at start_s + i / fps (computed in double, not accumulated) plus exactly
// end_s as the last key; a grid point within 1/1000 frame of end_s gives way to end_s. Values are
// the original curve's samples there. LINEAR and CUBICSPLINE become LINEAR, STEP stays STEP (its
// changes then move to the next grid key). The error is measured at every original key time and
// at 8 points inside every new interval, within [start_s, end_s].
// Preconditions: fps > 0; start_s <= end_s; all finite; the track valid; the grid within
// kMaxKeysPerTrack (grid_key_estimate(end_s - start_s, fps), libanim/track/frame_grid.h).
ResampleError resample(Track& track, double fps, double start_s, double end_s);
// Keys per track that resample(clip, fps) writes at most: the grid over the clip's span.
double resample_key_estimate(const Clip& clip, double fps);
// Resamples every track over [clip.start_s(), clip.end_s()], so that all tracks share one grid;
// returns the largest error over the tracks. Errors, before any work: the grid past
// kMaxKeysPerTrack per track or kMaxTotalKeys over the clip (kUsage; kUnsupported when the clip is
// too long for any grid of one key per second). Precondition: fps > 0 and finite; tracks valid.
Result<ResampleError> resample(Clip& clip, double fps);

// Keeps the part [from_s, to_s] of every track, then shifts it so that from_s becomes time 0.
// Keys are added at from_s and to_s where they are not keys already, so the kept curve is the same
// (for CUBICSPLINE the new keys get the curve's derivative as tangents; the kept keys keep theirs,
// which are per second and so need no rescaling for the shorter interval; where a boundary falls
// in a hold, the neighbour's facing tangent is zeroed so the hold stays flat). A quaternion
// CUBICSPLINE boundary key is stored normalised, as glTF requires, with the normalised curve's
// derivative, so there the curve matches to first order rather than exactly. A track that is
// constant over the range (one key, all keys <= from_s, or all keys >= to_s) becomes one key at
// time 0 holding that value; if every track is, the result has zero duration.
// Errors (kUsage): from_s or to_s not finite; from_s >= to_s; the range not inside
// [clip.start_s(), clip.end_s()]. The bounds are rounded to float, the precision of the key times.
Result<void> trim(Clip& clip, double from_s, double to_s);

}  // namespace anim
