// anim-compress against an independent measure: three.js's AnimationMixer
// (tests/reference/threejs_joint_error.mjs) plays the input and the compressed output at 240 Hz, and
// no node's world position may differ by more than --tolerance; the output must hold fewer animation
// bytes (sampler input and output accessors, read from the files' JSON by the script).
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <tuple>

#include <nlohmann/json.hpp>

#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kMeasure = "node " ANIM_SOURCE_DIR "/tests/reference/threejs_joint_error.mjs";

// Allowed on top of --tolerance, as a fraction of the model's size: three.js holds key times and values
// as float32 (2^-24 relative, ~6e-8) and chains a node's world matrix through up to ~20 parents, while
// anim-compress measures its own error in float32 too; 1e-6 of the model's size covers both roundings
// with room, and stays 100 times below the default tolerance (1e-4 of the size).
constexpr double kFloatSlack = 1e-6;

struct Measured {
  nlohmann::json report;  // anim-compress --report
  nlohmann::json three;   // threejs_joint_error.mjs: output against input
};

// Compresses `input` (relative to `dir` or absolute) into `output` with `flags`, then measures the
// output against the input with three.js. Failures are recorded; the JSON is empty then.
Measured compress_and_measure(const TempDir& dir, const std::string& input, const std::string& flags,
                              const std::string& output) {
  Measured m;
  const RunResult r =
      run("anim-compress " + flags + " --report " + output + ".json " + input + " -o " + output, dir.path());
  EXPECT_EQ(r.exit_code, 0) << flags << " " << input << ": " << r.err;
  if (r.exit_code != 0) return m;
  m.report = nlohmann::json::parse(read_file_text(dir / (output + ".json")), nullptr, false);
  EXPECT_FALSE(m.report.is_discarded()) << output << ".json is not JSON";
  const RunResult three = run(kMeasure + " " + input + " " + output, dir.path());
  EXPECT_EQ(three.exit_code, 0) << three.err;
  if (three.exit_code == 0) m.three = nlohmann::json::parse(three.out);
  return m;
}

enum class Gain { kSmaller, kNoLarger };

// The error bound holds as three.js plays the output, and the output is smaller (or, for `kNoLarger`,
// not larger).
void expect_bound_and_smaller(const Measured& m, const std::string& what, Gain gain = Gain::kSmaller) {
  if (m.report.is_discarded() || m.report.is_null() || m.three.is_null()) return;  // already failed
  const double tolerance = m.report.at("tolerance").get<double>();
  const double size = m.three.at("model_size").get<double>();
  const double error = m.three.at("max_error").get<double>();
  const double bytes_before = m.three.at("bytes_original").get<double>();
  const double bytes_after = m.three.at("bytes_other").get<double>();
  EXPECT_LE(error, tolerance + kFloatSlack * size)
      << what << ": three.js measures " << error << ", --tolerance " << tolerance << " (model size " << size << ")";
  if (gain == Gain::kSmaller)
    EXPECT_LT(bytes_after, bytes_before) << what;
  else
    EXPECT_LE(bytes_after, bytes_before) << what;
  // The tool's own measure must not claim more accuracy than three.js finds beyond the float slack.
  EXPECT_LE(m.report.at("max_error").get<double>(), tolerance + kFloatSlack * size) << what;
  std::printf(
      "[ measured ] %-34s bytes %7.0f -> %7.0f (%5.1f%%)  three.js error %.3g = %.3g of %.4g "
      "(tolerance %.3g, anim-compress says %.3g)\n",
      what.c_str(), bytes_before, bytes_after, 100.0 * bytes_after / bytes_before, error, error / size, size, tolerance,
      m.report.at("max_error").get<double>());
}

struct Input {
  const char* name;
  std::string path;
  // Without --quantize: InterpolationTest's 5-key tracks are STEP (kept exactly), CUBICSPLINE (that
  // LINEAR keys would rebuild only in more bytes) and LINEAR with a corner at every key, so keys may
  // all stay (measured: 1100 B before and after).
  Gain without_quantize = Gain::kSmaller;
};

const std::vector<Input>& shared_inputs() {
  static const std::vector<Input> inputs = {
      {"Fox", asset("Fox/glTF-Binary/Fox.glb").string()},
      {"CesiumMan", asset("CesiumMan/glTF-Binary/CesiumMan.glb").string()},
      {"RiggedFigure", asset("RiggedFigure/glTF-Binary/RiggedFigure.glb").string()},
      {"InterpolationTest", asset("InterpolationTest/glTF-Binary/InterpolationTest.glb").string(), Gain::kNoLarger},
  };
  return inputs;
}

