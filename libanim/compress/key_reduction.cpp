// Greedy key reduction of one track against its original, with optional 16-bit quantisation.
#include "libanim/compress/key_reduction.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <span>
#include <utility>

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
  if (lo >= -1.0f && hi <= 1.0f) return {Quantization::kSigned8, Quantization::kSigned16};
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
    case Quantization::kSigned8:
      return 127.0;
    case Quantization::kNone:
      break;
  }
  return 0.0;
}

}  // namespace

std::int32_t quantized_code(float v, Quantization quantization) {
  if (quantization == Quantization::kNone) return 0;
  const double lo = quantization == Quantization::kSigned16 || quantization == Quantization::kSigned8 ? -1.0 : 0.0;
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
    case Quantization::kSigned8:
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

// The rotation r = conj(a) b of two quaternions (x, y, z, w, any length) as the length of its vector
// part and the magnitude of its scalar part: the angle between a and b is 2 atan2 of the two.
std::pair<double, double> rotation_between(const float* a, const float* b) {
  const double aw = a[3], ax = a[0], ay = a[1], az = a[2];
  const double bw = b[3], bx = b[0], by = b[1], bz = b[2];
  const double vx = aw * bx - bw * ax - (ay * bz - az * by);
  const double vy = aw * by - bw * ay - (az * bx - ax * bz);
  const double vz = aw * bz - bw * az - (ax * by - ay * bx);
  return {std::sqrt(vx * vx + vy * vy + vz * vz), std::abs(aw * bw + ax * bx + ay * by + az * bz)};
}

// Whether value_error(measure, a, b, width) > tolerance, with the same answer: rotations are compared
// without the atan2 where the answer is clear. The angle is 2 atan2(|v|, |w|) of r = conj(a) b, so
// it exceeds the limit L exactly when |v| > tan(L / 2) |w|; within a relative 1e-9 of that boundary
// (far wider than the rounding of either form) the exact error decides.
class ToleranceTest {
 public:
  ToleranceTest(const ErrorMeasure& measure, double tolerance, int width)
      : measure_(measure), tolerance_(tolerance), width_(width) {
    const double limit = measure.scale > 0 ? tolerance / measure.scale : 0.0;
    if (measure.metric == ValueMetric::kAngle && width == 4 && limit > 0 && limit < 3.0)
      tan_half_ = std::tan(0.5 * limit);
  }

  bool exceeds(const float* a, const float* b) const {
    if (tan_half_ > 0) {
      const auto [v, w] = rotation_between(a, b);
      const double bound = tan_half_ * w;
      constexpr double kMargin = 1e-9;
      if (v > bound * (1 + kMargin) && v > 0) return true;
      if (v < bound * (1 - kMargin)) return false;
    }
    return value_error(measure_, a, b, width_) > tolerance_;
  }

 private:
  const ErrorMeasure& measure_;
  double tolerance_;
  int width_;
  double tan_half_ = 0;  // tan(limit / 2) where the fast test applies, else 0
};

// Reduces a LINEAR or STEP track (no tangents) against itself as the reference.
class Reducer {
 public:
  Reducer(const PreparedTrack& reference, const ReductionOptions& options, Quantization quantization)
      : ref_(reference.track()),
        options_(options),
        width_(static_cast<std::size_t>(ref_.width)),
        candidate_(reference.values(quantization)),
        mids_(reference.mids()),
        test_(options.measure, options.tolerance, ref_.width) {
    const std::size_t n = ref_.key_count();
    forced_.assign(n, false);
    forced_.front() = true;
    forced_.back() = true;
    for (std::size_t k = 0; k + 1 < n; ++k)
      if (static_cast<double>(ref_.times[k + 1]) - ref_.times[k] < kSeamGapS) forced_[k] = forced_[k + 1] = true;
  }

  // Whether the candidate's own values at the keys or mid-intervals are off by more than `limit`:
  // what quantisation alone costs (a turn near 180 degrees can even change the way slerp goes).
  bool quantization_exceeds(double limit) const {
    const ToleranceTest test(options_.measure, limit, static_cast<int>(width_));
    std::vector<float>& value = scratch_;
    for (std::size_t k = 0; k < ref_.key_count(); ++k) {
      if (test.exceeds(ref_.key_value(k), candidate(k))) return true;
      if (k + 1 < ref_.key_count() && !mids_.empty()) {
        interpolate(k, k + 1, mid_time(k), value.data());
        if (test.exceeds(&mids_[k * width_], value.data())) return true;
      }
    }
    return false;
  }

  // True when one key (the first) holds the whole track within the tolerance.
  bool constant() const {
    for (std::size_t k = 0; k < ref_.key_count(); ++k)
      if (exceeds_at_key(k, candidate(0))) return false;
    for (std::size_t k = 0; k + 1 < ref_.key_count() && !mids_.empty(); ++k)
      if (test_.exceeds(&mids_[k * width_], candidate(0))) return false;
    return true;
  }

  // Whether keeping only `kept` (increasing, first and last included) stays within the tolerance.
  bool fits(const std::vector<std::size_t>& kept) const {
    for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
      if (ref_.interpolation == Interpolation::kStep) {
        for (std::size_t k = kept[i]; k < kept[i + 1]; ++k)
          if (exceeds_at_key(k, candidate(kept[i]))) return false;
      } else if (!segment_fits(kept[i], kept[i + 1])) {
        return false;
      }
    }
    return ref_.interpolation != Interpolation::kStep || !exceeds_at_key(kept.back(), candidate(kept.back()));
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
  bool exceeds_at_key(std::size_t k, const float* value) const { return test_.exceeds(ref_.key_value(k), value); }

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
      if (exceeds_at_key(k, value.data())) return false;
      if (k < j && !mids_.empty()) {
        interpolate(i, j, mid_time(k), value.data());
        if (test_.exceeds(&mids_[k * width_], value.data())) return false;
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
      if (forced_[k] || exceeds_at_key(k, candidate(kept.back()))) kept.push_back(k);
    return kept;
  }

  const Track& ref_;
  const ReductionOptions& options_;
  std::size_t width_;
  const std::vector<float>& candidate_;  // the values as stored (quantised)
  const std::vector<float>& mids_;       // the reference in the middle of each interval (slerped rotations)
  std::vector<bool> forced_;
  ToleranceTest test_;
  mutable std::vector<float> scratch_ = std::vector<float>(width_);
};

// The largest error of `result` against `reference` at the reference's keys and mid-intervals.
// Rotations: the angle 2 atan2(|v|, |w|) grows with |v| / |w|, so the worst instant is found by that
// ratio and only its angle is computed.
double measured_error(const Track& reference, const Track& result, const ErrorMeasure& measure) {
  const std::size_t w = static_cast<std::size_t>(reference.width);
  std::vector<float> a(w), b(w), worst_a(w), worst_b(w);
  const bool angle = measure.metric == ValueMetric::kAngle && w == 4;
  double worst = 0, worst_v = 0, worst_w = 1;
  TrackCursor ref_cursor(reference), result_cursor(result);
  const auto at = [&](float t) {
    ref_cursor.sample(t, a);
    result_cursor.sample(t, b);
    if (!angle) {
      worst = std::max(worst, value_error(measure, a.data(), b.data(), reference.width));
      return;
    }
    const auto [v, cos_part] = rotation_between(a.data(), b.data());
    if (v * worst_w > worst_v * cos_part) {
      worst_v = v;
      worst_w = cos_part;
      worst_a = a;
      worst_b = b;
    }
  };
  for (std::size_t k = 0; k < reference.key_count(); ++k) {
    at(reference.times[k]);
    if (k + 1 < reference.key_count()) at(reference.times[k] + 0.5f * (reference.times[k + 1] - reference.times[k]));
  }
  return angle && worst_v > 0 ? value_error(measure, worst_a.data(), worst_b.data(), 4) : worst;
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
Quantization affordable_quantization(const PreparedTrack& reference, const ReductionOptions& options) {
  if (options.quantization == Quantization::kNone) return Quantization::kNone;
  if (Reducer(reference, options, options.quantization).quantization_exceeds(0.5 * options.tolerance))
    return Quantization::kNone;
  return options.quantization;
}

ReducedTrack reduce_linear_or_step(const PreparedTrack& reference, const ReductionOptions& options) {
  const Quantization quantization = affordable_quantization(reference, options);
  const Reducer reducer(reference, options, quantization);
  ReducedTrack out;
  out.quantization = quantization;
  if (reducer.constant()) {
    out.track = reducer.build({0});
  } else {
    out.track = reducer.build(reducer.keep());
  }
  out.max_error = measured_error(reference.track(), out.track, options.measure);
  return out;
}

// What a track is prepared with when the caller did not prepare it: kNone and the one asked for.
PreparedTrack prepare_for(const Track& track, const ReductionOptions& options) {
  return PreparedTrack(track, options.quantization == Quantization::kNone ? std::vector<Quantization>{}
                                                                          : std::vector{options.quantization});
}

}  // namespace

PreparedTrack::PreparedTrack(const Track& track, const std::vector<Quantization>& quantizations) : track_(&track) {
  const std::size_t n = track.key_count();
  const std::size_t width = static_cast<std::size_t>(track.width);
  // Slerp leaves the chord between keys: the middle of every interval is checked too. Linear
  // vectors need no extra points (the difference of two piecewise-linear curves peaks at a key).
  if (track.kind == ValueKind::kQuaternion && track.interpolation == Interpolation::kLinear && n > 1) {
    mids_.resize((n - 1) * width);
    TrackCursor cursor(track);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const float mid = track.times[k] + 0.5f * (track.times[k + 1] - track.times[k]);
      cursor.sample(mid, std::span(&mids_[k * width], width));
    }
  }
  // CUBICSPLINE tracks are quantised only once linearised (their tangents never are).
  for (const Quantization q : quantizations) {
    if (q == Quantization::kNone || track.interpolation == Interpolation::kCubicSpline) continue;
    std::vector<float> stored(track.values.size());
    for (std::size_t i = 0; i < stored.size(); ++i) stored[i] = quantize_value(track.values[i], q);
    quantized_.emplace_back(q, std::move(stored));
  }
}

