// Keyframe reduction of one track within a stated error, and the 16-bit normalised quantisation of
// its values: the per-track half of anim-compress. libanim/compress/world_error.h measures the result
// in world space; libanim/ops/compress.cpp shares the error budget along the hierarchy.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "libanim/track/track.h"

namespace anim {

// How the error between two values of a track is measured, in the units of its effect on the model.
enum class ValueMetric {
  kEuclidean,  // |a - b| * scale (translations, scales)
  kAngle,      // the angle between two rotations, radians, * scale
  kWeighted,   // sum_i |a_i - b_i| * weights[i] (morph weights: a bound on the vertex displacement)
};

struct ErrorMeasure {
  ValueMetric metric = ValueMetric::kEuclidean;
  double scale = 1;             // kEuclidean, kAngle: effect per unit of difference
  std::vector<double> weights;  // kWeighted: effect per unit of each component
};

// The error between two values of `width` floats (quaternions in glTF order x, y, z, w, any length).
double value_error(const ErrorMeasure& measure, const float* a, const float* b, int width);

// How output values are stored: float, or normalised integers (core glTF allows them for rotations
// and morph weights: signed or unsigned bytes and shorts).
enum class Quantization { kNone, kSigned16, kUnsigned16, kUnsigned8, kSigned8 };

// The quantisations the track's key values admit, narrowest first: {kUnsigned8, kUnsigned16} for
// weights in [0, 1], {kSigned8, kSigned16} for weights and rotations in [-1, 1] (a byte holds a
// rotation to about 0.5 degrees: enough for a bone whose reach is short), none otherwise (and for
// translations and scales). Which one a track gets is for reduce_narrowest: the fewest bytes within
// the tolerance.
std::vector<Quantization> quantizations_for(const Track& track, TrackPath path);

// The one quantiser, one rule per width: the normalised integer nearest to v * 32767 (kSigned16, v
// clamped to [-1, 1]), v * 65535 (kUnsigned16), v * 255 (kUnsigned8, v clamped to [0, 1]) or v * 127
// (kSigned8, v clamped to [-1, 1]), what
// the glTF writer stores; 0 for kNone.
std::int32_t quantized_code(float v, Quantization quantization);

// The value a reader decodes from quantized_code(v) (c / 32767, c / 65535, c / 255 or c / 127); v itself
// for kNone.
float quantize_value(float v, Quantization quantization);

// Bytes of one stored component: 4 for kNone (float), 2 for the shorts, 1 for the bytes.
std::size_t quantization_bytes(Quantization quantization);

// Gap between two keys below which both are kept as they are: a jump written as a pair of keys
// (anim-mix writes them 0.1 ms apart).
inline constexpr double kSeamGapS = 1e-3;

struct ReductionOptions {
  ErrorMeasure measure;
  double tolerance = 0;  // largest error allowed against the original at any instant of the track
  Quantization quantization = Quantization::kNone;
};

struct ReducedTrack {
  Track track;           // LINEAR or STEP with a subset of the original keys (CUBICSPLINE: see below)
  double max_error = 0;  // the largest error measured against the original (keys and mid-intervals)
  // How the values are to be stored (track.values already hold the decoded quantised values): the
  // quantisation asked for, or kNone when it alone would take over half the tolerance.
  Quantization quantization = Quantization::kNone;
};

// The fewest keys (greedily, from the first) that rebuild the track within options.tolerance at
// every original key and in the middle of every original interval (where slerp leaves the chord
// most), with values quantised as asked. Kept exactly: the first and last keys, both keys of a
// seam (closer than kSeamGapS), every STEP key whose value changes by more than the tolerance. A
// track that never leaves the tolerance around its first value becomes one key. CUBICSPLINE is
// sampled into a LINEAR track first (within a quarter of the tolerance) and reduced; when that is
// not smaller in bytes than the cubic original, the original comes back unchanged (error 0).
// Precondition: a valid track with at least one key.
ReducedTrack reduce_track(const Track& track, const ReductionOptions& options);

// Every key of the track, quantised as asked where that alone stays within half the tolerance (else
// as floats): what a track costs when it keeps a key time accessor shared with other tracks.
ReducedTrack quantize_track(const Track& track, const ReductionOptions& options);

// The track with only the keys `keep` (indices into its keys, increasing, the first and the last
// among them), quantised as reduce_track would; nothing when that misses the tolerance at some
// original key or mid-interval, or for CUBICSPLINE. How tracks that share key times keep sharing
// them: every one reduced onto one common subset.
std::optional<ReducedTrack> reduce_to_keys(const Track& track, const std::vector<std::size_t>& keep,
                                           const ReductionOptions& options);

// reduce_track with each of `quantizations` in turn (narrowest first; none: floats), the one with
// the fewest bytes winning (the narrower on a tie). Its `quantization` is what was stored, which
// reduce_to_keys then takes as options.quantization.
ReducedTrack reduce_narrowest(const Track& track, ReductionOptions options,
                              const std::vector<Quantization>& quantizations);

// A track prepared once for reductions at many tolerances (anim-compress tries several split
// factors per animation, and several shared key subsets per attempt): its reference values in the
// middle of each interval (LINEAR rotations) and its values as stored under each quantisation given,
// which every reduction would otherwise compute anew. Refers to `track`, which must outlive it.
class PreparedTrack {
 public:
  PreparedTrack(const Track& track, const std::vector<Quantization>& quantizations);
  const Track& track() const { return *track_; }
  const std::vector<float>& mids() const { return mids_; }
  // The values a reader decodes when they are stored under `quantization`: kNone (the track's own)
  // or one of those given at construction.
  const std::vector<float>& values(Quantization quantization) const;

 private:
  const Track* track_;
  std::vector<float> mids_;
  std::vector<std::pair<Quantization, std::vector<float>>> quantized_;
};

// reduce_narrowest and reduce_to_keys of a prepared track: the same results.
ReducedTrack reduce_narrowest(const PreparedTrack& track, ReductionOptions options,
                              const std::vector<Quantization>& quantizations);
std::optional<ReducedTrack> reduce_to_keys(const PreparedTrack& track, const std::vector<std::size_t>& keep,
                                           const ReductionOptions& options);

// Bytes a track's sampler stores: float times plus its values (quantization_bytes each).
std::size_t track_bytes(const Track& track, Quantization quantization);

}  // namespace anim
