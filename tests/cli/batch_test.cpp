// Batches through the built tools: `tool IN... -o DIR/` writes DIR/<input's name> for each input in
// its own format, output bytes independent of --jobs, one failing input does not stop the others.
#include <gtest/gtest.h>

#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kAssets = ANIM_ASSETS_DIR;
const std::string kFox = kAssets + "/Fox/glTF-Binary/Fox.glb";
const std::string kCesiumEmbedded = kAssets + "/CesiumMan/glTF-Embedded/CesiumMan.gltf";
const std::string kRiggedSeparate = kAssets + "/RiggedSimple/glTF-Draco/RiggedSimple.gltf";

std::string inputs() { return "'" + kFox + "' '" + kCesiumEmbedded + "' '" + kRiggedSeparate + "'"; }

TEST(Batch, WritesEachInputUnderItsNameInItsOwnFormat) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const RunResult r = run("anim-retime --scale 2 " + inputs() + " -o out/", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(read_file_text(dir / "out/Fox.glb").substr(0, 4), "glTF");
  const std::string embedded = read_file_text(dir / "out/CesiumMan.gltf");
  EXPECT_NE(embedded.find("data:application/octet-stream;base64,"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out/CesiumMan.bin"));    // embedded stays embedded
  EXPECT_TRUE(fs::exists(dir / "out/RiggedSimple.bin"));  // a .gltf with its .bin stays so
  // Each output is the one a single run with the same format writes.
  ASSERT_EQ(run("anim-retime --scale 2 '" + kFox + "' -o fox.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(
      run("anim-retime --scale 2 --format embedded '" + kCesiumEmbedded + "' -o cesium.gltf", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "out/Fox.glb"), read_file_text(dir / "fox.glb"));
  EXPECT_EQ(embedded, read_file_text(dir / "cesium.gltf"));
  EXPECT_TRUE(validates(dir.path(), {"out/Fox.glb", "out/CesiumMan.gltf", "out/RiggedSimple.gltf"}));
}

TEST(Batch, OutputBytesDoNotDependOnJobs) {
  TempDir dir;
  fs::create_directory(dir / "one");
  fs::create_directory(dir / "two");
  const RunResult one = run("anim-offset --by 0.5 -v -j 1 " + inputs() + " -o one", dir.path());
  const RunResult two = run("anim-offset --by 0.5 -v --jobs 2 " + inputs() + " -o two/", dir.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(one.err, two.err);  // what each input reports comes in input order
  for (const char* name : {"Fox.glb", "CesiumMan.gltf", "RiggedSimple.gltf", "RiggedSimple.bin"})
    EXPECT_EQ(read_file_text(dir / "one" / name), read_file_text(dir / "two" / name)) << name;
}

TEST(Batch, AFailingInputIsReportedAndTheOthersAreStillWritten) {
  TempDir dir;
  fs::create_directory(dir / "out");
  write_file_text(dir / "broken.gltf", "{\"asset\": 7}");
  const RunResult r =
      run("anim-retime --scale 2 -j 2 '" + kFox + "' broken.gltf missing.glb '" + kCesiumEmbedded + "' -o out/",
          dir.path());
  EXPECT_EQ(r.exit_code, 1);  // the first failure's code, in input order: broken.gltf is bad input
  EXPECT_TRUE(fs::exists(dir / "out/Fox.glb"));
  EXPECT_TRUE(fs::exists(dir / "out/CesiumMan.gltf"));
  EXPECT_FALSE(fs::exists(dir / "out/broken.gltf"));
  EXPECT_FALSE(fs::exists(dir / "out/missing.glb"));
  const auto broken = r.err.find("anim-retime: error: broken.gltf: ");
  const auto missing = r.err.find("anim-retime: error: missing.glb: cannot read");
  ASSERT_NE(broken, std::string::npos) << r.err;
  ASSERT_NE(missing, std::string::npos) << r.err;
  EXPECT_LT(broken, missing);
  EXPECT_NE(r.err.find("anim-retime: 2 of 4 inputs failed\n"), std::string::npos) << r.err;
  EXPECT_EQ(line_count(r.err), 3);
}

TEST(Batch, FailFastStartsNoInputAfterTheFirstFailure) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const RunResult r =
      run("anim-retime --scale 2 -j 1 --fail-fast missing.glb '" + kFox + "' '" + kCesiumEmbedded + "' -o out/",
          dir.path());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_FALSE(fs::exists(dir / "out/Fox.glb"));
  EXPECT_NE(r.err.find("1 of 3 inputs failed (--fail-fast: 2 not started)"), std::string::npos) << r.err;
}

TEST(Batch, FormatRenamesTheOutputs) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const RunResult r = run("anim-retime --scale 2 --format gltf " + inputs() + " -o out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/Fox.gltf"));
  EXPECT_TRUE(fs::exists(dir / "out/Fox.bin"));
  EXPECT_TRUE(fs::exists(dir / "out/Fox-image0.png"));  // the GLB's texture, as a file beside the .bin
  EXPECT_TRUE(fs::exists(dir / "out/CesiumMan.bin"));
  EXPECT_TRUE(validates(dir.path(), {"out/Fox.gltf", "out/CesiumMan.gltf"}));
}

// Two .gltf inputs whose textures have one name and different bytes: in one output folder each
// output's side files are named after it, so neither overwrites the other's.
TEST(Batch, SideFilesOfOutputsInOneFolderHaveNamesOfTheirOwn) {
  TempDir dir;
  for (const std::string sub : {"a", "b", "out"}) fs::create_directory(dir / sub);
  const std::string fox = kAssets + "/Fox/glTF/";
  fs::copy_file(fox + "Fox.gltf", dir / "a/one.gltf");
  fs::copy_file(fox + "Fox.gltf", dir / "b/two.gltf");
  for (const std::string sub : {"a", "b"}) fs::copy_file(fox + "Fox.bin", dir / sub / "Fox.bin");
  fs::copy_file(fox + "Texture.png", dir / "a/Texture.png");
  fs::copy_file(kAssets + "/AnimatedCube/glTF/AnimatedCube_BaseColor.png", dir / "b/Texture.png");
  ASSERT_NE(read_file_text(dir / "a/Texture.png"), read_file_text(dir / "b/Texture.png"));
  const RunResult r = run("anim-retime --scale 2 a/one.gltf b/two.gltf -o out/", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/Texture.png"));
  EXPECT_EQ(read_file_text(dir / "out/one-Texture.png"), read_file_text(dir / "a/Texture.png"));
  EXPECT_EQ(read_file_text(dir / "out/two-Texture.png"), read_file_text(dir / "b/Texture.png"));
  for (const std::string name : {"one", "two"}) {
    const auto j = nlohmann::json::parse(read_file_text(dir / ("out/" + name + ".gltf")));
    EXPECT_EQ(j["images"][0]["uri"], name + "-Texture.png");
    EXPECT_EQ(j["buffers"][0]["uri"], name + ".bin");
  }
  EXPECT_TRUE(validates(dir.path(), {"out/one.gltf", "out/two.gltf"}));
  // Written again over the same folder, the names stay (no second prefix).
  ASSERT_EQ(run("anim-retime --scale 1 out/one.gltf out/two.gltf -o out/", dir.path()).exit_code, 0);
  const auto again = nlohmann::json::parse(read_file_text(dir / "out/one.gltf"));
  EXPECT_EQ(again["images"][0]["uri"], "one-Texture.png");
}

TEST(Batch, AnInfoBatchPrintsEachReportInInputOrder) {
  TempDir dir;
  const RunResult r = run("anim-info '" + kFox + "' '" + kCesiumEmbedded + "'", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RunResult fox = run("anim-info '" + kFox + "'", dir.path());
  const RunResult cesium = run("anim-info '" + kCesiumEmbedded + "'", dir.path());
  // One JSON array of the reports, in input order (tests/cli/anim_info_test.cpp has the rest).
  EXPECT_EQ(nlohmann::ordered_json::parse(r.out),
            nlohmann::ordered_json::array(
                {nlohmann::ordered_json::parse(fox.out), nlohmann::ordered_json::parse(cesium.out)}));
  fs::create_directory(dir / "info");
  ASSERT_EQ(run("anim-info --text '" + kFox + "' '" + kCesiumEmbedded + "' -o info/", dir.path()).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "info/Fox.glb.txt"));
  EXPECT_TRUE(fs::exists(dir / "info/CesiumMan.gltf.txt"));
}

TEST(Batch, RefusesWhatCannotBeABatch) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const RunResult no_folder = run("anim-retime --scale 2 " + inputs() + " -o one.glb", dir.path());
  EXPECT_EQ(no_folder.exit_code, 2);
  EXPECT_TRUE(is_error_line(no_folder.err, "anim-retime", {"3 inputs need -o DIR/", "not -o 'one.glb'"}));
  const RunResult missing_folder = run("anim-retime --scale 2 " + inputs() + " -o nowhere/", dir.path());
  EXPECT_EQ(missing_folder.exit_code, 2);
  EXPECT_TRUE(is_error_line(missing_folder.err, "anim-retime", {"'nowhere/' does not exist"}));
  const RunResult with_stdin = run("anim-retime --scale 2 - '" + kFox + "' -o out/", dir.path());
  EXPECT_EQ(with_stdin.exit_code, 2);
  EXPECT_TRUE(is_error_line(with_stdin.err, "anim-retime", {"stdin (-) cannot be an input of -o DIR/"}));
  const RunResult same_name =
      run("anim-retime --scale 2 '" + kCesiumEmbedded + "' '" + kAssets + "/CesiumMan/glTF/CesiumMan.gltf' -o out/",
          dir.path());
  EXPECT_EQ(same_name.exit_code, 2);
  EXPECT_TRUE(is_error_line(same_name.err, "anim-retime", {"would both write 'out/CesiumMan.gltf'"}));
  EXPECT_TRUE(fs::is_empty(dir / "out"));
}

TEST(Batch, OneInputIntoAFolderKeepsItsName) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const RunResult r = run("anim-retime --scale 2 '" + kCesiumEmbedded + "' -o out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/CesiumMan.gltf"));
  EXPECT_FALSE(fs::exists(dir / "out/CesiumMan.bin"));
}

}  // namespace
}  // namespace anim::test
