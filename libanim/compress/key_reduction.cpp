// Greedy key reduction of one track against its original, with optional 16-bit quantisation.
#include "libanim/compress/key_reduction.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

#include "libanim/math/quat.h"

namespace anim {

double value_error(const ErrorMeasure& measure, const float* a, const float* b, int width) {
  switch (measure.metric) {
    case ValueMetric::kAngle: {
      return quat_angle_rad(a, b) * measure.scale;
    }
    case ValueMetric::kWeighted: {
      double sum = 0;
      for (int i = 0; i < width; ++i) {
        const double w = static_cast<std::size_t>(i) < measure.weights.size() ? measure.weights[i] : 0.0;
        sum += std::abs(static_cast<double>(a[i]) - b[i]) * w;
      }
      return sum;
    }
    case ValueMetric::kEuclidean:
      break;
  }
  double sum = 0;
  for (int i = 0; i < width; ++i) {
    const double d = static_cast<double>(a[i]) - b[i];
    sum += d * d;
  }
  return std::sqrt(sum) * measure.scale;
}

std::vector<Quantization> quantizations_for(const Track& track, TrackPath path) {
  if (path != TrackPath::kRotation && path != TrackPath::kWeights) return {};
  // Key values only: CUBICSPLINE tangents are never stored quantised (such a track is linearised).
  float lo = 0, hi = 0;
  for (std::size_t k = 0; k < track.key_count(); ++k)
    for (int c = 0; c < track.width; ++c) {
      lo = std::min(lo, track.key_value(k)[c]);
      hi = std::max(hi, track.key_value(k)[c]);
    }
  if (lo >= 0.0f && hi <= 1.0f && path == TrackPath::kWeights)
    return {Quantization::kUnsigned8, Quantization::kUnsigned16};
  if (lo >= -1.0f && hi <= 1.0f) return {Quantization::kSigned16};
  return {};
}

namespace {

// The largest code of a normalised integer of the quantisation (glTF's c / max rule); 0 for kNone.
double code_max(Quantization quantization) {
  switch (quantization) {
    case Quantization::kSigned16:
      return 32767.0;
    case Quantization::kUnsigned16:
      return 65535.0;
    case Quantization::kUnsigned8:
      return 255.0;
    case Quantization::kNone:
      break;
  }
  return 0.0;
}

}  // namespace

std::int32_t quantized_code(float v, Quantization quantization) {
  if (quantization == Quantization::kNone) return 0;
  const double lo = quantization == Quantization::kSigned16 ? -1.0 : 0.0;
  return static_cast<std::int32_t>(std::lround(std::clamp(static_cast<double>(v), lo, 1.0) * code_max(quantization)));
}

float quantize_value(float v, Quantization quantization) {
  // Decoded as glTF says (and as libanim/gltf/accessor.h reads): c / max.
  if (quantization == Quantization::kNone) return v;
  return static_cast<float>(quantized_code(v, quantization) / code_max(quantization));
}

std::size_t quantization_bytes(Quantization quantization) {
  switch (quantization) {
    case Quantization::kSigned16:
    case Quantization::kUnsigned16:
      return 2;
    case Quantization::kUnsigned8:
      return 1;
    case Quantization::kNone:
      break;
  }
  return 4;
}

std::size_t track_bytes(const Track& track, Quantization quantization) {
  return track.times.size() * 4 + track.values.size() * quantization_bytes(quantization);
}

namespace {

// Reduces a LINEAR or STEP track (no tangents) against itself as the reference.
class Reducer {
 public:
  Reducer(const Track& reference, const ReductionOptions& options, Quantization quantization)
      : ref_(reference), options_(options), width_(static_cast<std::size_t>(reference.width)) {
    const std::size_t n = ref_.key_count();
    candidate_.resize(ref_.values.size());
    for (std::size_t i = 0; i < ref_.values.size(); ++i) candidate_[i] = quantize_value(ref_.values[i], quantization);
    // Slerp leaves the chord between keys: the middle of every interval is checked too. Linear
    // vectors need no extra points (the difference of two piecewise-linear curves peaks at a key).
    if (ref_.kind == ValueKind::kQuaternion && ref_.interpolation == Interpolation::kLinear && n > 1) {
      mids_.resize((n - 1) * width_);
      for (std::size_t k = 0; k + 1 < n; ++k) sample_track(ref_, mid_time(k), std::span(&mids_[k * width_], width_));
    }
    forced_.assign(n, false);
    forced_.front() = true;
    forced_.back() = true;
    for (std::size_t k = 0; k + 1 < n; ++k)
      if (static_cast<double>(ref_.times[k + 1]) - ref_.times[k] < kSeamGapS) forced_[k] = forced_[k + 1] = true;
  }

