// Unit tests for libanim/sample/loop_match: the pose distance and the loop search on frames built in code.
#include "libanim/sample/loop_match.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace anim {
namespace {

// Two joints circling the hips with a period of `period` frames, plus a drift that breaks exactness
// when `drift` is not 0.
std::vector<PoseFeatures> circling(std::size_t frames, double period, float drift = 0.0f) {
  std::vector<PoseFeatures> out;
  for (std::size_t f = 0; f < frames; ++f) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(f) / period;
    out.push_back({glm::vec3(std::cos(a), 0.5f, std::sin(a)),
                   glm::vec3(0.3f * std::sin(2 * a), drift * static_cast<float>(f), 0.2f)});
  }
  return out;
}

TEST(LoopMatch, DistanceIsZeroForTheSamePoseAndMotion) {
  const auto frames = circling(40, 10);
  EXPECT_NEAR(pose_distance(frames, 3, 13), 0.0, 1e-6);
  EXPECT_GT(pose_distance(frames, 3, 8), 0.5);
}

TEST(LoopMatch, VelocityTellsApartPosesPassingTheOtherWay) {
  // A pendulum: frames f and period - f hold the same position moving in opposite directions.
  std::vector<PoseFeatures> frames;
  for (int f = 0; f < 30; ++f)
    frames.push_back({glm::vec3(static_cast<float>(std::sin(2 * std::numbers::pi * f / 20.0)), 0, 0)});
  const double same_position_opposite_motion = pose_distance(frames, 2, 8);  // sin(0.2 pi) == sin(0.8 pi)
  EXPECT_GT(same_position_opposite_motion, 0.1);
  EXPECT_NEAR(pose_distance(frames, 2, 22), 0.0, 1e-6);
}

TEST(LoopMatch, FindsThePeriodOfAnExactCycle) {
  const LoopMatch match = find_loop(circling(100, 24), 5, 1e-6);
  EXPECT_EQ(match.to - match.from, 24u);
  EXPECT_NEAR(match.distance, 0.0, 1e-6);
}

TEST(LoopMatch, RepeatedCyclesGiveOnePeriodNotTwo) {
  // 24 and 48 frames both match exactly; the shorter cycle wins.
  const LoopMatch match = find_loop(circling(120, 24), 30, 1e-6);
  EXPECT_EQ(match.to - match.from, 48u);  // 24 is below min_frames
  const LoopMatch short_one = find_loop(circling(120, 24), 10, 1e-6);
  EXPECT_EQ(short_one.to - short_one.from, 24u);
}

TEST(LoopMatch, AnInexactCycleFindsTheNearestFrame) {
  // A period of 20.4 frames: 41 frames (two periods, 0.2 frames off) match better than 20 (0.4 off);
  // a tie margin as wide as that difference takes the shorter one.
  const auto frames = circling(60, 20.4);
  const LoopMatch match = find_loop(frames, 10, 0);
  EXPECT_EQ(match.to - match.from, 41u);
  EXPECT_GT(match.distance, 0.0);
  double best20 = 1e9;
  for (std::size_t a = 0; a + 21 < frames.size(); ++a) best20 = std::min(best20, pose_distance(frames, a, a + 20));
  const LoopMatch shorter = find_loop(frames, 10, best20 - match.distance + 1e-12);
  EXPECT_EQ(shorter.to - shorter.from, 20u);
}

TEST(LoopMatch, RespectsTheShortestCycleAndTheLastFrame) {
  const auto frames = circling(12, 100);  // no cycle inside: the best is the longest stretch's nearest
  const LoopMatch match = find_loop(frames, 10, 0);
  EXPECT_GE(match.to - match.from, 10u);
  EXPECT_LT(match.to + 1, frames.size());
}

}  // namespace
}  // namespace anim
