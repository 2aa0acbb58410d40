// ClipSampler against apply_clip, bit for bit: every clip of every shared asset at sequential, exact-key,
// backward, random and non-finite times, and clips built in code for the edge cases of the lanes.
#include "libanim/sample/clip_sampler.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "support/assets.h"
#include "support/tracks.h"

namespace anim::test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Equal to the bit (so -0 differs from +0 and NaN payloads count), or the first difference.
::testing::AssertionResult same_bits(const Pose& expected, const Pose& actual) {
  if (expected.local.size() != actual.local.size()) return ::testing::AssertionFailure() << "node counts differ";
  for (std::size_t n = 0; n < expected.local.size(); ++n) {
    const Transform& e = expected.local[n];
    const Transform& a = actual.local[n];
    if (std::memcmp(&e.translation, &a.translation, sizeof e.translation) != 0)
      return ::testing::AssertionFailure() << "node " << n << " translation";
    if (std::memcmp(&e.rotation, &a.rotation, sizeof e.rotation) != 0)
      return ::testing::AssertionFailure() << "node " << n << " rotation " << e.rotation.x << " " << a.rotation.x;
    if (std::memcmp(&e.scale, &a.scale, sizeof e.scale) != 0)
      return ::testing::AssertionFailure() << "node " << n << " scale";
  }
  if (expected.weights.size() != actual.weights.size()) return ::testing::AssertionFailure() << "weights sizes differ";
  for (std::size_t n = 0; n < expected.weights.size(); ++n) {
    const auto& e = expected.weights[n];
    const auto& a = actual.weights[n];
    if (e.size() != a.size() || (!e.empty() && std::memcmp(e.data(), a.data(), e.size() * sizeof(float)) != 0))
      return ::testing::AssertionFailure() << "node " << n << " weights";
  }
  return ::testing::AssertionSuccess();
}

// The times a player and an editor ask for: a 60 Hz run over the clip and past both ends, every key
// time and its neighbouring floats, a run backwards, random seeks, and non-finite times.
std::vector<float> probe_times(const Clip& clip) {
  std::vector<float> times;
  const float start = clip.start_s(), end = clip.end_s();
  for (float t = start - 0.1f; t <= end + 0.1f; t += 1.0f / 60.0f) times.push_back(t);
  for (const Track& track : clip.tracks)
    for (float k : track.times) times.insert(times.end(), {k, std::nextafter(k, -kInf), std::nextafter(k, kInf)});
  for (float t = end + 0.05f; t >= start - 0.05f; t -= 1.0f / 24.0f) times.push_back(t);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> seek(start - 0.2f, end + 0.2f);
  for (int i = 0; i < 200; ++i) times.push_back(seek(rng));
  times.insert(times.end(), {std::numeric_limits<float>::quiet_NaN(), kInf, -kInf, start, end, 0.0f, -0.0f});
  return times;
}

void expect_same_as_apply_clip(const Clip& clip, const Pose& rest, const std::string& what) {
  ClipSampler sampler(clip);
  Pose expected = rest, actual = rest;
  for (float t : probe_times(clip)) {
    apply_clip(clip, t, expected);
    sampler.sample(t, actual);
    ASSERT_TRUE(same_bits(expected, actual)) << what << " at t=" << t;
  }
}

TEST(ClipSampler, EqualsApplyClipBitForBitOnEverySharedAsset) {
  int clips = 0;
  for (const auto& path : all_shared_assets()) {
    const Document doc = load_asset(path);
    if (!doc.json.contains("animations")) continue;
    auto tree = read_node_tree(doc);
    ASSERT_TRUE(tree.has_value()) << path;
    const Pose rest = rest_pose(*tree);
    for (int a = 0; a < static_cast<int>(doc.json["animations"].size()); ++a) {
      auto clip = read_clip(doc, a);
      if (!clip) continue;  // clips the library refuses are other tests' business
      expect_same_as_apply_clip(*clip, rest, path.filename().string() + " animation " + std::to_string(a));
      ++clips;
    }
  }
  EXPECT_GT(clips, 10);  // the assets hold dozens of clips: a broken listing must not pass silently
}

