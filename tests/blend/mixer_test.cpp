// The mixer's rules: layer lifetimes, fades, loops, weighted averages, rest-pose fill, masks, additive.
#include <gtest/gtest.h>

#include "libanim/blend/mixer.h"
#include "support/near.h"

namespace anim::test {
namespace {

// A clip moving node 0's translation x from a to b over [0, 1] s, and rotating it about Y.
Clip ramp_clip(float a, float b, float angle_deg = 0) {
  Clip c;
  Track t;
  t.width = 3;
  t.times = {0, 1};
  t.values = {a, 0, 0, b, 0, 0};
  c.tracks.push_back(t);
  c.channels.push_back({0, 0, TrackPath::kTranslation, -1});
  if (angle_deg != 0) {
    Track r;
    r.width = 4;
    r.kind = ValueKind::kQuaternion;
    r.times = {0};
    const glm::quat q = glm::angleAxis(glm::radians(angle_deg), glm::vec3(0, 1, 0));
    r.values = {q.x, q.y, q.z, q.w};
    c.tracks.push_back(r);
    c.channels.push_back({1, 0, TrackPath::kRotation, -1});
  }
  return c;
}

Pose rest_of(std::size_t nodes) {
  Pose p;
  p.local.resize(nodes);
  return p;
}

float x_at(const std::vector<MixLayer>& layers, double t, const Pose& rest) {
  Pose out;
  mix_pose(layers, t, rest, out);
  return out.local[0].translation.x;
}

TEST(Mixer, CycleLoopsWithTheClipsPeriod) {
  const Clip clip = ramp_clip(0, 1);
  MixLayer l;
  l.clip = &clip;
  const Pose rest = rest_of(1);
  EXPECT_NEAR(x_at({l}, 0.25, rest), 0.25f, 1e-6);
  EXPECT_NEAR(x_at({l}, 1.25, rest), 0.25f, 1e-6);
  EXPECT_NEAR(x_at({l}, 7.75, rest), 0.75f, 1e-5);
}

TEST(Mixer, ActionPlaysOnceThenSwitchesOff) {
  const Clip clip = ramp_clip(1, 2);
  MixLayer l;
  l.clip = &clip;
  l.mode = PlayMode::kAction;
  l.start_s = 2;
  const Pose rest = rest_of(1);
  EXPECT_EQ(layer_weight(l, 1.9), 0.0);
  EXPECT_NEAR(x_at({l}, 1.9, rest), 0.0f, 1e-6) << "rest before it starts";
  EXPECT_NEAR(x_at({l}, 2.5, rest), 1.5f, 1e-6);
  EXPECT_NEAR(x_at({l}, 3.0, rest), 2.0f, 1e-6);
  EXPECT_NEAR(x_at({l}, 3.1, rest), 0.0f, 1e-6) << "rest after it ends";
}

TEST(Mixer, SpeedScalesTheLocalTime) {
  const Clip clip = ramp_clip(0, 1);
  MixLayer l;
  l.clip = &clip;
  l.mode = PlayMode::kAction;
  l.speed = 2;
  EXPECT_NEAR(layer_clip_time(l, 0.25), 0.5, 1e-12);
  EXPECT_NEAR(layer_off_time(l), 0.5, 1e-12);
}

TEST(Mixer, FadesRampTheWeightLinearly) {
  const Clip clip = ramp_clip(0, 1);
  MixLayer l;
  l.clip = &clip;
  l.mode = PlayMode::kAction;
  l.weight = 4;
  l.fade_in_s = 0.2;
  l.fade_out_s = 0.4;
  EXPECT_NEAR(layer_weight(l, 0.1), 2.0, 1e-12);
  EXPECT_NEAR(layer_weight(l, 0.5), 4.0, 1e-12);
  EXPECT_NEAR(layer_weight(l, 0.8), 2.0, 1e-12);
  EXPECT_NEAR(layer_weight(l, 1.0), 0.0, 1e-12);
}

TEST(Mixer, WeightedAverageOfOverlappingLayers) {
  const Clip a = ramp_clip(0, 0), b = ramp_clip(4, 4);
  MixLayer la, lb;
  la.clip = &a;
  lb.clip = &b;
  lb.weight = 3;
  EXPECT_NEAR(x_at({la, lb}, 0.5, rest_of(1)), 3.0f, 1e-6);
}

TEST(Mixer, FadeInMovesMonotonicallyTowardTheNewLayer) {
  const Clip walk = ramp_clip(0, 0), wave = ramp_clip(1, 1);
  MixLayer cycle, action;
  cycle.clip = &walk;
  action.clip = &wave;
  action.mode = PlayMode::kAction;
  action.weight = 4;
  action.start_s = 0.1;
  action.fade_in_s = 0.5;
  const Pose rest = rest_of(1);
  float previous = x_at({cycle, action}, 0.1, rest);
  EXPECT_NEAR(previous, 0.0f, 1e-6);
  for (int i = 1; i <= 50; ++i) {
    const float x = x_at({cycle, action}, 0.1 + 0.5 * i / 50.0, rest);
    EXPECT_GT(x, previous) << i;
    previous = x;
  }
  EXPECT_NEAR(previous, 0.8f, 1e-6) << "4 / (4 + 1) of the way";
  EXPECT_NEAR(x_at({cycle, action}, 1.2, rest), 0.0f, 1e-6) << "the cycle's pose again after the action";
}

TEST(Mixer, BelowTotalWeightOneBlendsTowardRest) {
  const Clip clip = ramp_clip(2, 2, 90);
  MixLayer l;
  l.clip = &clip;
  l.weight = 0.25;
  Pose rest = rest_of(1);
  rest.local[0].translation.x = 10;
  Pose out;
  EXPECT_NEAR(mix_pose({l}, 0.5, rest, out), 0.25, 1e-12);
  EXPECT_NEAR(out.local[0].translation.x, 10 + (2 - 10) * 0.25f, 1e-5);
  EXPECT_TRUE(quat_equal_up_to_sign(out.local[0].rotation, glm::angleAxis(glm::radians(22.5f), glm::vec3(0, 1, 0)),
                                    kUnitTolerance));
}

TEST(Mixer, RotationsAverageAcrossHemispheres) {
  // The same rotation stored as q and -q must average to itself.
  Clip a = ramp_clip(0, 0, 60);
  Clip b = a;
  for (float& v : b.tracks[1].values) v = -v;
  MixLayer la, lb;
  la.clip = &a;
  lb.clip = &b;
  Pose out;
  mix_pose({la, lb}, 0.5, rest_of(1), out);
  EXPECT_TRUE(quat_equal_up_to_sign(out.local[0].rotation, glm::angleAxis(glm::radians(60.0f), glm::vec3(0, 1, 0)),
                                    kUnitTolerance));
}

TEST(Mixer, MaskLimitsALayerToSomeNodes) {
  Clip clip = ramp_clip(1, 1);
  clip.channels.push_back({0, 1, TrackPath::kTranslation, -1});
  MixLayer l;
  l.clip = &clip;
  l.node_mask = {false, true};
  Pose out;
  mix_pose({l}, 0.5, rest_of(2), out);
  EXPECT_EQ(out.local[0].translation.x, 0.0f);
  EXPECT_EQ(out.local[1].translation.x, 1.0f);
}

TEST(Mixer, AdditiveLayersAddOffsets) {
  const Clip base = ramp_clip(1, 1, 30);
  const Clip delta = ramp_clip(0.5f, 0.5f, 60);
  MixLayer lb, ld;
  lb.clip = &base;
  ld.clip = &delta;
  ld.additive = true;
  ld.weight = 0.5;
  Pose out;
  const double total = mix_pose({lb, ld}, 0.5, rest_of(1), out);
  EXPECT_EQ(total, 1.0) << "additive layers do not count toward the average";
  EXPECT_NEAR(out.local[0].translation.x, 1.25f, 1e-6);
  EXPECT_TRUE(quat_equal_up_to_sign(out.local[0].rotation, glm::angleAxis(glm::radians(60.0f), glm::vec3(0, 1, 0)),
                                    kUnitTolerance));
}

TEST(Mixer, NoLayerOnGivesRestAndZeroWeight) {
  const Clip clip = ramp_clip(1, 1);
  MixLayer l;
  l.clip = &clip;
  l.start_s = 5;
  Pose rest = rest_of(1);
  rest.local[0].translation = glm::vec3(3, 2, 1);
  Pose out;
  EXPECT_EQ(mix_pose({l}, 1.0, rest, out), 0.0);
  EXPECT_TRUE(vec_near(out.local[0].translation, glm::vec3(3, 2, 1), kPositionTolerance_m));
}

}  // namespace
}  // namespace anim::test