  // The largest error of the candidate's own values at the keys and mid-intervals: what
  // quantisation alone costs (a turn near 180 degrees can even change the way slerp goes).
  double quantization_error() const {
    double worst = 0;
    std::vector<float>& value = scratch_;
    for (std::size_t k = 0; k < ref_.key_count(); ++k) {
      worst = std::max(worst, error_at_key(k, candidate(k)));
      if (k + 1 < ref_.key_count() && !mids_.empty()) {
        interpolate(k, k + 1, mid_time(k), value.data());
        worst = std::max(worst, error(&mids_[k * width_], value.data()));
      }
    }
    return worst;
  }

  // True when one key (the first) holds the whole track within the tolerance.
  bool constant() const {
    for (std::size_t k = 0; k < ref_.key_count(); ++k)
      if (error_at_key(k, candidate(0)) > options_.tolerance) return false;
    for (std::size_t k = 0; k + 1 < ref_.key_count() && !mids_.empty(); ++k)
      if (error(&mids_[k * width_], candidate(0)) > options_.tolerance) return false;
    return true;
  }

  // Whether keeping only `kept` (increasing, first and last included) stays within the tolerance.
  bool fits(const std::vector<std::size_t>& kept) const {
    for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
      if (ref_.interpolation == Interpolation::kStep) {
        for (std::size_t k = kept[i]; k < kept[i + 1]; ++k)
          if (error_at_key(k, candidate(kept[i])) > options_.tolerance) return false;
      } else if (!segment_fits(kept[i], kept[i + 1])) {
        return false;
      }
    }
    return ref_.interpolation != Interpolation::kStep ||
           error_at_key(kept.back(), candidate(kept.back())) <= options_.tolerance;
  }

  std::vector<std::size_t> keep() const {
    return ref_.interpolation == Interpolation::kStep ? keep_step() : keep_linear();
  }

  Track build(const std::vector<std::size_t>& kept) const {
    Track out;
    out.interpolation = ref_.interpolation;
    out.kind = ref_.kind;
    out.width = ref_.width;
    out.source = ref_.source;
    for (const std::size_t k : kept) {
      out.times.push_back(ref_.times[k]);
      out.values.insert(out.values.end(), candidate(k), candidate(k) + width_);
    }
    return out;
  }

 private:
  float mid_time(std::size_t k) const { return ref_.times[k] + 0.5f * (ref_.times[k + 1] - ref_.times[k]); }
  const float* candidate(std::size_t k) const { return &candidate_[k * width_]; }
  double error(const float* a, const float* b) const {
    return value_error(options_.measure, a, b, static_cast<int>(width_));
  }
  double error_at_key(std::size_t k, const float* value) const { return error(ref_.key_value(k), value); }

  void interpolate(std::size_t i, std::size_t j, float t, float* out) const {
    const float u = (t - ref_.times[i]) / (ref_.times[j] - ref_.times[i]);
    const float* a = candidate(i);
    const float* b = candidate(j);
    if (ref_.kind == ValueKind::kQuaternion) {
      slerp_shortest_xyzw(a, b, u, out);
      return;
    }
    for (std::size_t c = 0; c < width_; ++c) out[c] = a[c] + (b[c] - a[c]) * u;
  }

  // Whether one LINEAR segment from key i to key j rebuilds every key and mid-interval between.
  bool segment_fits(std::size_t i, std::size_t j) const {
    std::vector<float>& value = scratch_;
    for (std::size_t k = i; k <= j; ++k) {
      interpolate(i, j, ref_.times[k], value.data());
      if (error_at_key(k, value.data()) > options_.tolerance) return false;
      if (k < j && !mids_.empty()) {
        interpolate(i, j, mid_time(k), value.data());
        if (error(&mids_[k * width_], value.data()) > options_.tolerance) return false;
      }
    }
    return true;
  }

