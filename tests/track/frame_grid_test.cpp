// Key-count estimates and their refusals: the grid estimate, who is to blame, the message format.
#include "libanim/track/frame_grid.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "libanim/core/limits.h"

namespace anim {
namespace {

TEST(FrameGrid, EstimateBoundsTheGridIncludingTheEndKey) {
  EXPECT_EQ(grid_key_estimate(2.0, 30.0), 62.0);  // 0, 1/30, ... 59/30 and 2 (with one to spare)
  EXPECT_EQ(grid_key_estimate(0.0, 30.0), 2.0);
  EXPECT_EQ(grid_key_estimate(2.0, 1e9), 2e9 + 2);
  // Absurd inputs give a huge or infinite estimate, never an integer overflow.
  EXPECT_EQ(grid_key_estimate(3e38, 1e300), std::numeric_limits<double>::infinity());
  EXPECT_EQ(grid_key_estimate(std::nan(""), 30.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(grid_key_estimate(-1.0, 30.0), std::numeric_limits<double>::infinity());
}

TEST(FrameGrid, FrameTimesEndOnTheSpanEndWithoutASliverBeforeIt) {
  EXPECT_EQ(frame_times(0.0, 1.0, 4.0), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  // 0.9 s at 4 fps: the grid stops at 0.75 and the end key follows.
  EXPECT_EQ(frame_times(0.5, 1.4, 4.0), (std::vector<double>{0.5, 0.75, 1.0, 1.25, 1.4}));
  // A grid time within 1e-3 of a frame of the end is dropped, not written next to it.
  const std::vector<double> snapped = frame_times(0.0, 1.0 + 1e-5, 4.0);
  ASSERT_EQ(snapped.size(), 5u);
  EXPECT_EQ(snapped.back(), 1.0 + 1e-5);
  EXPECT_EQ(frame_times(2.0, 2.0, 30.0), std::vector<double>{2.0});
  EXPECT_EQ(frame_times(0.0, 2.0, 30.0).size(), 61u);
  EXPECT_LE(static_cast<double>(frame_times(0.0, 2.0, 30.0).size()), grid_key_estimate(2.0, 30.0));
}

TEST(FrameGrid, TheEndRuleIsAThousandthOfAFrame) {
  // A grid time kEndSnap_frames of a frame before the end or closer is left out; one just farther is kept.
  const double fps = 30.0;
  const double end = 1.0 / fps * 10;                                                 // 10 frames
  EXPECT_EQ(frame_times(0.0, end + 0.99 * kEndSnap_frames / fps, fps).size(), 11u);  // 0 .. 9/30, end
  EXPECT_EQ(frame_times(0.0, end + 1.01 * kEndSnap_frames / fps, fps).size(), 12u);  // 0 .. 10/30, end
  // The same at any start and rate: the last two keys are never closer than the rule's gap.
  for (const double rate : {7.0, 24.0, 29.97, 30.0, 60.0, 1000.0})
    for (const double start : {0.0, 0.1, -2.5, 100.0})
      for (const double span : {0.5, 1.0, 1.0 + 1e-9, 2.0 / 3.0}) {
        const std::vector<double> t = frame_times(start, start + span, rate);
        ASSERT_GE(t.size(), 2u);
        EXPECT_EQ(t.front(), start);
        EXPECT_EQ(t.back(), start + span);
        EXPECT_GT(t.back() - t[t.size() - 2], kEndSnap_frames / rate * 0.999) << rate << " " << start << " " << span;
        EXPECT_LE(static_cast<double>(t.size()), grid_key_estimate(span, rate));
      }
}

TEST(FrameGrid, KeyTimesAreStrictlyIncreasingFloatsEndingOnTheEnd) {
  const std::vector<float> t = frame_key_times(0.5, 1.4, 4.0);
  EXPECT_EQ(t, (std::vector<float>{0.5f, 0.75f, 1.0f, 1.25f, 1.4f}));
  // An fps beyond float resolution: times that round together are kept once.
  const std::vector<float> dense = frame_key_times(1000.0, 1000.001, 1e7);
  ASSERT_GE(dense.size(), 2u);
  for (std::size_t k = 1; k < dense.size(); ++k) ASSERT_LT(dense[k - 1], dense[k]);
  EXPECT_EQ(dense.front(), 1000.0f);
  EXPECT_EQ(dense.back(), static_cast<float>(1000.001));
  EXPECT_LT(dense.size(), frame_times(1000.0, 1000.001, 1e7).size());
  EXPECT_EQ(frame_key_times(2.0, 2.0, 30.0), std::vector<float>{2.0f});
  EXPECT_EQ(strictly_increasing_floats({0.0, 0.5, 0.5 + 1e-12, 1.0, 1.0 + 1e-13}),
            (std::vector<float>{0.0f, 0.5f, 1.0f}));
}

TEST(FrameGrid, FormatsCountsForMessages) {
  EXPECT_EQ(format_quantity(4194304), "4194304");
  EXPECT_EQ(format_quantity(2e9 + 2, 3), "2e9");
  EXPECT_EQ(format_quantity(9e39, 3), "9e39");
  EXPECT_EQ(format_quantity(1.5e-7), "1.5e-7");
  EXPECT_EQ(format_quantity(0.5), "0.5");
  EXPECT_EQ(format_quantity(std::numeric_limits<double>::infinity()), "inf");
}

TEST(FrameGrid, RefusesPastKeysPerTrackWithTheEstimateAndTheLimit) {
  const Result<void> r = check_key_budget(2e9 + 2, 2e9 + 2, "--fps 1e9 over 2 s", ErrorCode::kUsage, "/animations/0");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUsage);
  EXPECT_EQ(r.error().message, "--fps 1e9 over 2 s would write 2e9 keys per track; at most 4194304 (kMaxKeysPerTrack)");
  EXPECT_EQ(r.error().pointer, "/animations/0");
  EXPECT_TRUE(check_key_budget(static_cast<double>(kMaxKeysPerTrack), static_cast<double>(kMaxKeysPerTrack), "x",
                               ErrorCode::kUsage));
}

TEST(FrameGrid, RefusesPastTotalKeys) {
  const Result<void> r = check_key_budget(1e6, 1e8, "joining 2 parts on 100 tracks", ErrorCode::kUnsupported);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(r.error().message,
            "joining 2 parts on 100 tracks would write 1000000 keys per track, 1e8 in all; at most 67108864 "
            "(kMaxTotalKeys)");
}

TEST(FrameGrid, BoundedGridKeysIsTheCheckedEstimate) {
  const Result<std::size_t> ok = bounded_grid_keys(2.0, 30.0, "--fps 30 over 2 s", ErrorCode::kUsage);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 62u);
  const Result<std::size_t> refused = bounded_grid_keys(1e300, 30.0, "--fps 30 over 1e300 s", ErrorCode::kUsage);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("would write 3e301 keys per track"), std::string::npos);
}

TEST(FrameGrid, TheInputIsToBlameWhenNoRateOfOneKeyPerSecondFits) {
  EXPECT_FALSE(too_long_for_any_grid(3600.0));
  EXPECT_TRUE(too_long_for_any_grid(3e38));
  EXPECT_TRUE(too_long_for_any_grid(static_cast<double>(kMaxKeysPerTrack)));
}

TEST(FrameGrid, KeyTimesMustBeFiniteFloats) {
  EXPECT_TRUE(check_float_time(3e38, "t", ErrorCode::kUsage));
  const Result<void> r = check_float_time(1e39, "--duration 1e39 s", ErrorCode::kUsage);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "--duration 1e39 s is beyond the range of glTF key times (float32, at most 3.4e38 s)");
  EXPECT_FALSE(check_float_time(std::nan(""), "t", ErrorCode::kUsage));
}

}  // namespace
}  // namespace anim
