// Tests for validate_track: one per rejection branch, each checking the message names the key.
#include "libanim/track/validate.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace anim {
namespace {

Track valid_linear() {
  Track track;
  track.interpolation = Interpolation::kLinear;
  track.kind = ValueKind::kVector;
  track.width = 3;
  track.times = {0.0f, 0.5f, 1.0f};
  track.values = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  return track;
}

Track valid_cubic_rotation() {
  Track track;
  track.interpolation = Interpolation::kCubicSpline;
  track.kind = ValueKind::kQuaternion;
  track.width = 4;
  track.times = {0.0f, 1.0f};
  track.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,  //
                  0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};
  return track;
}

void expect_rejected(const Track& track, const std::string& message) {
  const Result<void> result = validate_track(track);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kBadInput);
  EXPECT_EQ(result.error().message, message);
  EXPECT_TRUE(result.error().pointer.empty());
}

TEST(ValidateTrack, AcceptsValidTracks) {
  EXPECT_TRUE(validate_track(valid_linear()));
  EXPECT_TRUE(validate_track(valid_cubic_rotation()));
  Track one_key = valid_linear();
  one_key.times = {3.0f};
  one_key.values = {1, 2, 3};
  EXPECT_TRUE(validate_track(one_key));
}

TEST(ValidateTrack, RejectsNonPositiveWidth) {
  Track track = valid_linear();
  track.width = 0;
  expect_rejected(track, "width 0 is not positive");
}

TEST(ValidateTrack, RejectsNoKeys) {
  Track track = valid_linear();
  track.times.clear();
  track.values.clear();
  expect_rejected(track, "the track has no keys");
}

TEST(ValidateTrack, RejectsNonFiniteTime) {
  Track track = valid_linear();
  track.times[2] = std::numeric_limits<float>::infinity();
  expect_rejected(track, "key 2: time inf is not finite");
}

TEST(ValidateTrack, RejectsTimesNotStrictlyIncreasing) {
  Track track = valid_linear();
  track.times = {0.0f, 0.5f, 0.5f};
  expect_rejected(track, "key 2: time 0.5 is not greater than the previous 0.5");
  track.times = {0.0f, 0.5f, 0.25f};
  expect_rejected(track, "key 2: time 0.25 is not greater than the previous 0.5");
}

TEST(ValidateTrack, RejectsRotationWidthOtherThanFour) {
  Track track = valid_linear();
  track.kind = ValueKind::kQuaternion;
  expect_rejected(track, "a rotation track has width 3, not 4");
}

TEST(ValidateTrack, RejectsWrongValueCount) {
  Track track = valid_linear();
  track.values.pop_back();
  expect_rejected(track, "expected 9 values (3 keys x 3 floats), got 8");
  Track cubic = valid_cubic_rotation();
  cubic.values.resize(8);
  expect_rejected(cubic, "expected 24 values (2 keys x 3 elements x 4 floats), got 8");
}

TEST(ValidateTrack, RejectsNonFiniteValue) {
  Track track = valid_linear();
  track.values[7] = std::nanf("");
  expect_rejected(track, "key 2: component 1 of the value is nan");
}

TEST(ValidateTrack, RejectsNonFiniteTangentAndNamesIt) {
  Track track = valid_cubic_rotation();
  track.values[12 + 8 + 3] = -std::numeric_limits<float>::infinity();
  expect_rejected(track, "key 1: component 3 of the out-tangent is -inf");
}

}  // namespace
}  // namespace anim
