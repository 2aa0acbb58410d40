// Sampling a clip into a whole-document pose, and the pose's world matrices.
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

void world_matrices(const std::vector<int>& parents, const std::vector<Transform>& local,
                    std::vector<glm::mat4>& world) {
  const std::size_t n = parents.size();
  world.resize(n);
  std::vector<char> done(n, 0);
  std::vector<int> chain;
  for (std::size_t i = 0; i < n; ++i) {
    // A parent chain longer than the node count is a cycle, which validation at load refuses; the
    // walk stops there all the same, so that it stays bounded, and the node it stopped at is a root.
    for (int k = static_cast<int>(i); k >= 0 && !done[k] && chain.size() <= n; k = parents[k]) {
      assert(static_cast<std::size_t>(k) < n);
      chain.push_back(k);
    }
    while (!chain.empty()) {
      const int k = chain.back();
      chain.pop_back();
      const int parent = parents[k];
      world[k] = parent >= 0 && done[parent] ? world[parent] * to_matrix(local[k]) : to_matrix(local[k]);
      done[k] = 1;
    }
  }
}

}  // namespace anim
