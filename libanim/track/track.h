// Keyframe curves (one per glTF animation sampler) and clips (a named set of curves plus the
// channels that bind them to nodes), sampled exactly as the glTF 2.0 specification defines.
// Invariants of a valid Track: times strictly increasing and finite; values.size() equals
// times.size() * width * (3 for kCubicSpline, else 1); CUBICSPLINE elements are stored per key as
// [in-tangent, value, out-tangent], each `width` floats, as in glTF.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace anim {

enum class Interpolation { kStep, kLinear, kCubicSpline };

// What a channel animates. kPointer is a KHR_animation_pointer channel, kOther any path libanim
// does not interpret; both are retimed like the others but never sampled as a pose.
enum class TrackPath { kTranslation, kRotation, kScale, kWeights, kPointer, kOther };

// How values between keys are blended: rotations use slerp on the shortest path (glTF's rule for
// LINEAR quaternions) and are normalised after CUBICSPLINE; every other path is component-wise.
enum class ValueKind { kVector, kQuaternion };

struct Track {
  Interpolation interpolation = Interpolation::kLinear;
  ValueKind kind = ValueKind::kVector;
  int width = 0;              // floats per element: 3 (T, S), 4 (R), morph-target count (weights)
  std::vector<float> times;   // seconds
  std::vector<float> values;  // see the file comment for the layout
  int source = -1;            // index of the glTF sampler it was read from, -1 when new

  std::size_t key_count() const { return times.size(); }
  float start_s() const { return times.empty() ? 0.0f : times.front(); }
  float end_s() const { return times.empty() ? 0.0f : times.back(); }
  // Floats stored per key: width, or 3 * width for CUBICSPLINE.
  int stride() const { return interpolation == Interpolation::kCubicSpline ? 3 * width : width; }
  // The value (not a tangent) of key k.
  const float* key_value(std::size_t k) const {
    return values.data() + k * stride() + (interpolation == Interpolation::kCubicSpline ? width : 0);
  }
};

// Binds a track to what it animates.
struct Channel {
  int track = -1;  // index into Clip::tracks
  int node = -1;   // target node, -1 for pointer channels or a channel without a node
  TrackPath path = TrackPath::kOther;
  int source = -1;  // index of the glTF channel it was read from, -1 when new
};

// A named animation: its tracks and channels, in glTF order.
struct Clip {
  std::string name;
  std::vector<Track> tracks;
  std::vector<Channel> channels;

  // Earliest first key and latest last key over all tracks (0 for an empty clip).
  float start_s() const;
  float end_s() const;
  float duration_s() const { return end_s() - start_s(); }
};

// The joints' part of a clip, for edits of some joints' tracks only (the paper's section 5.2 works
// on tracks): the channels whose node n has nodes[n] true, with copies of their tracks (a track
// shared by several selected channels is copied once), in the clip's channel order. Channels
// without a node are never selected.
Clip select_channels(const Clip& clip, const std::vector<bool>& nodes);

// Puts the tracks of `part` (select_channels(clip, nodes), edited since: keys and times only, with
// its channels unchanged) back into `clip`. A track that only selected channels use is replaced in
// place; one that a channel outside `nodes` shares too stays for that channel, and the selected
// channels get the edited copy, appended.
void merge_channels(Clip& clip, const Clip& part, const std::vector<bool>& nodes);

// Samples `track` at time t (seconds) into out[0 .. width). Before the first key and after the last
// the end values are held (glTF). Quaternion results are unit length.
// Precondition: the track is valid (see the file comment) and has at least one key.
void sample_track(const Track& track, float t, std::span<float> out);

// Sequential sampling: remembers the last key interval so that increasing (or nearby) times cost
// O(1) each. Gives results identical to sample_track.
class TrackCursor {
 public:
  explicit TrackCursor(const Track& track) : track_(&track) {}
  void sample(float t, std::span<float> out);

 private:
  const Track* track_;
  std::size_t key_ = 0;
};

}  // namespace anim
