// Concatenation and interleaving of tracks: keys gathered as elements, joined, then cleaned up.
#include "libanim/track/concat.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "libanim/track/retime.h"

namespace anim {
namespace {

// One key: its time and stored element (stride floats: [in, value, out] for CUBICSPLINE).
struct Key {
  float time = 0.0f;
  std::vector<float> element;
};

bool is_cubic(Interpolation i) { return i == Interpolation::kCubicSpline; }

int rank(Interpolation i) {
  switch (i) {
    case Interpolation::kStep:
      return 0;
    case Interpolation::kLinear:
      return 1;
    case Interpolation::kCubicSpline:
      return 2;
  }
  return 1;
}

float before(float t) { return std::nextafter(t, -std::numeric_limits<float>::infinity()); }

// Where the value starts inside an element, and its in/out tangents (cubic only).
struct Layout {
  Interpolation interpolation;
  std::size_t width;
  std::size_t stride() const { return is_cubic(interpolation) ? 3 * width : width; }
  std::size_t value() const { return is_cubic(interpolation) ? width : 0; }
};

std::vector<Key> keys_of(const Track& track) {
  const std::size_t stride = static_cast<std::size_t>(track.stride());
  std::vector<Key> keys(track.key_count());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    keys[k].time = track.times[k];
    keys[k].element.assign(track.values.begin() + static_cast<std::ptrdiff_t>(k * stride),
                           track.values.begin() + static_cast<std::ptrdiff_t>((k + 1) * stride));
  }
  return keys;
}

void store(Track& track, const std::vector<Key>& keys) {
  track.times.clear();
  track.values.clear();
  for (const Key& k : keys) {
    track.times.push_back(k.time);
    track.values.insert(track.values.end(), k.element.begin(), k.element.end());
  }
}

// An element holding `value` with flat tangents.
std::vector<float> flat_element(const Layout& layout, const float* value) {
  std::vector<float> e(layout.stride(), 0.0f);
  std::copy(value, value + layout.width, e.begin() + static_cast<std::ptrdiff_t>(layout.value()));
  return e;
}

bool same_value(const Layout& layout, const std::vector<float>& a, const std::vector<float>& b) {
  return std::equal(a.begin() + static_cast<std::ptrdiff_t>(layout.value()),
                    a.begin() + static_cast<std::ptrdiff_t>(layout.value() + layout.width),
                    b.begin() + static_cast<std::ptrdiff_t>(layout.value()));
}

bool zero_range(const std::vector<float>& e, std::size_t from, std::size_t count) {
  return std::all_of(e.begin() + static_cast<std::ptrdiff_t>(from),
                     e.begin() + static_cast<std::ptrdiff_t>(from + count), [](float x) { return x == 0.0f; });
}

void zero_in(const Layout& layout, std::vector<float>& e) {
  if (is_cubic(layout.interpolation)) std::fill(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(layout.width), 0.0f);
}
void zero_out(const Layout& layout, std::vector<float>& e) {
  if (is_cubic(layout.interpolation))
    std::fill(e.begin() + static_cast<std::ptrdiff_t>(2 * layout.width), e.end(), 0.0f);
}

float dot_values(const Layout& layout, const std::vector<float>& a, const std::vector<float>& b) {
  float d = 0.0f;
  for (std::size_t i = 0; i < layout.width; ++i) d += a[layout.value() + i] * b[layout.value() + i];
  return d;
}

void negate(std::vector<float>& e) {
  for (float& x : e) x = -x;
}

// Appends keys in time order. A key at (or before) the last time is a seam: equal values merge
// into one key (in-tangent of the earlier, out-tangent of the later); otherwise the later key wins
// the time and the earlier steps one float back.
struct SeamWriter {
  Layout layout;
  std::vector<Key> keys;