// The parameter's name: letters, digits and '_' only.
std::string test_name(std::string text) {
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return text;
}

// One test per asset and flags, so that CTest runs them in parallel.
class DefaultToleranceOnSharedAssets : public ::testing::TestWithParam<std::tuple<std::size_t, std::string>> {};

TEST_P(DefaultToleranceOnSharedAssets, HoldsInThreeJs) {
  const auto& [which, flags] = GetParam();
  const Input& input = shared_inputs()[which];
  TempDir dir;
  const Measured m = compress_and_measure(dir, input.path, flags, "out.glb");
  expect_bound_and_smaller(m, std::string(input.name) + " " + flags,
                           flags.empty() ? input.without_quantize : Gain::kSmaller);
  EXPECT_TRUE(validates(dir.path(), {"out.glb"})) << input.name << " " << flags;
}

INSTANTIATE_TEST_SUITE_P(CompressReference, DefaultToleranceOnSharedAssets,
                         ::testing::Combine(::testing::Range<std::size_t>(0, shared_inputs().size()),
                                            ::testing::Values("", "--quantize")),
                         [](const auto& info) {
                           return test_name(std::string(shared_inputs()[std::get<0>(info.param)].name) +
                                            std::get<1>(info.param));
                         });

// Dense inputs: a key per 1/120 s on every joint (anim-retime --fps), and an anim-mix blend with
// fades and the key pairs it writes where the Run action switches on and off. Each is made by the
// test that compresses it.
struct DenseBake {
  const char* name;
  std::string command;  // writes NAME.glb
};

const std::vector<DenseBake>& dense_bakes() {
  static const std::vector<DenseBake> bakes = {
      {"fox120", "anim-retime --fps 120 " + asset("Fox/glTF-Binary/Fox.glb").string() + " -o fox120.glb"},
      {"cesium120",
       "anim-retime --fps 120 " + asset("CesiumMan/glTF-Binary/CesiumMan.glb").string() + " -o cesium120.glb"},
      {"mix",
       "anim-mix --layer Walk:cycle --layer Run:action,start=0.5,fade-in=0.25,fade-out=0.3 --duration 3 "
       "--fps 60 " +
           asset("Fox/glTF-Binary/Fox.glb").string() + " -o mix.glb"},
  };
  return bakes;
}

class DefaultToleranceOnDenseBakes : public ::testing::TestWithParam<std::tuple<std::size_t, std::string>> {};

TEST_P(DefaultToleranceOnDenseBakes, HoldsInThreeJs) {
  const auto& [which, flags] = GetParam();
  const DenseBake& bake = dense_bakes()[which];
  TempDir dir;
  ASSERT_EQ(run(bake.command, dir.path()).exit_code, 0) << bake.command;
  const std::string input = std::string(bake.name) + ".glb";
  expect_bound_and_smaller(compress_and_measure(dir, input, flags, "c-" + input), input + " " + flags);
}

INSTANTIATE_TEST_SUITE_P(CompressReference, DefaultToleranceOnDenseBakes,
                         ::testing::Combine(::testing::Range<std::size_t>(0, dense_bakes().size()),
                                            ::testing::Values("", "--quantize")),
                         [](const auto& info) {
                           return test_name(std::string(dense_bakes()[std::get<0>(info.param)].name) +
                                            std::get<1>(info.param));
                         });

TEST(CompressReference, StatedToleranceHoldsInThreeJs) {
  // An absolute --tolerance, 20 times the default: the bound follows it, and the output is no larger
  // than at the default.
  TempDir dir;
  ASSERT_EQ(run("anim-retime --fps 120 " + asset("Fox/glTF-Binary/Fox.glb").string() + " -o fox120.glb", dir.path())
                .exit_code,
            0);
  const Measured base = compress_and_measure(dir, "fox120.glb", "", "default.glb");
  ASSERT_FALSE(base.report.is_null() || base.report.is_discarded() || base.three.is_null());
  const double loose = 20 * base.report.at("tolerance").get<double>();
  char flags[64];
  std::snprintf(flags, sizeof flags, "--tolerance %.9g", loose);
  for (const std::string extra : {"", " --quantize"}) {
    const Measured m = compress_and_measure(dir, "fox120.glb", flags + extra, "loose.glb");
    if (m.report.is_null() || m.three.is_null()) continue;
    EXPECT_NEAR(m.report.at("tolerance").get<double>(), loose, 1e-6 * loose);
    expect_bound_and_smaller(m, std::string("fox120.glb ") + flags + extra);
    EXPECT_LE(m.three.at("bytes_other").get<double>(), base.three.at("bytes_other").get<double>()) << extra;
  }
}

}  // namespace
}  // namespace anim::test
