// Output targets through the built tools: devices and FIFOs written straight through, symlinks'
// targets replaced, modes kept, no folder created, side files kept inside the output's folder.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <thread>

#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

mode_t mode_of(const fs::path& path) {
  struct stat st {};
  EXPECT_EQ(::lstat(path.c_str(), &st), 0) << path;
  return st.st_mode;
}

// Names in `dir` (not recursive) other than the test runner's dot files; temp files are dot files
// too, so they are listed separately by temp_files.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::erase_if(names, [](const std::string& n) { return n == ".stdin" || n == ".stdout" || n == ".stderr"; });
  return names;
}

// Reads a FIFO on another thread while a tool writes it. If the tool never opens the FIFO, finish()
// opens it for writing itself so the reader sees end of file: the test cannot hang on a bug.
class FifoReader {
 public:
  explicit FifoReader(fs::path path) : path_(std::move(path)) {
    thread_ = std::thread([this] {
      const int fd = ::open(path_.c_str(), O_RDONLY);
      if (fd < 0) return;
      char buffer[65536];
      ssize_t n;
      while ((n = ::read(fd, buffer, sizeof buffer)) > 0) bytes_.append(buffer, static_cast<std::size_t>(n));
      ::close(fd);
    });
  }
  std::string finish() {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);  // fails (ENXIO) once the reader is gone
    if (fd >= 0) ::close(fd);
    thread_.join();
    return bytes_;
  }

 private:
  fs::path path_;
  std::string bytes_;
  std::thread thread_;
};

TEST(OutputTarget, FifoIsWrittenStraightThroughAndStaysAFifo) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  ASSERT_EQ(::mkfifo((dir / "out.glb").c_str(), 0600), 0);
  FifoReader reader(dir / "out.glb");
  const RunResult r = run("anim-retime --scale 2 in.gltf -o out.glb", dir.path());
  const std::string got = reader.finish();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(got.substr(0, 4), "glTF");
  EXPECT_TRUE(S_ISFIFO(mode_of(dir / "out.glb")));
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"in.gltf", "out.glb"})) << "no temp file";

  // A text report goes through a FIFO the same way.
  FifoReader text_reader(dir / "out.glb");
  const RunResult info = run("anim-info in.gltf -o out.glb", dir.path());
  const std::string text = text_reader.finish();
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(text.front(), '{');
  EXPECT_TRUE(S_ISFIFO(mode_of(dir / "out.glb")));
}

// A private device node (root only) stands in for /dev/null first: if the tools renamed a file over
// a device, this test would find out on a node of its own before ever writing /dev/null.
TEST(OutputTarget, DevicesAreWrittenInPlaceAndStayDevices) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  if (::mknod((dir / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    const RunResult r = run("anim-retime in.gltf -q -o null", dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(S_ISCHR(mode_of(dir / "null"))) << "the private device node was replaced";
  } else if (::geteuid() == 0) {
    FAIL() << "mknod failed as root";
  }
  fs::create_symlink("/dev/null", dir / "null-link");
  const RunResult through_link = run("anim-retime in.gltf -q -o null-link", dir.path());
  EXPECT_EQ(through_link.exit_code, 0) << through_link.err;
  EXPECT_TRUE(fs::is_symlink(dir / "null-link"));
  ASSERT_TRUE(S_ISCHR(mode_of("/dev/null")));

  const RunResult null = run("anim-retime in.gltf -q -o /dev/null", dir.path());
  EXPECT_EQ(null.exit_code, 0) << null.err;
  EXPECT_TRUE(null.err.empty()) << null.err;
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));

  // /dev/full takes no bytes: an I/O error, and it stays a device.
  for (const std::string tool : {"anim-retime", "anim-info"}) {
    const RunResult full = run(tool + " in.gltf -q -o /dev/full", dir.path());
    EXPECT_EQ(full.exit_code, 3) << tool << ": " << full.err;
    EXPECT_TRUE(is_error_line(full.err, tool, {"cannot write '/dev/full'", "No space left on device"}));
    EXPECT_TRUE(S_ISCHR(mode_of("/dev/full")));
  }
  EXPECT_EQ(names_in(dir.path()).size(), fs::exists(dir / "null") ? 3u : 2u) << "no temp file";
}