  void push(float time, std::vector<float> element) {
    if (keys.empty() || time > keys.back().time) {
      keys.push_back({time, std::move(element)});
      return;
    }
    Key& last = keys.back();
    if (time == last.time && same_value(layout, last.element, element)) {
      if (is_cubic(layout.interpolation))
        std::copy(element.begin() + static_cast<std::ptrdiff_t>(2 * layout.width), element.end(),
                  last.element.begin() + static_cast<std::ptrdiff_t>(2 * layout.width));
      return;
    }
    last.time = before(time);
    while (keys.size() >= 2 && !(keys[keys.size() - 2].time < keys.back().time)) keys.erase(keys.end() - 2);
    keys.push_back({time, std::move(element)});
  }
};

// Drops interior keys inside a run of one constant value: the curve stays the same.
std::vector<Key> drop_constant_keys(const Layout& layout, std::vector<Key> keys) {
  if (keys.size() < 3) return keys;
  std::vector<Key> out;
  out.push_back(std::move(keys.front()));
  const bool cubic = is_cubic(layout.interpolation);
  const std::size_t w = layout.width;
  for (std::size_t k = 1; k + 1 < keys.size(); ++k) {
    const Key& prev = out.back();
    bool redundant = same_value(layout, prev.element, keys[k].element);
    if (layout.interpolation != Interpolation::kStep) {
      redundant = redundant && same_value(layout, keys[k].element, keys[k + 1].element);
      if (cubic)
        redundant = redundant && zero_range(prev.element, 2 * w, w) && zero_range(keys[k].element, 0, w) &&
                    zero_range(keys[k].element, 2 * w, w) && zero_range(keys[k + 1].element, 0, w);
    }
    if (!redundant) out.push_back(std::move(keys[k]));
  }
  out.push_back(std::move(keys.back()));
  return out;
}

}  // namespace

Interpolation common_interpolation(Interpolation a, Interpolation b) { return rank(a) >= rank(b) ? a : b; }

void convert_interpolation(Track& track, Interpolation target) {
  assert(common_interpolation(track.interpolation, target) == target);
  if (track.interpolation == target) return;
  const std::size_t w = static_cast<std::size_t>(track.width);
  const Layout to{target, w};
  std::vector<Key> keys = keys_of(track);
  std::vector<Key> out;
  if (track.interpolation == Interpolation::kStep) {
    for (std::size_t k = 0; k < keys.size(); ++k) {
      out.push_back({keys[k].time, flat_element(to, keys[k].element.data())});
      if (k + 1 < keys.size() && keys[k].element != keys[k + 1].element) {
        const float hold_until = before(keys[k + 1].time);
        if (hold_until > keys[k].time) out.push_back({hold_until, flat_element(to, keys[k].element.data())});
      }
    }
  } else {
    // LINEAR -> CUBICSPLINE. Rotations are first put on one hemisphere, as slerp's shortest path is.
    if (track.kind == ValueKind::kQuaternion) {
      const Layout from{Interpolation::kLinear, w};
      for (std::size_t k = 1; k < keys.size(); ++k)
        if (dot_values(from, keys[k - 1].element, keys[k].element) < 0.0f) negate(keys[k].element);
    }
    std::vector<double> slope_before(w), slope_after(w);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      std::vector<float> e(3 * w, 0.0f);
      for (std::size_t i = 0; i < w; ++i) {
        e[w + i] = keys[k].element[i];
        if (k > 0)
          e[i] = static_cast<float>((static_cast<double>(keys[k].element[i]) - keys[k - 1].element[i]) /
                                    (static_cast<double>(keys[k].time) - keys[k - 1].time));
        if (k + 1 < keys.size())
          e[2 * w + i] = static_cast<float>((static_cast<double>(keys[k + 1].element[i]) - keys[k].element[i]) /
                                            (static_cast<double>(keys[k + 1].time) - keys[k].time));
      }
      out.push_back({keys[k].time, std::move(e)});
    }
  }
  track.interpolation = target;
  store(track, out);
}

