// The paper's two ways to turn a track into a cycle: mirroring its keys in time (play forward, then
// back) and adding closing keys that bring it from its last key back to its first.
// Invariants: both take a valid track and leave it valid; D (end_s) is the end of the whole clip,
// at or after the track's last key, so that tracks shorter than the clip keep holding their last
// value up to D as glTF plays them; new key times are computed in double and rounded to float once.
#pragma once

#include "libanim/track/track.h"

namespace anim {

// Appends the keys in reverse order, reflected about D: a key at t gets a copy at 2D - t, so the
// track sampled at D + x equals the original at D - x. A key exactly at D is not doubled.
// LINEAR and CUBICSPLINE keep their values (CUBICSPLINE tangents change sign and swap in/out, the
// derivative of a reversed curve); STEP keys carry the value of the step before them, since a step
// reversed in time changes at the other end of its interval (the value at exactly D stays the
// original's and the reflected step starts one float step after D). A one-key track is unchanged.
// Precondition: track valid, end_s >= track.end_s(), finite, and 2 * end_s - track.start_s() within
// float range (check_float_time, frame_grid.h), since reflected times are float32 key times.
void mirror_time(Track& track, float end_s);

// Adds closing keys so the track returns from its last value to its first over close_s seconds
// after D: a key holding the last value at D (when the track ends before D), and a key at
// D + close_s with the first key's value. LINEAR blends (slerp for rotations) back, STEP jumps
// back at D + close_s, CUBICSPLINE leaves the last key with its in-tangent continued and arrives
// with the first key's out-tangent, so the loop is smooth across the wrap. Rotations arrive on the
// hemisphere of the last key. A one-key track is unchanged (it is already closed).
// Precondition: track valid, end_s >= track.end_s(), close_s > 0, all finite, and end_s + close_s
// within float range (check_float_time, frame_grid.h).
void close_cycle(Track& track, float end_s, double close_s);

}  // namespace anim
