// Checks that a Track meets the invariants of libanim/track/track.h before anything samples it.
// Invariant: validate_track succeeding is exactly the precondition of sample_track, TrackCursor and
// the edits in retime.h.
#pragma once

#include "libanim/core/result.h"
#include "libanim/track/track.h"

namespace anim {

// Fails with kBadInput and a message naming the first offending key ("key 7: time 0.5 is not
// greater than the previous 0.5") when: width <= 0; there are no keys; a time is not finite or not
// greater than the one before; a quaternion track's width is not 4; values.size() is not
// key_count() * width (* 3 for CUBICSPLINE); or any value or tangent is not finite.
// Error::pointer is left empty: the caller knows where in the document the track came from.
Result<void> validate_track(const Track& track);

}  // namespace anim