  std::vector<std::size_t> keep_linear() const {
    const std::size_t n = ref_.key_count();
    std::vector<std::size_t> kept{0};
    std::size_t i = 0;
    while (i + 1 < n) {
      std::size_t limit = i + 1;
      while (!forced_[limit]) ++limit;
      // The farthest key that still fits: doubling steps, then bisection between the last fit and
      // the first miss. Fit is not monotone in j in general; a missed longer fit only costs a key.
      std::size_t fit = i + 1, miss = limit + 1;
      for (std::size_t step = 1; fit < limit;) {
        const std::size_t j = std::min(limit, i + 2 * step);
        step *= 2;
        if (!segment_fits(i, j)) {
          miss = j;
          break;
        }
        fit = j;
      }
      while (miss - fit > 1) {
        const std::size_t j = fit + (miss - fit) / 2;
        if (segment_fits(i, j))
          fit = j;
        else
          miss = j;
      }
      kept.push_back(fit);
      i = fit;
    }
    return kept;
  }

  std::vector<std::size_t> keep_step() const {
    std::vector<std::size_t> kept{0};
    for (std::size_t k = 1; k < ref_.key_count(); ++k)
      if (forced_[k] || error_at_key(k, candidate(kept.back())) > options_.tolerance) kept.push_back(k);
    return kept;
  }

  const Track& ref_;
  const ReductionOptions& options_;
  std::size_t width_;
  std::vector<float> candidate_;  // the values as stored (quantised)
  std::vector<float> mids_;       // the reference in the middle of each interval (slerped rotations)
  std::vector<bool> forced_;
  mutable std::vector<float> scratch_ = std::vector<float>(width_);
};

// The largest error of `result` against `reference` at the reference's keys and mid-intervals.
double measured_error(const Track& reference, const Track& result, const ErrorMeasure& measure) {
  const std::size_t w = static_cast<std::size_t>(reference.width);
  std::vector<float> a(w), b(w);
  double worst = 0;
  const auto at = [&](float t) {
    sample_track(reference, t, a);
    sample_track(result, t, b);
    worst = std::max(worst, value_error(measure, a.data(), b.data(), reference.width));
  };
  for (std::size_t k = 0; k < reference.key_count(); ++k) {
    at(reference.times[k]);
    if (k + 1 < reference.key_count()) at(reference.times[k] + 0.5f * (reference.times[k + 1] - reference.times[k]));
  }
  return worst;
}

// A LINEAR track through the cubic one: per interval, the fewest of 1, 2, 4 ... 64 equal pieces
// whose chords stay within `tolerance` of the curve at their quarter points; nothing when 64 do not.
std::optional<Track> linearize_cubic(const Track& cubic, const ErrorMeasure& measure, double tolerance) {
  Track out;
  out.interpolation = Interpolation::kLinear;
  out.kind = cubic.kind;
  out.width = cubic.width;
  out.source = cubic.source;
  const std::size_t w = static_cast<std::size_t>(cubic.width);
  std::vector<float> a(w), mid(w), chord(w);
  Track piece;  // one chord, sampled as players sample LINEAR
  piece.kind = cubic.kind;
  piece.width = cubic.width;
  constexpr int kMaxPieces = 64;
  const auto time_at = [](float t0, float t1, int p, int pieces) {
    return t0 + (t1 - t0) * static_cast<float>(p) / static_cast<float>(pieces);
  };
  for (std::size_t k = 0; k + 1 < cubic.key_count(); ++k) {
    const float t0 = cubic.times[k], t1 = cubic.times[k + 1];
    int pieces = 1;
    for (bool fits = false; !fits; pieces *= 2) {
      if (pieces > kMaxPieces) return std::nullopt;
      fits = true;
      for (int p = 0; p < pieces && fits; ++p) {
        const float ta = time_at(t0, t1, p, pieces), tb = time_at(t0, t1, p + 1, pieces);
        piece.times = {ta, tb};
        piece.values.resize(2 * w);
        sample_track(cubic, ta, std::span(piece.values.data(), w));
        sample_track(cubic, tb, std::span(piece.values.data() + w, w));
        // Quarter points too: a symmetric S-curve meets its chord in the middle.
        for (const float u : {0.25f, 0.5f, 0.75f}) {
          const float tm = ta + u * (tb - ta);
          sample_track(cubic, tm, mid);
          sample_track(piece, tm, chord);
          fits = fits && value_error(measure, mid.data(), chord.data(), cubic.width) <= tolerance;
        }
      }
      if (fits) break;
    }
    for (int p = 0; p < pieces; ++p) {
      const float t = time_at(t0, t1, p, pieces);
      // Float rounding may not move t past the previous sample for very short intervals.
      if (!out.times.empty() && !(t > out.times.back())) continue;
      sample_track(cubic, t, a);
      out.times.push_back(t);
      out.values.insert(out.values.end(), a.begin(), a.end());
    }
  }
  sample_track(cubic, cubic.times.back(), a);
  out.times.push_back(cubic.times.back());
  out.values.insert(out.values.end(), a.begin(), a.end());
  return out;
}

// The quantisation asked for, unless it alone would use half the tolerance and leave too little
// for the reduction.
Quantization affordable_quantization(const Track& reference, const ReductionOptions& options) {
  if (options.quantization == Quantization::kNone) return Quantization::kNone;
  if (Reducer(reference, options, options.quantization).quantization_error() > 0.5 * options.tolerance)
    return Quantization::kNone;
  return options.quantization;
}

ReducedTrack reduce_linear_or_step(const Track& reference, const ReductionOptions& options) {
  const Quantization quantization = affordable_quantization(reference, options);
  const Reducer reducer(reference, options, quantization);
  ReducedTrack out;
  out.quantization = quantization;
  if (reducer.constant()) {
    out.track = reducer.build({0});
  } else {
    out.track = reducer.build(reducer.keep());
  }
  out.max_error = measured_error(reference, out.track, options.measure);
  return out;
}

}  // namespace

