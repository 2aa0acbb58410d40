// anim-compress as a user runs it: dense bakes made small and still valid, the report, -v, byte
// identity, a pipe, and every rejection (one error line, exit 2, no output, the input untouched).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "libanim/gltf/animation_io.h"
#include "support/assets.h"
#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kFox = asset("Fox/glTF-Binary/Fox.glb").string();
const std::string kCesium = asset("CesiumMan/glTF-Binary/CesiumMan.glb").string();

std::size_t animation_bytes(const Document& doc) {
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < count_of(doc.json, "animations"); ++i)
    bytes += animation_data_bytes(doc, static_cast<int>(i));
  return bytes;
}

TEST(CompressCli, ADenseBakeBecomesSmallValidAndReportsWhatItDid) {
  TempDir dir;
  // anim-retime --fps 120 is the kind of dense input the tool is for.
  const RunResult r =
      run("anim-retime --fps 120 \"" + kCesium + "\" | anim-compress -v --quantize --report report.json -o small.glb",
          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(run("anim-retime --fps 120 \"" + kCesium + "\" -o dense.glb", dir.path()).exit_code, 0);
  const Document dense = load_asset(dir / "dense.glb"), small = load_asset(dir / "small.glb");
  EXPECT_LT(animation_bytes(small) * 4, animation_bytes(dense));
  EXPECT_TRUE(validates(dir.path(), {"small.glb"}));
  // Everything but the animation data passes through.
  EXPECT_EQ(small.json["nodes"], dense.json["nodes"]);
  EXPECT_EQ(small.json["materials"], dense.json["materials"]);
  EXPECT_EQ(small.json["skins"], dense.json["skins"]);
  const nlohmann::json report = nlohmann::json::parse(read_file_text(dir / "report.json"));
  ASSERT_EQ(report["animations"].size(), 1u);
  const auto& a = report["animations"][0];
  EXPECT_EQ(a["bytes_before"].get<std::size_t>(), animation_bytes(dense));
  EXPECT_EQ(a["bytes_after"].get<std::size_t>(), animation_bytes(small));
  EXPECT_LE(a["max_error"].get<double>(), report["tolerance"].get<double>());
  EXPECT_GT(a["keys_before"].get<std::size_t>(), a["keys_after"].get<std::size_t>());
  EXPECT_TRUE(report["quantize"].get<bool>());
  EXPECT_NEAR(report["tolerance"].get<double>(), 1e-4 * report["model_size"].get<double>(), 1e-12);
  // -v: one line per animation with keys, bytes and the error.
  EXPECT_NE(r.err.find("anim-compress: compressed #0: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" keys, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of the tolerance"), std::string::npos) << r.err;
}

TEST(CompressCli, SameInputSameBytesAndEveryAnimationOfFox) {
  TempDir dir;
  ASSERT_EQ(run("anim-compress --tolerance 0.05 \"" + kFox + "\" -o a.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("cat \"" + kFox + "\" | anim-compress --tolerance 0.05 > b.glb", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "a.glb"), read_file_text(dir / "b.glb"));
  const Document before = load_asset(kFox), after = load_asset(dir / "a.glb");
  EXPECT_LT(animation_bytes(after), animation_bytes(before));
  ASSERT_EQ(after.json["animations"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(after.json["animations"][i]["name"], before.json["animations"][i]["name"]);
  EXPECT_EQ(after.json["images"], before.json["images"]);
  EXPECT_TRUE(validates(dir.path(), {"a.glb"}));
}

TEST(CompressCli, AnimSelectsOneAndTheOthersStayAsTheyWere) {
  TempDir dir;
  ASSERT_EQ(
      run("anim-compress --anim Walk --quantize --tolerance 0.05 \"" + kFox + "\" -o walk.glb", dir.path()).exit_code,
      0);
  const Document before = load_asset(kFox), after = load_asset(dir / "walk.glb");
  // The same keys (accessors may be renumbered once Walk's old ones are gone).
  for (const int index : {0, 2}) {
    auto a = read_clip(after, index), b = read_clip(before, index);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->tracks.size(), b->tracks.size());
    for (std::size_t t = 0; t < a->tracks.size(); ++t) {
      EXPECT_EQ(a->tracks[t].times, b->tracks[t].times);
      EXPECT_EQ(a->tracks[t].values, b->tracks[t].values);
    }
  }
  EXPECT_LT(animation_data_bytes(after, 1), animation_data_bytes(before, 1));
}

// A GLB's JSON chunk length (its bytes 12-15, little-endian).
std::size_t glb_json_bytes(const fs::path& glb) {
  const std::string bytes = read_file_text(glb);
  std::size_t length = 0;
  for (int i = 3; i >= 0; --i) length = length * 256 + static_cast<unsigned char>(bytes.at(12 + i));
  return length;
}

// The report and -v give the input's and the output's file sizes as they are on disk (a .gltf's
// .bin too), and the file shrinks with the animation data: its binary chunk by at least the bytes
// saved (no byte nothing references), the whole file too on CesiumMan; on Fox the JSON grows (the
// time accessors of reduced tracks, `normalized` on quantised outputs: docs/compress.md).
TEST(CompressCli, ReportsFileSizesAndTheFileShrinks) {
  TempDir dir;
  for (const std::string& input : {kFox, kCesium}) {
    SCOPED_TRACE(input);
    const RunResult r =
        run("anim-compress -v --quantize --report report.json \"" + input + "\" -o small.glb", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(read_file_text(dir / "report.json"));
    const std::size_t in = fs::file_size(input), out = fs::file_size(dir / "small.glb");
    EXPECT_EQ(report["input_file_bytes"].get<std::size_t>(), in);
    EXPECT_EQ(report["output_file_bytes"].get<std::size_t>(), out);
    std::size_t before = 0, after = 0;
    for (const auto& a : report["animations"]) {
      before += a["bytes_before"].get<std::size_t>();
      after += a["bytes_after"].get<std::size_t>();
    }
    EXPECT_NE(r.err.find("anim-compress: file " + std::to_string(in) + " -> " + std::to_string(out) +
                         " bytes (animation data " + std::to_string(before) + " -> " + std::to_string(after) + ")"),
              std::string::npos)
        << r.err;
    EXPECT_LT(out, in);
    const std::size_t json_in = glb_json_bytes(input), json_out = glb_json_bytes(dir / "small.glb");
    EXPECT_GE((in - json_in) - (out - json_out), before - after) << "the binary chunk";
    if (input == kCesium) {
      EXPECT_GE(in - out, before - after) << "the whole file";
    }
  }
  // A .gltf output: its .bin counts too.
  const RunResult split = run("anim-compress --report report.json \"" + kCesium + "\" -o split.gltf", dir.path());
  ASSERT_EQ(split.exit_code, 0) << split.err;
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    if (entry.path().stem() == "split" || entry.path().extension() == ".png" || entry.path().extension() == ".jpg")
      files += fs::file_size(entry.path());
  const nlohmann::json report = nlohmann::json::parse(read_file_text(dir / "report.json"));
  EXPECT_EQ(report["output_file_bytes"].get<std::size_t>(), files);
  EXPECT_TRUE(validates(dir.path(), {"small.glb", "split.gltf"}));
}

// Fox's Walk baked into morph-target vertex animation (bake-skin --frames), only that kept: baked.glb.
void bake_fox_walk(const TempDir& dir) {
  ASSERT_EQ(run("bake-skin -q --frames --anim Walk \"" + kFox +
                    "\" | anim-prune --keep-anim Walk --drop-skins --drop-unused -o baked.glb",
                dir.path())
                .exit_code,
            0);
}

// The bake -> prune -> compress recipe: bake-skin --frames writes weights of exactly 0 and 1, which
// --quantize stores as normalised unsigned bytes (a quarter of their floats), and the file stays valid.
TEST(CompressCli, BakedFrameWeightsBecomeBytes) {
  TempDir dir;
  ASSERT_NO_FATAL_FAILURE(bake_fox_walk(dir));
  const RunResult r = run("anim-compress --quantize --report report.json baked.glb -o small.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(validates(dir.path(), {"small.glb"}));
  const Document baked = load_asset(dir / "baked.glb"), small = load_asset(dir / "small.glb");
  const auto output_of = [](const Document& doc) {
    return doc.json["accessors"][doc.json["animations"][0]["samplers"][0]["output"].get<int>()];
  };
  ASSERT_EQ(output_of(baked)["componentType"], 5126);
  EXPECT_EQ(output_of(small)["componentType"], 5121);
  EXPECT_TRUE(output_of(small).value("normalized", false));
  EXPECT_EQ(read_clip(small, 0)->tracks[0].values, read_clip(baked, 0)->tracks[0].values) << "0 and 1 are exact";
  // 23 frames of 21 weights: 23 times and 483 values, 4 bytes each before, one byte a value after.
  EXPECT_EQ(animation_bytes(baked), 23 * 4 + 483 * 4u);
  EXPECT_EQ(animation_bytes(small), 23 * 4 + 483 * 1u);
}

// At a loose bound every rotation fits a normalised signed byte (a quarter of its float), checked
// in world space like any other storage, and the file stays valid.
TEST(CompressCli, RotationsTakeSignedBytesWhereTheBoundAllowsIt) {
  TempDir dir;
  const RunResult r = run(
      "anim-compress --quantize --tolerance 0.05 --report report.json \"" + kCesium + "\" -o small.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(validates(dir.path(), {"small.glb"}));
  const Document small = load_asset(dir / "small.glb");
  int bytes = 0;
  for (const auto& channel : small.json["animations"][0]["channels"]) {
    if (channel["target"]["path"] != "rotation") continue;
    const auto& output =
        small.json["accessors"]
                  [small.json["animations"][0]["samplers"][channel["sampler"].get<int>()]["output"].get<int>()];
    bytes += output["componentType"] == 5120 && output.value("normalized", false);
  }
  EXPECT_GT(bytes, 0);
  const nlohmann::json report = nlohmann::json::parse(read_file_text(dir / "report.json"));
  EXPECT_LE(report["max_error"].get<double>(), 0.05);
}

// -v names the largest morph-weight error beside the position error (a bake has no moving node, so
// the position error is 0), as the report gives it; a tolerance over the model's size is a warning.
TEST(CompressCli, VerboseNamesTheMorphWeightErrorAndAHugeToleranceWarns) {
  TempDir dir;
  ASSERT_NO_FATAL_FAILURE(bake_fox_walk(dir));
  const RunResult r = run("anim-compress -v --tolerance 100 --report report.json baked.glb -o small.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(read_file_text(dir / "report.json"));
  const auto& a = report["animations"][0];
  const double morph = a["max_morph_error"].get<double>();
  ASSERT_GT(morph, 1.0) << "the bake's weights moved: some vertex moved by up to the tolerance";
  EXPECT_LE(morph, 100.0);
  EXPECT_EQ(a["max_morph_error_node_name"], "fox");
  EXPECT_EQ(a["max_error"].get<double>(), 0.0);
  char expected[96];
  std::snprintf(expected, sizeof expected,
                "largest error 0 (0.00 of the tolerance 100), largest morph-weight error "
                "%.3g (%.2f)",
                morph, morph / 100.0);
  EXPECT_NE(r.err.find(expected), std::string::npos) << expected << "\n" << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << "100 is under the model's size (about 183)";
  // An animation without weights says nothing of them.
  const RunResult fox = run("anim-compress -v --anim Walk --tolerance 0.5 \"" + kFox + "\" -o fox.glb", dir.path());
  ASSERT_EQ(fox.exit_code, 0) << fox.err;
  EXPECT_EQ(fox.err.find("morph"), std::string::npos) << fox.err;
  // Over the model's size: a warning (with the flag's name), the output still written; -q hides it.
  const RunResult huge = run("anim-compress --tolerance 1000 baked.glb -o huge.glb", dir.path());
  ASSERT_EQ(huge.exit_code, 0) << huge.err;
  EXPECT_EQ(line_count(huge.err), 1) << huge.err;
  EXPECT_EQ(
      huge.err.rfind("anim-compress: warning: baked.glb: --tolerance 1000 is larger than the whole model (183.", 0), 0u)
      << huge.err;
  EXPECT_TRUE(fs::exists(dir / "huge.glb"));
  EXPECT_TRUE(validates(dir.path(), {"huge.glb"}));
  EXPECT_EQ(run("anim-compress -q --tolerance 1000 baked.glb -o quiet.glb", dir.path()).err, "");
}

struct Rejection {
  std::string args;
  std::string message;
};

TEST(CompressCli, BadOptionsAreOneLineUsageErrorsWithNoOutput) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const std::string original = read_file_text(dir / "in.gltf");
  const std::vector<Rejection> rejections = {
      {"--tolerance 0", "--tolerance must be a positive distance, not 0"},
      {"--tolerance -1", "--tolerance must be a positive distance, not -1"},
      {"--tolerance nan", "--tolerance: 'nan' is not a decimal number"},
      {"--distance -0.5", "--distance must be a distance >= 0, not -0.5"},
      {"--angle-tolerance 0", "--angle-tolerance must be an angle in (0, 180] degrees, not 0"},
      {"--angle-tolerance 181", "--angle-tolerance must be an angle in (0, 180] degrees, not 181"},
      {"--anim Nope", "no animation 'Nope': the file has 1 animation (#0 'Turn')"},
      {"--tolerance x", "--tolerance"},
  };
  for (const Rejection& bad : rejections) {
    SCOPED_TRACE(bad.args);
    const RunResult r = run("anim-compress " + bad.args + " in.gltf -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(is_error_line(r.err, "anim-compress", {bad.message})) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
    EXPECT_EQ(read_file_text(dir / "in.gltf"), original);
  }
  // The baseline: the same file and valid options.
  const RunResult ok =
      run("anim-compress --tolerance 0.01 --distance 0 --angle-tolerance 1 in.gltf -o out.glb", dir.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
}

TEST(CompressCli, AFileWithoutAnimationsPassesThrough) {
  TempDir dir;
  nlohmann::ordered_json j = fixture_json();
  j.erase("animations");
  write_file_text(dir / "still.gltf", j.dump());
  const RunResult r = run("anim-compress -v still.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
}

}  // namespace
}  // namespace anim::test