// Signed zeros, a zero and a non-unit quaternion, keys on opposite hemispheres, single-key and STEP
// tracks, a CUBICSPLINE and a weights track (the scalar path), two channels on one node's path (the
// last wins), and more tracks than one group holds.
TEST(ClipSampler, EdgeCasesOfTheLanesMatchApplyClip) {
  Clip clip;
  const auto add = [&](Track track, int node, TrackPath path) {
    clip.tracks.push_back(std::move(track));
    clip.channels.push_back({static_cast<int>(clip.tracks.size()) - 1, node, path, -1});
  };
  using I = Interpolation;
  using K = ValueKind;
  add(make(I::kLinear, K::kVector, 3, {0.0f, 1.0f}, {-0.0f, 0.0f, 1.0f, -0.0f, -0.0f, 2.0f}), 0,
      TrackPath::kTranslation);
  add(make(I::kLinear, K::kQuaternion, 4, {0.0f, 0.5f, 1.0f}, {0, 0, 0, 0, 0, 0, 0.7071f, 0.7071f, 0, 0, 0, -1}), 0,
      TrackPath::kRotation);
  add(make(I::kStep, K::kQuaternion, 4, {0.2f, 0.6f}, {0, 0, 0, 2, 0, -0.0f, 0.6f, -0.8f}), 1, TrackPath::kRotation);
  add(make(I::kLinear, K::kVector, 3, {0.3f}, {1, 2, 3}), 1, TrackPath::kScale);
  add(make(I::kStep, K::kVector, 3, {0.0f, 0.4f, 0.8f}, {1, 1, 1, -0.0f, 2, 2, 3, 3, 3}), 2, TrackPath::kScale);
  add(make(I::kLinear, K::kQuaternion, 4, {0.0f, 1.0f}, {0, 0, 0, 1, 0.001f, 0, 0, 1}), 2, TrackPath::kRotation);
  add(make(I::kCubicSpline, K::kQuaternion, 4, {0.0f, 1.0f},
           {0, 0, 0, 0, 0, 0, 0, 1, 0.1f, 0, 0, 0, 0, 0.1f, 0, 0, 0, 0.7071f, 0, 0.7071f, 0, 0, 0, 0}),
      3, TrackPath::kRotation);
  add(make(I::kLinear, K::kVector, 2, {0.0f, 1.0f}, {0, 1, 1, 0}), 3, TrackPath::kWeights);
  add(make(I::kLinear, K::kVector, 3, {0.0f, 1.0f}, {5, 5, 5, 6, 6, 6}), 0, TrackPath::kTranslation);
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int node = 4; node < 13; ++node) {
    std::vector<float> times, r, t;
    for (int k = 0; k < 7; ++k) {
      times.push_back(0.13f * static_cast<float>(k) + 0.01f * static_cast<float>(node));
      r.insert(r.end(), {n(rng), n(rng), n(rng), n(rng)});
      t.insert(t.end(), {n(rng), n(rng), n(rng)});
    }
    add(make(I::kLinear, K::kQuaternion, 4, times, r), node, TrackPath::kRotation);
    add(make(I::kLinear, K::kVector, 3, times, t), node, TrackPath::kTranslation);
  }
  Pose rest;
  rest.local.resize(14);
  expect_same_as_apply_clip(clip, rest, "built clip");
}

