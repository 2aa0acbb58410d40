// Sampling a clip into a whole-document pose.
#include "libanim/sample/pose.h"

#include <cassert>

namespace anim {

void apply_clip(const Clip& clip, float t, Pose& pose) {
  float v[4];
  std::vector<float> wide;
  for (const Channel& c : clip.channels) {
    if (c.node < 0 || c.path == TrackPath::kPointer || c.path == TrackPath::kOther) continue;
    assert(static_cast<std::size_t>(c.node) < pose.local.size());
    const Track& track = clip.tracks[c.track];
    Transform& local = pose.local[c.node];
    switch (c.path) {
      case TrackPath::kTranslation:
        sample_track(track, t, std::span<float>(v, 3));
        local.translation = glm::vec3(v[0], v[1], v[2]);
        break;
      case TrackPath::kRotation:
        sample_track(track, t, std::span<float>(v, 4));
        local.rotation = glm::quat(v[3], v[0], v[1], v[2]);  // glTF stores x, y, z, w
        break;
      case TrackPath::kScale:
        sample_track(track, t, std::span<float>(v, 3));
        local.scale = glm::vec3(v[0], v[1], v[2]);
        break;
      case TrackPath::kWeights:
        wide.resize(track.width);
        sample_track(track, t, wide);
        if (pose.weights.size() < pose.local.size()) pose.weights.resize(pose.local.size());
        pose.weights[c.node] = wide;
        break;
      default:
        break;
    }
  }
}

}  // namespace anim