TEST(OutputTarget, GltfWithSideFilesOntoANonRegularFileIsAUsageError) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  ASSERT_EQ(::mkfifo((dir / "out.gltf").c_str(), 0600), 0);
  for (const std::string target : {"out.gltf", "/dev/null"}) {
    const RunResult r = run("anim-retime --format gltf in.gltf -o " + target, dir.path());
    EXPECT_EQ(r.exit_code, 2) << target << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-retime", {"--format gltf", "not a regular file", "--format embedded"}));
  }
  EXPECT_TRUE(S_ISFIFO(mode_of(dir / "out.gltf")));
  EXPECT_FALSE(fs::exists(dir / "out.bin"));
  EXPECT_FALSE(fs::exists(dir / "null.bin"));
}

TEST(OutputTarget, DevStdoutWritesTheToolsOwnStdout) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  const RunResult piped = run("anim-retime in.gltf -q -o /dev/stdout | head -c 4", dir.path());
  EXPECT_EQ(piped.out, "glTF");
  const RunResult redirected = run("anim-retime in.gltf -q -o /dev/stdout > got.glb", dir.path());
  EXPECT_EQ(redirected.exit_code, 0) << redirected.err;
  EXPECT_EQ(read_file_text(dir / "got.glb").substr(0, 4), "glTF");
  // Appending redirections are kept: the shell's descriptor is written, not a new file.
  write_file_text(dir / "log", "before\n");
  const RunResult appended = run("anim-info in.gltf -o /dev/stdout >> log", dir.path());
  EXPECT_EQ(appended.exit_code, 0) << appended.err;
  const std::string log = read_file_text(dir / "log");
  EXPECT_EQ(log.substr(0, 8), "before\n{");
}

TEST(OutputTarget, SymlinkKeepsBeingALinkAndItsTargetIsReplacedWithItsMode) {
  TempDir dir, elsewhere;
  write_file_text(dir / "in.gltf", fixture_text());
  write_file_text(elsewhere / "target.glb", "old");
  ::chmod((elsewhere / "target.glb").c_str(), 0640);
  fs::create_symlink(elsewhere / "target.glb", dir / "out.glb");
  const RunResult r = run("anim-retime --scale 2 in.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "out.glb"));
  EXPECT_EQ(fs::read_symlink(dir / "out.glb"), elsewhere / "target.glb");
  EXPECT_EQ(read_file_text(elsewhere / "target.glb").substr(0, 4), "glTF");
  EXPECT_EQ(mode_of(elsewhere / "target.glb") & 07777, 0640u);
  EXPECT_EQ(names_in(elsewhere.path()), (std::vector<std::string>{"target.glb"})) << "no temp file";

  // A dangling link: its target is created, the link stays.
  fs::create_symlink("new.glb", dir / "dangling.glb");
  const RunResult dangling = run("anim-retime in.gltf -q -o dangling.glb", dir.path());
  EXPECT_EQ(dangling.exit_code, 0) << dangling.err;
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.glb"));
  EXPECT_EQ(read_file_text(dir / "new.glb").substr(0, 4), "glTF");

  // A .gltf through a link: its side files go beside the target.
  fs::create_symlink(elsewhere / "scene.gltf", dir / "scene.gltf");
  const RunResult gltf = run("anim-retime in.gltf -q -o scene.gltf", dir.path());
  EXPECT_EQ(gltf.exit_code, 0) << gltf.err;
  EXPECT_TRUE(fs::is_symlink(dir / "scene.gltf"));
  EXPECT_TRUE(fs::exists(elsewhere / "scene.bin"));
  EXPECT_EQ(run("anim-info " + (elsewhere / "scene.gltf").string(), dir.path()).exit_code, 0);
}

TEST(OutputTarget, ReplacedFileKeepsItsModeAndNewFilesFollowTheUmask) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  for (const std::string name : {"out.glb", "out.gltf", "report.json"}) {
    write_file_text(dir / name, "old");
    ::chmod((dir / name).c_str(), 0600);
  }
  write_file_text(dir / "out.bin", "old");
  ::chmod((dir / "out.bin").c_str(), 0604);
  ASSERT_EQ(run("anim-retime in.gltf -q -o out.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-retime in.gltf -q -o out.gltf", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-info in.gltf -o report.json", dir.path()).exit_code, 0);
  EXPECT_EQ(mode_of(dir / "out.glb") & 07777, 0600u);
  EXPECT_EQ(mode_of(dir / "out.gltf") & 07777, 0600u);
  EXPECT_EQ(mode_of(dir / "out.bin") & 07777, 0604u);
  EXPECT_EQ(mode_of(dir / "report.json") & 07777, 0600u);
  EXPECT_EQ(read_file_text(dir / "out.glb").substr(0, 4), "glTF");

  ASSERT_EQ(run("umask 027 && anim-retime in.gltf -q -o new.glb", dir.path()).exit_code, 0);
  EXPECT_EQ(mode_of(dir / "new.glb") & 07777, 0640u);
  ASSERT_EQ(run("umask 022 && anim-retime in.gltf -q -o new.gltf", dir.path()).exit_code, 0);
  EXPECT_EQ(mode_of(dir / "new.gltf") & 07777, 0644u);
  EXPECT_EQ(mode_of(dir / "new.bin") & 07777, 0644u);
}

TEST(OutputTarget, MissingOutputFolderIsAnIoErrorForEveryFormat) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_text());
  for (const std::string args : {"-o missing/out.glb", "-o missing/out.gltf", "--format embedded -o missing/out.gltf",
                                 "-o missing/deeper/out.gltf"}) {
    const RunResult r = run("anim-retime -q in.gltf " + args, dir.path());
    EXPECT_EQ(r.exit_code, 3) << args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-retime", {"cannot write 'missing/", "does not exist"})) << args;
    EXPECT_FALSE(fs::exists(dir / "missing")) << args;
  }
  const RunResult text = run("anim-info in.gltf -o missing/report.json", dir.path());
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_TRUE(is_error_line(text.err, "anim-info", {"does not exist"}));
  EXPECT_FALSE(fs::exists(dir / "missing"));

  // An existing folder is where the output goes, under the input's name (as with cp).
  fs::create_directory(dir / "folder");
  const RunResult folder = run("anim-retime -q in.gltf -o folder", dir.path());
  EXPECT_EQ(folder.exit_code, 0) << folder.err;
  EXPECT_TRUE(fs::is_directory(dir / "folder"));
  EXPECT_TRUE(fs::exists(dir / "folder/in.gltf"));
}

