// The BVH reader: every channel order, position channels on inner joints, several roots, the text's
// forms (CRLF, tabs, exponents, -0, +), End Sites, hemisphere continuity, and every rejection with
// its line.
#include "libanim/import/bvh.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "libanim/core/limits.h"
#include "samples/bvh_sample.h"
#include "support/near.h"

namespace anim::test {
namespace {

Result<ImportedMotion> parse(const std::string& text) {
  return parse_bvh(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

glm::quat rotation(const ImportedMotion& m, std::size_t joint, std::size_t frame) {
  const float* q = m.rotations[joint].data() + 4 * frame;
  return glm::quat(q[3], q[0], q[1], q[2]);
}

glm::vec3 translation(const ImportedMotion& m, std::size_t joint, std::size_t frame) {
  const float* t = m.translations[joint].data() + 3 * frame;
  return glm::vec3(t[0], t[1], t[2]);
}

// One joint with `channels`, one frame of `values`.
std::string one_joint(const std::string& channels, const std::string& values, std::size_t count = 3) {
  return "HIERARCHY\nROOT A\n{\n OFFSET 1 2 3\n CHANNELS " + std::to_string(count) + " " + channels +
         "\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n" + values + "\n";
}

glm::quat axis_angle(char axis, double deg) {
  glm::vec3 a(0.0f);
  a[axis - 'X'] = 1.0f;
  return glm::angleAxis(glm::radians(static_cast<float>(deg)), a);
}

TEST(Bvh, EveryRotationOrderComposesInTheFilesOrder) {
  const std::string orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  const double angles[3] = {30, -50, 70};
  for (const std::string& order : orders) {
    std::string channels;
    glm::quat expected(1, 0, 0, 0);
    for (std::size_t i = 0; i < 3; ++i) {
      channels += std::string(1, order[i]) + "rotation ";
      expected = expected * axis_angle(order[i], angles[i]);
    }
    const auto m = parse(one_joint(channels, "30 -50 70"));
    ASSERT_TRUE(m.has_value()) << order << ": " << m.error().message;
    EXPECT_TRUE(quat_equal_up_to_sign(rotation(*m, 0, 0), expected, kUnitTolerance)) << order;
    EXPECT_TRUE(m->translations[0].empty()) << order;
  }
}

TEST(Bvh, PositionChannelsOnAnInnerJointAddToItsOffsetAnywhereInTheChannelList) {
  const std::string text =
      "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 1 Yrotation\n JOINT Inner\n {\n  OFFSET 1 2 3\n"
      "  CHANNELS 3 Zrotation Xposition Zposition\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n10 20 0.5 -1\n0 0 0 0\n";
  const auto m = parse(text);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  ASSERT_EQ(m->joints.size(), 3u);
  EXPECT_TRUE(m->translations[0].empty());
  EXPECT_TRUE(vec_near(translation(*m, 1, 0), glm::vec3(1.5f, 2.0f, 2.0f), 1e-6f));
  EXPECT_TRUE(vec_near(translation(*m, 1, 1), glm::vec3(1.0f, 2.0f, 3.0f), 1e-6f));
  EXPECT_TRUE(quat_equal_up_to_sign(rotation(*m, 1, 0), axis_angle('Z', 20), kUnitTolerance));
  EXPECT_TRUE(quat_equal_up_to_sign(rotation(*m, 0, 0), axis_angle('Y', 10), kUnitTolerance));
}

TEST(Bvh, SeveralRootsEndSitesAndNamesWithSpaces) {
  const std::string text =
      "HIERARCHY\nROOT Left Arm\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n"
      " End Site\n {\n  OFFSET 0 0 1\n }\n}\nROOT B {\n OFFSET 5 0 0\n CHANNELS 1 Zrotation\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n";
  const auto m = parse(text);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  ASSERT_EQ(m->joints.size(), 4u);
  EXPECT_EQ(m->joints[0].name, "Left Arm");
  EXPECT_EQ(m->joints[1].name, "Left Arm_end");
  EXPECT_EQ(m->joints[2].name, "Left Arm_end2");
  EXPECT_TRUE(m->joints[1].end_site && m->joints[2].end_site);
  EXPECT_EQ(m->joints[1].parent, 0);
  EXPECT_EQ(m->joints[3].name, "B");
  EXPECT_EQ(m->joints[3].parent, -1);
  EXPECT_EQ(m->joints[3].offset, glm::dvec3(5, 0, 0));
  EXPECT_TRUE(quat_equal_up_to_sign(rotation(*m, 3, 0), axis_angle('Z', 2), kUnitTolerance));
  EXPECT_DOUBLE_EQ(rest_height(*m), 5.0);
}

TEST(Bvh, CrlfTabsExponentsSignsAndBlankLines) {
  const std::string text =
      "HIERARCHY\r\nROOT\tA\r\n{\r\n\tOFFSET\t1e0\t-0\t+2.5E-1\r\n\tCHANNELS 4 Xposition\tYposition Zposition "
      "xrotation\r\n}\r\nmotion\r\nFrames:\t2\r\nFrame Time:\t4.0e-2\r\n\r\n-0 1.5e1 -2E-2\t90\r\n\r\n0 0 0 0\r\n\r\n";
  const auto m = parse(text);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->joints[0].offset, glm::dvec3(1, 0, 0.25));
  EXPECT_EQ(m->frames, 2u);
  EXPECT_DOUBLE_EQ(m->frame_time_s, 0.04);
  EXPECT_TRUE(vec_near(translation(*m, 0, 0), glm::vec3(1.0f, 15.0f, 0.23f), 1e-6f));
  EXPECT_TRUE(quat_equal_up_to_sign(rotation(*m, 0, 0), axis_angle('X', 90), kUnitTolerance));
}

TEST(Bvh, RotationsAreHemisphereContinuous) {
  // 170 -> 190 degrees: the second is the same rotation as -170, and its quaternion stays beside the first.
  const std::string text =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Yrotation\n}\nMOTION\nFrames: 4\nFrame Time: 0.1\n"
      "170\n190\n-170\n350\n";
  const auto m = parse(text);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  for (std::size_t k = 1; k < 4; ++k) {
    const glm::quat a = rotation(*m, 0, k - 1), b = rotation(*m, 0, k);
    EXPECT_GE(glm::dot(a, b), 0.0f) << k;
  }
  EXPECT_TRUE(quat_equal_up_to_sign(rotation(*m, 0, 1), axis_angle('Y', 190), kUnitTolerance));
}

// fuzz-bvh's first finding: three channels of large angles give a quaternion whose double dot
// product with the previous key is about 0; the float keys must still agree in sign (a reader's
// float dot product is never negative).
TEST(Bvh, TheFloatKeysThemselvesAreHemisphereContinuous) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\n\tOFFSET 0 1e1 -0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n\tJOINT B\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 4 Yrotation Xposition Zrotation Xrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\nROOT C {\n OFFSET 1 0 0\n CHANNELS 1 "
      "Zrotation\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n1 2 3 10 20 302 40 0.5 50 60 70\n"
      "-1 -2 -3 190 -20 +20 4e1 0.5 50 60 -70\n";
  const auto m = parse(text);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  for (const std::vector<float>& r : m->rotations)
    for (std::size_t k = 4; k < r.size(); k += 4)
      EXPECT_GE(r[k] * r[k - 4] + r[k + 1] * r[k - 3] + r[k + 2] * r[k - 2] + r[k + 3] * r[k - 1], 0.0f) << k;
}

TEST(Bvh, AGeneratedFileWithEveryOrderReadsBackItsValues) {
  samples::BvhSpec spec = samples::chain_take(12, 5, 30, 1);
  const char* orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  for (std::size_t j = 1; j < spec.joints.size(); ++j) {
    spec.joints[j].channels.clear();
    for (int i = 0; i < 3; ++i) spec.joints[j].channels.push_back(std::string(1, orders[j % 6][i]) + "rotation");
    if (j % 4 == 0) spec.joints[j].channels.insert(spec.joints[j].channels.begin() + 1, "Yposition");
  }
  spec.tabs = true;
  spec.crlf = true;
  const auto m = parse(samples::write_bvh(spec));
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->frames, 5u);
  EXPECT_EQ(m->joints.size(), spec.joints.size() + 5);  // five End Sites
  for (std::size_t j = 1; j < spec.joints.size(); ++j) {
    std::size_t at = 0;
    while (at < m->joints.size() && m->joints[at].name != spec.joints[j].name) ++at;
    ASSERT_LT(at, m->joints.size()) << spec.joints[j].name;
    EXPECT_EQ(m->translations[at].empty(), j % 4 != 0) << spec.joints[j].name;
    EXPECT_EQ(m->rotations[at].size(), 4u * 5u) << spec.joints[j].name;
  }
}

struct Rejection {
  std::string name, text;
  std::size_t line;
  std::string mentions;
  ErrorCode code = ErrorCode::kBadInput;
};

const char* const kHead = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\n";

std::vector<Rejection> rejections() {
  const std::string head = kHead;
  std::vector<Rejection> r = {
      {"empty", "", 1, "empty input"},
      {"not-bvh", "hello\n", 1, "expected HIERARCHY"},
      {"no-root", "HIERARCHY\nMOTION\n", 2, "MOTION before any ROOT"},
      {"truncated-block",
       "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT B\n {\n  OFFSET 0 0 0\n  CHANNELS 0\n }\n", 11,
       "ends inside the block of joint 'A'"},
      {"truncated-offset", "HIERARCHY\nROOT A\n{\n OFFSET 0 0", 4, "expected a number, found the end of the file"},
      {"truncated-before-motion", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\n", 7, "ends before MOTION"},
      {"no-name", "HIERARCHY\nROOT\n{\n", 2, "ROOT without a name"},
      {"no-brace", "HIERARCHY\nROOT A\nOFFSET 0 0 0\n", 3, "expected {"},
      {"bad-offset", "HIERARCHY\nROOT A\n{\n OFFSET 0 x 0\n", 4, "expected a number, found 'x'"},
      {"nan-offset", "HIERARCHY\nROOT A\n{\n OFFSET 0 nan 0\n", 4, "'nan' is not a finite number"},
      {"bad-channel", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1\n Wrotation\n", 6, "expected a channel"},
      {"twice", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Xrotation\n", 5, "given twice"},
      {"seven", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 7\n", 5, "at most 6 channels"},
      {"end-what", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n End Point\n", 6, "expected End Site"},
      {"end-site-child", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n End Site\n {\n OFFSET 0 0 0\n JOINT", 9,
       "expected }"},
      {"stray", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n BONE\n", 6, "expected JOINT, End Site or }"},
      {"no-frames-word", head + "Frame: 1\n", 8, "expected Frames:"},
      {"frames-not-a-number", head + "Frames: -3\n", 8, "Frames: expected a whole number"},
      {"frames-zero", head + "Frames: 0\nFrame Time: 0.1\n", 8, "holds no motion"},
      {"frames-huge", head + "Frames: 99999999999999999999999\n", 8, "out of range", ErrorCode::kUnsupported},
      {"frames-past-the-limit", head + "Frames: 5000000\nFrame Time: 0.1\n", 8, "kMaxKeysPerTrack",
       ErrorCode::kUnsupported},
      {"frames-past-the-file", head + "Frames: 1000\nFrame Time: 0.1\n1 2\n", 8, "the file has 5 left"},
      {"frame-time-zero", head + "Frames: 1\nFrame Time: 0\n1 2\n", 9, "not a positive time"},
      {"frame-time-inf", head + "Frames: 1\nFrame Time: inf\n1 2\n", 9, "not a finite number"},
      {"frame-time-junk", head + "Frames: 1\nFrame Time: 0.1 x\n1 2\n", 9, "unexpected 'x'"},
      {"too-few-values", head + "Frames: 2\nFrame Time: 0.1\n1 2\n3\n", 11,
       "frame 1 has 1 values; the CHANNELS declare 2"},
      {"too-many-values", head + "Frames: 2\nFrame Time: 0.1\n1 2 3\n3 4\n", 10, "frame 0 has 3 values"},
      {"non-number", head + "Frames: 1\nFrame Time: 0.1\n1 abc\n", 10, "expected a number, found 'abc'"},
      {"nan-value", head + "Frames: 1\nFrame Time: 0.1\n1 NaN\n", 10, "'NaN' is not a finite number"},
      {"inf-value", head + "Frames: 1\nFrame Time: 0.1\n-inf 1\n", 10, "'-inf' is not a finite number"},
      {"overflow", head + "Frames: 1\nFrame Time: 0.1\n1e999 1\n", 10, "expected a number, found '1e999'"},
      {"hex", head + "Frames: 1\nFrame Time: 0.1\n0x10 1\n", 10, "found '0x10'"},
      {"fewer-lines", head + "Frames: 3\nFrame Time: 0.1\n1.000 2.000\n3.000 4.000\n", 12, "ends after 2 of Frames: 3"},
      {"more-lines", head + "Frames: 1\nFrame Time: 0.1\n1 2\n3 4\n", 11, "more frame lines than Frames: 1"},
      {"no-channels", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n", 8,
       "nothing moves", ErrorCode::kUnsupported},
  };
  return r;
}

TEST(Bvh, EveryRejectionNamesItsLine) {
  for (const Rejection& c : rejections()) {
    const auto m = parse(c.text);
    ASSERT_FALSE(m.has_value()) << c.name;
    EXPECT_EQ(m.error().code, c.code) << c.name << ": " << m.error().message;
    EXPECT_EQ(m.error().pointer, "line " + std::to_string(c.line)) << c.name << ": " << m.error().message;
    EXPECT_NE(m.error().message.find(c.mentions), std::string::npos) << c.name << ": " << m.error().message;
  }
}

TEST(Bvh, AMillionJointsAndDeepNestingAreRefusedAtTheirLimit) {
  std::string wide = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (std::size_t j = 0; j < kMaxImportJoints; ++j) wide += "JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n";
  const auto w = parse(wide);
  ASSERT_FALSE(w.has_value());
  EXPECT_EQ(w.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(w.error().message.find("kMaxImportJoints"), std::string::npos) << w.error().message;
  EXPECT_EQ(w.error().pointer, "line " + std::to_string(6 + 5 * (kMaxImportJoints - 1)));

  std::string deep = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (std::size_t d = 0; d < kMaxImportDepth; ++d) deep += "JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  const auto n = parse(deep);
  ASSERT_FALSE(n.has_value());
  EXPECT_EQ(n.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(n.error().message.find("kMaxImportDepth"), std::string::npos) << n.error().message;
  EXPECT_EQ(n.error().pointer, "line " + std::to_string(6 + 4 * (kMaxImportDepth - 1)));
  // One level less is read.
  std::string ok = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (std::size_t d = 0; d + 1 < kMaxImportDepth; ++d) ok += "JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (std::size_t d = 0; d < kMaxImportDepth; ++d) ok += "}\n";
  ok += "MOTION\nFrames: 1\nFrame Time: 1\n5\n";
  const auto fine = parse(ok);
  EXPECT_TRUE(fine.has_value()) << fine.error().message;
}

TEST(Bvh, LooksLikeBvhOnlyWhenTheFirstWordIsHierarchy) {
  const auto looks = [](const std::string& s) {
    return looks_like_bvh(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  };
  EXPECT_TRUE(looks("\r\n  hierarchy\nROOT"));
  EXPECT_FALSE(looks("glTF"));
  EXPECT_FALSE(looks(""));
  EXPECT_FALSE(looks("HIERARCHYX"));
}

}  // namespace
}  // namespace anim::test