const std::vector<float>& PreparedTrack::values(Quantization quantization) const {
  for (const auto& [q, stored] : quantized_)
    if (q == quantization) return stored;
  assert(quantization == Quantization::kNone);
  return track_->values;
}

ReducedTrack quantize_track(const Track& track, const ReductionOptions& options) {
  ReducedTrack out;
  if (track.interpolation == Interpolation::kCubicSpline) {
    out.track = track;  // tangents are never stored quantised
    return out;
  }
  const PreparedTrack prepared = prepare_for(track, options);
  out.quantization = affordable_quantization(prepared, options);
  const Reducer reducer(prepared, options, out.quantization);
  std::vector<std::size_t> every(track.key_count());
  for (std::size_t k = 0; k < every.size(); ++k) every[k] = k;
  out.track = reducer.build(every);
  out.max_error = measured_error(track, out.track, options.measure);
  return out;
}

std::optional<ReducedTrack> reduce_to_keys(const PreparedTrack& prepared, const std::vector<std::size_t>& keep,
                                           const ReductionOptions& options) {
  const Track& track = prepared.track();
  if (track.interpolation == Interpolation::kCubicSpline || keep.empty() || keep.front() != 0 ||
      keep.back() + 1 != track.key_count())
    return std::nullopt;
  ReducedTrack out;
  out.quantization = affordable_quantization(prepared, options);
  const Reducer reducer(prepared, options, out.quantization);
  if (!reducer.fits(keep)) return std::nullopt;
  out.track = reducer.build(keep);
  out.max_error = measured_error(track, out.track, options.measure);
  return out;
}

