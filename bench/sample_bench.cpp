// Track sampling speed in joints/s (one joint = its translation, rotation and scale tracks), sequential and at random
// times: per-track calls of libanim/track (TrackCursor, sample_track) and whole clips through ClipSampler.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/sample/clip_sampler.h"
#include "libanim/track/track.h"

namespace {

using anim::Interpolation;
using anim::Track;
using anim::ValueKind;

constexpr int kKeysPerTrack = 60;
constexpr float kKeyRate_hz = 30.0f;
constexpr float kPlaybackStep_s = 1.0f / 60.0f;  // a 60 Hz game frame between sequential samples
constexpr int kFloatsPerJoint = 10;              // T (3) + R (4) + S (3)

// Like real animation: small steps from key to key (5 degrees for rotations), so slerp takes its
// trigonometric path rather than the nearly-equal shortcut.
// With `own_times`, every key time moves by up to half a key interval, so no two tracks share their
// times (else all tracks have the same times, as glTF samplers sharing one input accessor do).
Track make_track(std::mt19937& rng, Interpolation interpolation, ValueKind kind, int width, bool own_times = false) {
  std::uniform_real_distribution<float> jitter(0.0f, 0.5f);
  std::normal_distribution<float> n(0.0f, 1.0f);
  Track track;
  track.interpolation = interpolation;
  track.kind = kind;
  track.width = width;
  glm::quat q(1, 0, 0, 0);
  glm::vec3 v(0.0f);
  for (int k = 0; k < kKeysPerTrack; ++k) {
    track.times.push_back((static_cast<float>(k) + (own_times && k > 0 ? jitter(rng) : 0.0f)) / kKeyRate_hz);
    if (interpolation == Interpolation::kCubicSpline)
      for (int i = 0; i < width; ++i) track.values.push_back(0.1f * n(rng));
    if (kind == ValueKind::kQuaternion) {
      q = glm::normalize(glm::angleAxis(glm::radians(5.0f), glm::normalize(glm::vec3(n(rng), n(rng), n(rng)))) * q);
      track.values.insert(track.values.end(), {q.x, q.y, q.z, q.w});
    } else {
      v += 0.05f * glm::vec3(n(rng), n(rng), n(rng));
      track.values.insert(track.values.end(), {v.x, v.y, v.z});
    }
    if (interpolation == Interpolation::kCubicSpline)
      for (int i = 0; i < width; ++i) track.values.push_back(0.1f * n(rng));
  }
  return track;
}

// Three tracks per joint, T R S, each with its own times as glTF files often have.
std::vector<Track> make_rig(int joints, Interpolation interpolation, bool own_times = false) {
  std::mt19937 rng(1234);
  std::vector<Track> tracks;
  tracks.reserve(static_cast<std::size_t>(joints) * 3);
  for (int j = 0; j < joints; ++j) {
    tracks.push_back(make_track(rng, interpolation, ValueKind::kVector, 3, own_times));
    tracks.push_back(make_track(rng, interpolation, ValueKind::kQuaternion, 4, own_times));
    tracks.push_back(make_track(rng, interpolation, ValueKind::kVector, 3, own_times));
  }
  return tracks;
}

void sample_sequential(benchmark::State& state, Interpolation interpolation) {
  const int joints = static_cast<int>(state.range(0));
  const std::vector<Track> tracks = make_rig(joints, interpolation);
  std::vector<anim::TrackCursor> cursors(tracks.begin(), tracks.end());
  std::vector<float> pose(static_cast<std::size_t>(joints) * kFloatsPerJoint);
  const float end_s = tracks.front().end_s();
  float t = 0.0f;
  for (auto _ : state) {
    float* out = pose.data();
    for (int j = 0; j < joints; ++j) {
      cursors[3 * j].sample(t, std::span(out, 3));
      cursors[3 * j + 1].sample(t, std::span(out + 3, 4));
      cursors[3 * j + 2].sample(t, std::span(out + 7, 3));
      out += kFloatsPerJoint;
    }
    benchmark::DoNotOptimize(pose.data());
    benchmark::ClobberMemory();
    t += kPlaybackStep_s;
    if (t > end_s) t = 0.0f;  // loop: the cursors search backwards once per lap
  }
  state.SetItemsProcessed(state.iterations() * joints);
}

std::vector<float> random_times(float end_s, std::size_t count) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> time(0.0f, end_s);
  std::vector<float> times(count);
  for (float& t : times) t = time(rng);
  return times;
}

// Seeking: every iteration samples the whole pose at one new random time.
void BM_SampleRandomPose(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0));
  const std::vector<Track> tracks = make_rig(joints, Interpolation::kLinear);
  const std::vector<float> times = random_times(tracks.front().end_s(), 4096);
  std::vector<float> pose(static_cast<std::size_t>(joints) * kFloatsPerJoint);
  std::size_t next = 0;
  for (auto _ : state) {
    const float t = times[next++ % times.size()];
    float* out = pose.data();
    for (int j = 0; j < joints; ++j) {
      anim::sample_track(tracks[3 * j], t, std::span(out, 3));
      anim::sample_track(tracks[3 * j + 1], t, std::span(out + 3, 4));
      anim::sample_track(tracks[3 * j + 2], t, std::span(out + 7, 3));
      out += kFloatsPerJoint;
    }
    benchmark::DoNotOptimize(pose.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * joints);
}