Track concat_tracks(const std::vector<TrackPiece>& pieces, const std::vector<float>& initial, ValueKind kind) {
  Interpolation interpolation = Interpolation::kStep;
  bool any = false;
  for (const TrackPiece& p : pieces) {
    if (!p.track) continue;
    interpolation = any ? common_interpolation(interpolation, p.track->interpolation) : p.track->interpolation;
    any = true;
  }
  assert(any);
  const Layout layout{interpolation, initial.size()};
  SeamWriter writer{layout, {}};
  std::vector<float> held = flat_element(layout, initial.data());
  for (const TrackPiece& piece : pieces) {
    const float start = static_cast<float>(piece.start_s);
    const float end = static_cast<float>(piece.end_s);
    if (!piece.track) {
      writer.push(start, held);
      if (end > start) writer.push(end, held);
      continue;
    }
    Track t = *piece.track;
    convert_interpolation(t, interpolation);
    if (piece.shift_s != 0.0) shift_time(t, piece.shift_s);
    std::vector<Key> keys = keys_of(t);
    const std::vector<float>& previous = writer.keys.empty() ? held : writer.keys.back().element;
    if (kind == ValueKind::kQuaternion && dot_values(layout, previous, keys.front().element) < 0.0f)
      for (Key& k : keys) negate(k.element);
    // Before its first key and after its last the source held flat; those tangents were unused there.
    zero_in(layout, keys.front().element);
    zero_out(layout, keys.back().element);
    if (keys.front().time > start)
      writer.push(start, flat_element(layout, keys.front().element.data() + layout.value()));
    for (Key& k : keys) writer.push(k.time, k.element);
    held = flat_element(layout, keys.back().element.data() + layout.value());
    if (keys.back().time < end) writer.push(end, held);
  }
  Track out;
  out.interpolation = interpolation;
  out.kind = kind;
  out.width = static_cast<int>(initial.size());
  store(out, drop_constant_keys(layout, std::move(writer.keys)));
  return out;
}

Track interleave_tracks(const std::vector<const Track*>& tracks, Prefer prefer) {
  assert(!tracks.empty());
  Interpolation interpolation = tracks.front()->interpolation;
  for (const Track* t : tracks) interpolation = common_interpolation(interpolation, t->interpolation);
  const std::size_t w = static_cast<std::size_t>(tracks.front()->width);
  const Layout layout{interpolation, w};
  struct Tagged {
    Key key;
    std::size_t order;
  };
  std::vector<Tagged> all;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    Track t = *tracks[i];
    convert_interpolation(t, interpolation);
    for (Key& k : keys_of(t)) all.push_back({std::move(k), i});
  }
  std::stable_sort(all.begin(), all.end(), [](const Tagged& a, const Tagged& b) {
    return a.key.time < b.key.time || (a.key.time == b.key.time && a.order < b.order);
  });
  std::vector<Key> merged;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].key.time == all[i].key.time) ++j;
    // Sorted by order inside a run of equal times: the first is the first track's, the last the latest's.
    Key chosen = std::move(all[prefer == Prefer::kFirst ? i : j - 1].key);
    if (tracks.front()->kind == ValueKind::kQuaternion && !merged.empty() &&
        dot_values(layout, merged.back().element, chosen.element) < 0.0f)
      negate(chosen.element);
    merged.push_back(std::move(chosen));
    i = j;
  }
  Track out;
  out.interpolation = interpolation;
  out.kind = tracks.front()->kind;
  out.width = static_cast<int>(w);
  store(out, merged);
  return out;
}

Track constant_track(const std::vector<float>& value, float time_s, ValueKind kind) {
  Track t;
  t.interpolation = Interpolation::kLinear;
  t.kind = kind;
  t.width = static_cast<int>(value.size());
  t.times = {time_s};
  t.values = value;
  return t;
}

}  // namespace anim
