// What the person at the terminal and a pipe's later stages see: an empty stdin from a failed stage,
// a .gltf on stdin without --base-dir, output names, in-place edits, progress only on a terminal.
#include <gtest/gtest.h>

#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kAssets = ANIM_ASSETS_DIR;
const std::string kFox = kAssets + "/Fox/glTF-Binary/Fox.glb";
const std::string kCesiumEmbedded = kAssets + "/CesiumMan/glTF-Embedded/CesiumMan.gltf";

TEST(Terminal, AnEmptyStdinSaysThePreviousStageFailed) {
  TempDir dir;
  const RunResult r = run("anim-retime --anim Nope '" + kFox + "' | anim-offset --by 1 -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 1);
  // Two lines: the real problem, then one short line from the stage that got nothing.
  EXPECT_EQ(line_count(r.err), 2) << r.err;
  EXPECT_NE(r.err.find("anim-retime: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("anim-offset: error: <stdin>: no input on stdin (did the previous stage fail?)\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  // The same stage with input succeeds.
  EXPECT_EQ(run("anim-offset --by 1 -o out.glb < '" + kFox + "'", dir.path()).exit_code, 0);
}

// An empty file was no stage's output: the error names it and says it is empty (the stdin message is
// for stdin alone), for the input and for a second file an option names.
TEST(Terminal, AnEmptyFileIsNamedAndSaidToBeEmpty) {
  TempDir dir;
  write_file_text(dir / "empty.glb", "");
  const RunResult r = run("anim-offset --by 1 empty.glb -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "anim-offset: error: empty.glb: empty file\n");
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  const RunResult other = run("track-concat --then-file empty.glb '" + kFox + "' --anim Walk -o out.glb", dir.path());
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("'empty.glb': empty file\n"), std::string::npos) << other.err;
  EXPECT_EQ(line_count(other.err), 1) << other.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(Terminal, StdinThatIsATerminalIsNotWaitedOn) {
  TempDir dir;
  // script(1) gives the tool a terminal as stdin, stdout and stderr.
  const RunResult r = run("script -qec \"anim-retime --scale 2\" /dev/null", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("anim-retime: error: no input file given, and stdin is a terminal"), std::string::npos) << r.out;
}

// A terminal on stdout is refused before the work: no -v line of the work, and the refusal rather
// than the work's own error (an unknown animation).
TEST(Terminal, AnImageOrBinaryGltfToATerminalIsRefusedBeforeTheWork) {
  TempDir dir;
  const RunResult image = run("script -qec \"anim-preview -v --anim Walk '" + kFox + "'\" /dev/null", dir.path());
  EXPECT_EQ(image.exit_code, 2);
  EXPECT_NE(image.out.find("anim-preview: error: refusing to write an image to a terminal: use -o FILE.png or a pipe"),
            std::string::npos)
      << image.out;
  EXPECT_EQ(image.out.find("drew"), std::string::npos) << image.out;
  EXPECT_EQ(line_count(image.out), 1) << image.out;
  const RunResult bad_anim = run("script -qec \"anim-preview --anim Fly '" + kFox + "'\" /dev/null", dir.path());
  EXPECT_EQ(bad_anim.exit_code, 2);
  EXPECT_NE(bad_anim.out.find("refusing to write an image to a terminal"), std::string::npos) << bad_anim.out;
  const RunResult glb = run("script -qec \"anim-retime --anim Nope --scale 2 '" + kFox + "'\" /dev/null", dir.path());
  EXPECT_EQ(glb.exit_code, 2);
  EXPECT_NE(glb.out.find("anim-retime: error: refusing to write binary glTF to a terminal"), std::string::npos)
      << glb.out;
}

TEST(Terminal, AGltfOnStdinWithRelativeBuffersNamesBaseDir) {
  TempDir dir;
  const std::string gltf = kAssets + "/CesiumMan/glTF/CesiumMan.gltf";
  const RunResult r = run("anim-retime --scale 2 < '" + gltf + "' -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_TRUE(is_error_line(r.err, "anim-retime",
                            {"<stdin>: /buffers/0/uri: cannot read 'CesiumMan_data.bin'", "give --base-dir DIR"}));
  const RunResult ok =
      run("anim-retime --scale 2 --base-dir '" + kAssets + "/CesiumMan/glTF' < '" + gltf + "' -o out.glb", dir.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(Terminal, OutputExtensionsAreCaseInsensitiveAndUnknownOnesRefused) {
  TempDir dir;
  const RunResult upper = run("anim-retime --scale 2 '" + kCesiumEmbedded + "' -o OUT.GLTF", dir.path());
  ASSERT_EQ(upper.exit_code, 0) << upper.err;
  EXPECT_EQ(read_file_text(dir / "OUT.GLTF").substr(0, 1), "{");
  EXPECT_TRUE(fs::exists(dir / "OUT.bin"));
  ASSERT_EQ(run("anim-retime --scale 2 '" + kCesiumEmbedded + "' -o OUT.GLB", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "OUT.GLB").substr(0, 4), "glTF");
  const RunResult zip = run("anim-retime --scale 2 '" + kCesiumEmbedded + "' -o out.zip", dir.path());
  EXPECT_EQ(zip.exit_code, 2);
  EXPECT_TRUE(is_error_line(zip.err, "anim-retime", {"cannot tell the output format from the name 'out.zip'"}));
  EXPECT_FALSE(fs::exists(dir / "out.zip"));
  const RunResult told = run("anim-retime --scale 2 --format glb '" + kCesiumEmbedded + "' -o out.zip", dir.path());
  EXPECT_EQ(told.exit_code, 0) << told.err;
  EXPECT_EQ(read_file_text(dir / "out.zip").substr(0, 4), "glTF");
}

TEST(Terminal, AGlbWrittenAsGltfPutsItsImagesInFiles) {
  TempDir dir;
  const RunResult r = run("anim-retime --scale 2 '" + kFox + "' -o fox.gltf", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file_text(dir / "fox.gltf");
  EXPECT_NE(json.find("\"uri\": \"fox-image0.png\""), std::string::npos);
  EXPECT_EQ(read_file_text(dir / "fox-image0.png").substr(1, 3), "PNG");
  EXPECT_TRUE(validates(dir.path(), {"fox.gltf"}));
}

TEST(Terminal, AnEmbeddedInputEditedInPlaceStaysEmbedded) {
  TempDir dir;
  fs::copy_file(kCesiumEmbedded, dir / "man.gltf");
  const RunResult r = run("anim-retime --scale 2 man.gltf -o man.gltf", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "man.bin"));
  EXPECT_NE(read_file_text(dir / "man.gltf").find("data:application/octet-stream;base64,"), std::string::npos);
  // Written elsewhere, a .gltf gets its .bin as before.
  ASSERT_EQ(run("anim-retime --scale 2 man.gltf -o other.gltf", dir.path()).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "other.bin"));
}

TEST(Terminal, ABatchShowsProgressOnlyOnATerminal) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const std::string batch = "anim-retime --scale 2 '" + kFox + "' '" + kCesiumEmbedded + "' -o out/";
  const RunResult piped = run(batch, dir.path());
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err, "");
  const RunResult tty = run("script -qec \"" + batch + "\" /dev/null", dir.path());
  ASSERT_EQ(tty.exit_code, 0) << tty.out;
  EXPECT_NE(tty.out.find("anim-retime: inputs 2/2"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find('\r'), std::string::npos);
}

TEST(Terminal, AMovingTargetSolveShowsProgressOnlyOnATerminal) {
  TempDir dir;
  const std::string solve =
      "ik-solve --effector Hand_R --target-node Hand_L --anim Walk " ANIM_SOURCE_DIR "/samples/walker.gltf -o ik.glb";
  const RunResult piped = run(solve, dir.path());
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find('\r'), std::string::npos);
  const std::string bytes = read_file_text(dir / "ik.glb");
  const RunResult tty = run("script -qec \"" + solve + "\" /dev/null", dir.path());
  ASSERT_EQ(tty.exit_code, 0) << tty.out;
  EXPECT_NE(tty.out.find("ik-solve: solving frames 31/31 (100%)"), std::string::npos) << tty.out;
  EXPECT_EQ(read_file_text(dir / "ik.glb"), bytes);  // the same output either way
  const RunResult quiet = run("script -qec \"" + solve + " -q\" /dev/null", dir.path());
  EXPECT_EQ(quiet.out.find("solving frames"), std::string::npos) << quiet.out;
}

}  // namespace
}  // namespace anim::test