// Harsher: every joint at its own random time (crowds with desynchronised playback).
void BM_SampleRandomPerJoint(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0));
  const std::vector<Track> tracks = make_rig(joints, Interpolation::kLinear);
  const std::vector<float> times =
      random_times(tracks.front().end_s(), 4096 + 1);  // odd length: no alignment with joints
  std::vector<float> pose(static_cast<std::size_t>(joints) * kFloatsPerJoint);
  std::size_t next = 0;
  for (auto _ : state) {
    float* out = pose.data();
    for (int j = 0; j < joints; ++j) {
      const float t = times[next];
      next = next + 1 == times.size() ? 0 : next + 1;
      anim::sample_track(tracks[3 * j], t, std::span(out, 3));
      anim::sample_track(tracks[3 * j + 1], t, std::span(out + 3, 4));
      anim::sample_track(tracks[3 * j + 2], t, std::span(out + 7, 3));
      out += kFloatsPerJoint;
    }
    benchmark::DoNotOptimize(pose.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * joints);
}

// The rig as a clip: joint j is node j, its channels T, R, S in that order.
anim::Clip make_clip(int joints, Interpolation interpolation, bool own_times = false) {
  anim::Clip clip;
  clip.tracks = make_rig(joints, interpolation, own_times);
  const anim::TrackPath paths[3] = {anim::TrackPath::kTranslation, anim::TrackPath::kRotation, anim::TrackPath::kScale};
  for (int j = 0; j < joints; ++j)
    for (int p = 0; p < 3; ++p) clip.channels.push_back({3 * j + p, j, paths[p], -1});
  return clip;
}

// A player's frame loop: the whole clip into a pose, 60 Hz, looping (as sample_sequential).
void clip_sequential(benchmark::State& state, Interpolation interpolation, bool own_times = false) {
  const int joints = static_cast<int>(state.range(0));
  const anim::Clip clip = make_clip(joints, interpolation, own_times);
  anim::ClipSampler sampler(clip);
  anim::Pose pose;
  pose.local.resize(static_cast<std::size_t>(joints));
  const float end_s = clip.end_s();
  float t = 0.0f;
  for (auto _ : state) {
    sampler.sample(t, pose);
    benchmark::DoNotOptimize(pose.local.data());
    benchmark::ClobberMemory();
    t += kPlaybackStep_s;
    if (t > end_s) t = 0.0f;
  }
  state.SetItemsProcessed(state.iterations() * joints);
}

// Seeking with the sampler: the whole pose at a new random time per iteration (as BM_SampleRandomPose),
// with key times shared by all tracks (one search per time) or every track's own (one per track).
void clip_random(benchmark::State& state, bool own_times) {
  const int joints = static_cast<int>(state.range(0));
  const anim::Clip clip = make_clip(joints, Interpolation::kLinear, own_times);
  anim::ClipSampler sampler(clip);
  const std::vector<float> times = random_times(clip.end_s(), 4096);
  anim::Pose pose;
  pose.local.resize(static_cast<std::size_t>(joints));
  std::size_t next = 0;
  for (auto _ : state) {
    sampler.sample(times[next++ % times.size()], pose);
    benchmark::DoNotOptimize(pose.local.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * joints);
}

void BM_ClipSamplerRandomPose(benchmark::State& state) { clip_random(state, false); }
void BM_ClipSamplerRandomPoseOwnTimes(benchmark::State& state) { clip_random(state, true); }
void BM_ClipSamplerSequentialLinear(benchmark::State& state) { clip_sequential(state, Interpolation::kLinear); }
void BM_ClipSamplerSequentialLinearOwnTimes(benchmark::State& state) {
  clip_sequential(state, Interpolation::kLinear, true);
}
void BM_ClipSamplerSequentialStep(benchmark::State& state) { clip_sequential(state, Interpolation::kStep); }
void BM_ClipSamplerSequentialCubic(benchmark::State& state) { clip_sequential(state, Interpolation::kCubicSpline); }

void BM_SampleSequentialLinear(benchmark::State& state) { sample_sequential(state, Interpolation::kLinear); }
void BM_SampleSequentialCubic(benchmark::State& state) { sample_sequential(state, Interpolation::kCubicSpline); }
void BM_SampleSequentialStep(benchmark::State& state) { sample_sequential(state, Interpolation::kStep); }

}  // namespace

BENCHMARK(BM_SampleSequentialLinear)->Arg(64)->Arg(1024);
BENCHMARK(BM_SampleSequentialCubic)->Arg(64)->Arg(1024);
BENCHMARK(BM_SampleSequentialStep)->Arg(64);
BENCHMARK(BM_SampleRandomPose)->Arg(64)->Arg(1024);
BENCHMARK(BM_SampleRandomPerJoint)->Arg(64)->Arg(1024);
BENCHMARK(BM_ClipSamplerSequentialLinear)->Arg(64)->Arg(1024);
BENCHMARK(BM_ClipSamplerSequentialStep)->Arg(64);
BENCHMARK(BM_ClipSamplerSequentialCubic)->Arg(64);
BENCHMARK(BM_ClipSamplerSequentialLinearOwnTimes)->Arg(64);
BENCHMARK(BM_ClipSamplerRandomPose)->Arg(64)->Arg(1024);
BENCHMARK(BM_ClipSamplerRandomPoseOwnTimes)->Arg(64)->Arg(1024);