std::optional<ReducedTrack> reduce_to_keys(const Track& track, const std::vector<std::size_t>& keep,
                                           const ReductionOptions& options) {
  return reduce_to_keys(prepare_for(track, options), keep, options);
}

namespace {

ReducedTrack reduce_prepared(const PreparedTrack& prepared, const ReductionOptions& options) {
  const Track& track = prepared.track();
  if (track.interpolation != Interpolation::kCubicSpline) return reduce_linear_or_step(prepared, options);
  ReducedTrack unchanged;
  unchanged.track = track;
  const std::optional<Track> dense = linearize_cubic(track, options.measure, 0.25 * options.tolerance);
  if (!dense) return unchanged;
  ReductionOptions rest = options;
  rest.tolerance = 0.75 * options.tolerance;
  ReducedTrack linear = reduce_linear_or_step(prepare_for(*dense, rest), rest);
  if (track_bytes(linear.track, linear.quantization) >= track_bytes(track, Quantization::kNone)) return unchanged;
  // Measured against the cubic original at the dense samples and their middles.
  linear.max_error =
      std::max(measured_error(*dense, linear.track, options.measure), measured_error(track, *dense, options.measure));
  return linear;
}

}  // namespace

ReducedTrack reduce_track(const Track& track, const ReductionOptions& options) {
  return reduce_prepared(prepare_for(track, options), options);
}

ReducedTrack reduce_narrowest(const PreparedTrack& prepared, ReductionOptions options,
                              const std::vector<Quantization>& quantizations) {
  if (quantizations.empty()) {
    options.quantization = Quantization::kNone;
    return reduce_prepared(prepared, options);
  }
  // Each quantisation that alone stays within half the tolerance (a CUBICSPLINE track is quantised
  // once linearised, inside reduce_prepared, so each is tried); floats when none does. (Floats at
  // twice the bytes a value seldom beat an affordable quantisation, and trying them would double
  // the work.)
  const bool cubic = prepared.track().interpolation == Interpolation::kCubicSpline;
  std::optional<ReducedTrack> best;
  const auto consider = [&](ReducedTrack r) {
    if (!best || track_bytes(r.track, r.quantization) < track_bytes(best->track, best->quantization))
      best = std::move(r);
  };
  for (const Quantization q : quantizations) {
    options.quantization = q;
    if (cubic || affordable_quantization(prepared, options) != Quantization::kNone)
      consider(reduce_prepared(prepared, options));
  }
  if (!best) {
    options.quantization = Quantization::kNone;
    consider(reduce_prepared(prepared, options));
  }
  return std::move(*best);
}

ReducedTrack reduce_narrowest(const Track& track, ReductionOptions options,
                              const std::vector<Quantization>& quantizations) {
  return reduce_narrowest(PreparedTrack(track, quantizations), std::move(options), quantizations);
}

}  // namespace anim
