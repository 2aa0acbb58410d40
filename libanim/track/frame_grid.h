// Bounded key grids: how many keys a frame grid or an edit would write, checked against the stated
// limits of libanim/core/limits.h before anything is allocated or looped over.
// Invariant: every estimate is computed in double (no float-to-int conversion of a value an input or
// option controls), so an absurd request gives a huge or infinite estimate, never undefined behaviour.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "libanim/core/result.h"

namespace anim {

// Keys of the grid start + i / fps over a span of duration_s, plus the exact end key: at most
// floor(duration_s * fps) + 2. NaN or negative inputs give +infinity (refused by the checks below).
double grid_key_estimate(double duration_s, double fps);

// Whether an input span is too long for any frame grid of at least one key per second: then the
// input, not the requested rate, is what makes the work absurd (and the refusal is kUnsupported).
bool too_long_for_any_grid(double duration_s);

// A count or option value for a message: integers below 1e7 as digits ("4194304"), everything else
// with `digits` significant digits and a plain exponent ("2e9", "9e39", "1.5e-7"), "inf" or "nan".
std::string format_quantity(double x, int digits = 6);

// Refuses writing `keys_per_track` keys on a track when that is more than kMaxKeysPerTrack, or
// `total_keys` over every track the operation writes when that is more than kMaxTotalKeys.
// `request` says what asks for them ("--fps 1e9 over 2 s"); the message gives the estimate and the
// limit: "--fps 1e9 over 2 s would write 2e9 keys per track; at most 4194304 (kMaxKeysPerTrack)".
Result<void> check_key_budget(double keys_per_track, double total_keys, const std::string& request, ErrorCode code,
                              const std::string& pointer = {});

// The number of keys of the grid above (the estimate, as an integer) once check_key_budget accepts
// it for one track: the shared bound for every "frames of duration_s at fps" loop.
Result<std::size_t> bounded_grid_keys(double duration_s, double fps, const std::string& request, ErrorCode code,
                                      const std::string& pointer = {});

// The end rule of every frame grid: a grid time less than this fraction of a frame before the
// span's end is left out and the end itself is the last key, so no key lands a sliver before it
// (1 s at 30 fps has a frame at 30 * (1 / 30), which double rounding can put 1e-16 s short of 1).
// A thousandth of a frame is far above such rounding and far below any interval a player shows.
inline constexpr double kEndSnap_frames = 1e-3;

// The frame grid over [start_s, end_s] at `fps` (> 0): start_s + i / fps for i = 0, 1, ... while
// the time is more than kEndSnap_frames of a frame before end_s, then end_s itself, so the last key
// is the span's end. A span of zero length (or end_s < start_s) gives {start_s}. The caller bounds
// the count first (bounded_grid_keys): it is at most grid_key_estimate(end_s - start_s, fps).
// This is the one grid every fps option uses (anim-retime --fps, ik-solve --fps of a moving target,
// anim-mix --fps, bake-skin --frames, anim-preview --fps).
std::vector<double> frame_times(double start_s, double end_s, double fps);

// frame_times as glTF key times: each rounded to float, and a time that rounds to the one before it
// left out (only an fps beyond float resolution makes two round together), so the times are
// strictly increasing. The last is float(end_s) unless that equals float(start_s).
std::vector<float> frame_key_times(double start_s, double end_s, double fps);

// Rounds increasing times to float, leaving out each that rounds to the one kept before it: glTF
// key times strictly increasing (frame_key_times, and grids that merge other instants in).
std::vector<float> strictly_increasing_floats(const std::vector<double>& times);

// Refuses a time (seconds) that does not round to a finite float, since glTF key times are float32.
// `what` names it in the message ("--duration 1e39 s", "the end of part 2").
Result<void> check_float_time(double t_s, const std::string& what, ErrorCode code, const std::string& pointer = {});

}  // namespace anim