// An input with an image in a subfolder, for the side-file cases.
void write_input_with_texture(const fs::path& dir) {
  auto j = fixture_json();
  j["images"] = {{{"uri", "textures/skin.png"}}};
  fs::create_directories(dir / "textures");
  write_file_text(dir / "in.gltf", j.dump());
  write_file_text(dir / "textures/skin.png", "\x89PNG\r\n\x1a\n-pixels-");
}

TEST(OutputTarget, SideFilesNeverFollowASymlinkOutOfTheOutputFolder) {
  TempDir in, out, outside;
  write_input_with_texture(in.path());
  // Subfolders of side files are created inside the output folder.
  const RunResult made = run("anim-retime -q " + (in / "in.gltf").string() + " -o out.gltf", out.path());
  EXPECT_EQ(made.exit_code, 0) << made.err;
  EXPECT_EQ(read_file_text(out / "textures/skin.png"), read_file_text(in / "textures/skin.png"));

  TempDir out2;
  fs::create_directory_symlink(outside.path(), out2 / "textures");
  const RunResult r = run("anim-retime -q " + (in / "in.gltf").string() + " -o out.gltf", out2.path());
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(is_error_line(r.err, "anim-retime", {"textures/skin.png", "leads out of the output's folder"}));
  EXPECT_TRUE(fs::is_empty(outside.path()));
  EXPECT_FALSE(fs::exists(out2 / "out.gltf"));
  EXPECT_FALSE(fs::exists(out2 / "out.bin"));

  TempDir out3;
  fs::create_directory(out3 / "textures");
  fs::create_symlink(outside / "stolen.png", out3 / "textures/skin.png");
  const RunResult file_link = run("anim-retime -q " + (in / "in.gltf").string() + " -o out.gltf", out3.path());
  EXPECT_EQ(file_link.exit_code, 3) << file_link.err;
  EXPECT_TRUE(is_error_line(file_link.err, "anim-retime", {"leads out of the output's folder"}));
  EXPECT_TRUE(fs::is_empty(outside.path()));
  EXPECT_FALSE(fs::exists(out3 / "out.gltf"));
}

}  // namespace
}  // namespace anim::test
