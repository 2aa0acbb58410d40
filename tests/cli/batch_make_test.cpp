// pipelines/batch.mk through GNU make and the built tools: 200 generated rigs, every output valid, a
// second run rebuilds nothing, a touched input (or tool, or a new PIPELINE) rebuilds exactly what it
// feeds, and the bytes do not depend on -j.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "libanim/gltf/document.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kMake = "make --no-print-directory -f " ANIM_SOURCE_DIR "/pipelines/batch.mk";
constexpr int kRigs = 200;

std::string rig_name(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "rig-%03d", i);
  return name;
}

// `count` variants of the sample rig as in/rig-NNN.gltf (make-sample-rig --variant, one process each).
void make_rigs(const TempDir& dir, int count) {
  ASSERT_TRUE(fs::exists(ANIM_BIN_DIR "/make-sample-rig"))
      << "build make-sample-rig (cmake --build . --target programs)";
  fs::create_directories(dir / "in");
  std::string command;
  for (int i = 1; i <= count; ++i)
    command += "make-sample-rig --variant " + std::to_string(i) + " in/" + rig_name(i) + ".gltf && ";
  const RunResult r = run(command + "true", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

std::map<std::string, fs::file_time_type> mtimes(const fs::path& folder) {
  std::map<std::string, fs::file_time_type> out;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".glb") out[e.path().filename().string()] = e.last_write_time();
  return out;
}

TEST(BatchMake, TwoHundredRigsOnceThenNothingThenOnlyTheTouchedOne) {
  TempDir dir;
  make_rigs(dir, kRigs);
  const std::string batch = kMake + " IN=in/ BIN=" ANIM_BIN_DIR;
  const RunResult first = run(batch + " -j2 OUT=out/", dir.path());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(line_count(first.out), kRigs) << "one line per output";

  // Every output is a GLB that libanim reads back; five of them go through the Khronos validator.
  for (int i = 1; i <= kRigs; ++i) {
    const std::string out = read_file_text(dir / ("out/" + rig_name(i) + ".glb"));
    ASSERT_EQ(out.substr(0, 4), "glTF") << rig_name(i);
    auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(out.data()), out.size()),
                              [](const std::string&) -> Result<Bytes> { return io_error("no side files"); });
    EXPECT_TRUE(doc.has_value()) << rig_name(i) << ": " << (doc ? "" : doc.error().message);
  }
  std::vector<std::string> sample;
  for (int i : {1, 50, 99, 150, 200}) sample.push_back("out/" + rig_name(i) + ".glb");
  EXPECT_TRUE(validates(dir.path(), sample));

  // A second run does nothing.
  const auto before = mtimes(dir / "out");
  ASSERT_EQ(before.size(), static_cast<std::size_t>(kRigs));
  const RunResult again = run(batch + " -j2 OUT=out/", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("Nothing to be done"), std::string::npos) << again.out;
  EXPECT_EQ(mtimes(dir / "out"), before);

  // A touched input rebuilds its output only.
  fs::last_write_time(dir / "in/rig-042.gltf", fs::file_time_type::clock::now());
  const RunResult touched = run(batch + " -j2 OUT=out/", dir.path());
  ASSERT_EQ(touched.exit_code, 0) << touched.err;
  EXPECT_EQ(touched.out, "out/rig-042.glb\n");
  const auto after = mtimes(dir / "out");
  for (const auto& [name, time] : after) EXPECT_EQ(time != before.at(name), name == "rig-042.glb") << name;

  // -j1 writes the same bytes as -j2.
  const RunResult serial = run(batch + " -j1 OUT=serial/", dir.path());
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  for (int i = 1; i <= kRigs; ++i) {
    const std::string name = rig_name(i) + ".glb";
    EXPECT_EQ(read_file_text(dir / ("serial/" + name)), read_file_text(dir / ("out/" + name))) << name;
  }
}

TEST(BatchMake, ANewToolOrPipelineRebuildsEverythingAndAFailureLeavesNoOutput) {
  TempDir dir;
  make_rigs(dir, 3);
  // A private copy of the tool, so that touching it touches nothing other tests use.
  fs::create_directories(dir / "bin");
  fs::copy_file(ANIM_BIN_DIR "/anim-retime", dir / "bin/anim-retime");
  const std::string batch = kMake + " IN=in/ OUT=out/ BIN=bin";
  ASSERT_EQ(run(batch, dir.path()).exit_code, 0);
  const std::string first = read_file_text(dir / "out/rig-001.glb");

  fs::last_write_time(dir / "bin/anim-retime", fs::file_time_type::clock::now());
  const RunResult new_tool = run(batch, dir.path());
  ASSERT_EQ(new_tool.exit_code, 0) << new_tool.err;
  EXPECT_EQ(line_count(new_tool.out), 3) << new_tool.out;
  EXPECT_EQ(read_file_text(dir / "out/rig-001.glb"), first) << "same tool bytes, same output";

  const RunResult new_pipeline = run(batch + " FPS=10", dir.path());
  ASSERT_EQ(new_pipeline.exit_code, 0) << new_pipeline.err;
  EXPECT_EQ(line_count(new_pipeline.out), 3) << new_pipeline.out;
  EXPECT_NE(read_file_text(dir / "out/rig-001.glb"), first) << "10 keys per second, not 30";
  EXPECT_NE(run(batch + " FPS=10", dir.path()).out.find("Nothing to be done"), std::string::npos);

  // The baseline above succeeds; a stage that refuses fails the batch and leaves no output.
  const RunResult failed = run(batch + " FPS=-1", dir.path());
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_NE(failed.err.find("anim-retime: error: --fps"), std::string::npos) << failed.err;
  for (const auto& e : fs::directory_iterator(dir / "out")) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  EXPECT_FALSE(fs::exists(dir / "out/rig-001.glb")) << "the failed rule removes its stale output";
}

// make splits words at spaces: a path with one is refused before anything runs, in one line that
// says so (not "some NAME.gltf and NAME.glb share a folder"), whether in IN or under it.
TEST(BatchMake, PathsWithSpacesAreRefusedInOneLine) {
  TempDir dir;
  fs::create_directories(dir / "in/my rigs");
  fs::create_directories(dir / "spaced in");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/walker.gltf", dir / "in/my rigs/walker.gltf");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/walker.gltf", dir / "spaced in/walker.gltf");
  for (const std::string& in : {std::string("IN=in/"), std::string("IN=\"spaced in/\"")}) {
    const RunResult r = run(kMake + " " + in + " OUT=out/ BIN=" ANIM_BIN_DIR, dir.path());
    EXPECT_NE(r.exit_code, 0) << in;
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("batch.mk: paths with spaces are not supported"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("share a folder"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out/my rigs/walker.glb"));
  }
  EXPECT_NE(run(kMake + " IN=in/ OUT=out/ BIN=" ANIM_BIN_DIR, dir.path()).err.find("'in/my rigs/walker.gltf'"),
            std::string::npos);
}

// An empty asset fails its rule naming it and saying it is empty; the others are still made (-k).
TEST(BatchMake, AnEmptyAssetIsNamed) {
  TempDir dir;
  make_rigs(dir, 1);
  write_file_text(dir / "in/empty.glb", "");
  const RunResult r = run(kMake + " -k IN=in/ OUT=out/ BIN=" ANIM_BIN_DIR, dir.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("batch.mk: error: in/empty.glb: empty file\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("no input on stdin"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/empty.glb"));
  EXPECT_TRUE(fs::exists(dir / "out/rig-001.glb"));
}

}  // namespace
}  // namespace anim::test