ReducedTrack quantize_track(const Track& track, const ReductionOptions& options) {
  ReducedTrack out;
  if (track.interpolation == Interpolation::kCubicSpline) {
    out.track = track;  // tangents are never stored quantised
    return out;
  }
  out.quantization = affordable_quantization(track, options);
  const Reducer reducer(track, options, out.quantization);
  std::vector<std::size_t> every(track.key_count());
  for (std::size_t k = 0; k < every.size(); ++k) every[k] = k;
  out.track = reducer.build(every);
  out.max_error = measured_error(track, out.track, options.measure);
  return out;
}

std::optional<ReducedTrack> reduce_to_keys(const Track& track, const std::vector<std::size_t>& keep,
                                           const ReductionOptions& options) {
  if (track.interpolation == Interpolation::kCubicSpline || keep.empty() || keep.front() != 0 ||
      keep.back() + 1 != track.key_count())
    return std::nullopt;
  ReducedTrack out;
  out.quantization = affordable_quantization(track, options);
  const Reducer reducer(track, options, out.quantization);
  if (!reducer.fits(keep)) return std::nullopt;
  out.track = reducer.build(keep);
  out.max_error = measured_error(track, out.track, options.measure);
  return out;
}

ReducedTrack reduce_track(const Track& track, const ReductionOptions& options) {
  if (track.interpolation != Interpolation::kCubicSpline) return reduce_linear_or_step(track, options);
  ReducedTrack unchanged;
  unchanged.track = track;
  const std::optional<Track> dense = linearize_cubic(track, options.measure, 0.25 * options.tolerance);
  if (!dense) return unchanged;
  ReductionOptions rest = options;
  rest.tolerance = 0.75 * options.tolerance;
  ReducedTrack linear = reduce_linear_or_step(*dense, rest);
  if (track_bytes(linear.track, linear.quantization) >= track_bytes(track, Quantization::kNone)) return unchanged;
  // Measured against the cubic original at the dense samples and their middles.
  linear.max_error =
      std::max(measured_error(*dense, linear.track, options.measure), measured_error(track, *dense, options.measure));
  return linear;
}

ReducedTrack reduce_narrowest(const Track& track, ReductionOptions options,
                              const std::vector<Quantization>& quantizations) {
  if (quantizations.empty()) {
    options.quantization = Quantization::kNone;
    return reduce_track(track, options);
  }
  std::optional<ReducedTrack> best;
  for (const Quantization q : quantizations) {
    options.quantization = q;
    ReducedTrack r = reduce_track(track, options);
    if (!best || track_bytes(r.track, r.quantization) < track_bytes(best->track, best->quantization))
      best = std::move(r);
  }
  return std::move(*best);
}

}  // namespace anim
