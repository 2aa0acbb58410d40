// The project's BVH (Biovision Hierarchy) reader: HIERARCHY (ROOT, JOINT, End Site, OFFSET, CHANNELS
// in any order, position channels on any joint, several ROOTs) and MOTION (Frames:, Frame Time:, one
// line of values per frame) into an ImportedMotion.
// Invariants: every count is checked against the input's size and libanim/core/limits.h before it
// is allocated; numbers are C-locale decimals (exponents, -0, a leading +), never NaN or infinite;
// every error names the line ("line 12") in Error::pointer.
// Semantics (as three.js's BVHLoader plays a file): a joint's rotation is the product of its
// rotation channels in the file's order (R = R_first * R_second * R_third, angles in degrees, axes
// of the joint's own frame); a joint with position channels is at OFFSET + (Xposition, Yposition,
// Zposition), a missing component counting as 0. An End Site becomes a leaf joint named
// "<joint>_end" ("<joint>_end2" ... for further ones).
#pragma once

#include <cstdint>
#include <span>

#include "libanim/core/result.h"
#include "libanim/import/motion.h"

namespace anim {

// Whether the bytes look like BVH (their first word is HIERARCHY), for telling formats apart.
bool looks_like_bvh(std::span<const std::uint8_t> bytes);

// Parses a whole BVH file. kBadInput naming the line for malformed text (a truncated block, a
// channel count that the values of a frame line do not match, a non-number, NaN or infinity, a
// frame count that disagrees with the lines); kUnsupported for a file past the limits (more than
// kMaxImportJoints joints, nesting deeper than kMaxImportDepth, more than kMaxKeysPerTrack frames).
Result<ImportedMotion> parse_bvh(std::span<const std::uint8_t> bytes);

}  // namespace anim