// Tracks on one set of key times are sampled as ready-made groups (sets): every kind of set (LINEAR
// and STEP translations, scales and rotations, CUBICSPLINE vectors and rotations), full and padded
// groups, a remainder of one track left to the per-track groups, a single-key set, a CUBICSPLINE
// track on times of its own, and keys with signed zeros, a zero quaternion, keys on opposite
// hemispheres and nearly equal ones.
TEST(ClipSampler, TracksSharingKeyTimesMatchApplyClipInEveryKindOfSet) {
  Clip clip;
  std::mt19937 rng(11);
  const std::vector<float> shared = random_track(rng, Interpolation::kLinear, ValueKind::kVector, 7, -0.2f).times;
  const auto add = [&](Interpolation i, ValueKind kind, int node, TrackPath path, std::vector<float> times) {
    Track track = random_track(rng, i, kind, static_cast<int>(times.size()));
    track.times = std::move(times);
    clip.tracks.push_back(std::move(track));
    clip.channels.push_back({static_cast<int>(clip.tracks.size()) - 1, node, path, -1});
    return &clip.tracks.back();
  };
  using I = Interpolation;
  using K = ValueKind;
  using P = TrackPath;
  add(I::kLinear, K::kVector, 0, P::kTranslation, shared);  // replaced below: the last channel wins
  for (int node = 0; node < 5; ++node) add(I::kLinear, K::kVector, node, P::kTranslation, shared);
  for (int node = 0; node < 6; ++node) add(I::kLinear, K::kQuaternion, node, P::kRotation, shared);
  for (int node = 0; node < 2; ++node) add(I::kStep, K::kVector, node, P::kScale, shared);
  for (int node = 6; node < 9; ++node) add(I::kStep, K::kQuaternion, node, P::kRotation, shared);
  for (int node = 2; node < 5; ++node) add(I::kCubicSpline, K::kVector, node, P::kScale, shared);
  for (int node = 9; node < 11; ++node) add(I::kCubicSpline, K::kQuaternion, node, P::kRotation, shared);
  add(I::kCubicSpline, K::kVector, 5, P::kScale, {0.1f, 0.4f, 0.5f});
  for (int node = 5; node < 7; ++node) add(I::kLinear, K::kVector, node, P::kTranslation, {0.25f});
  // Awkward values in the sets: signed zeros, a zero quaternion, hemispheres, nearly equal keys.
  float* t = clip.tracks[1].values.data();
  t[0] = -0.0f, t[4] = -0.0f, t[5] = 0.0f, t[8] = -0.0f;
  float* r = clip.tracks[6].values.data();
  for (int c = 0; c < 4; ++c) r[c] = 0.0f;                   // key 0: zero
  for (int c = 0; c < 4; ++c) r[8 + c] = -r[4 + c];          // key 2: key 1 on the other hemisphere
  for (int c = 0; c < 4; ++c) r[12 + c] = r[8 + c] + 1e-5f;  // key 3: nearly key 2
  float* c3 = clip.tracks[17].values.data();
  c3[3] = -0.0f, c3[3 * 3 * 6 + 4] = -0.0f;  // first and last values of a CUBICSPLINE scale
  Pose rest;
  rest.local.resize(11);
  for (std::size_t n = 0; n < rest.local.size(); ++n) rest.local[n].translation = glm::vec3(static_cast<float>(n));
  expect_same_as_apply_clip(clip, rest, "shared key times");
}

TEST(ClipSampler, LastChannelOnAPathWins) {
  Clip clip;
  clip.tracks.push_back(make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f}, {1, 2, 3}));
  clip.tracks.push_back(make(Interpolation::kLinear, ValueKind::kVector, 3, {0.0f}, {4, 5, 6}));
  clip.channels = {{0, 0, TrackPath::kTranslation, -1}, {1, 0, TrackPath::kTranslation, -1}};
  Pose pose;
  pose.local.resize(1);
  ClipSampler(clip).sample(0.5f, pose);
  EXPECT_EQ(pose.local[0].translation, glm::vec3(4, 5, 6));
  EXPECT_TRUE(pose.weights.empty());  // no weights channel: apply_clip leaves the weights alone
}

}  // namespace
}  // namespace anim::test
