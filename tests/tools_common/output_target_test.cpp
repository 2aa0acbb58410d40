// Tests for resolve_output_target and the writers (tools/common/output_target.cpp): how each kind
// of -o target is classified, and that failures leave nothing behind.
#include "tools/common/output_target.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "support/run.h"

namespace anim::tools {
namespace {

using test::read_file_text;
using test::TempDir;
using test::write_file_text;
namespace fs = std::filesystem;

OutputTarget resolved(const std::string& path) {
  auto target = resolve_output_target(path);
  EXPECT_TRUE(target.has_value()) << path << ": " << (target ? "" : target.error().message);
  return target ? *target : OutputTarget{};
}

void expect_io_error(const std::string& path, const std::string& fragment) {
  auto target = resolve_output_target(path);
  ASSERT_FALSE(target.has_value()) << path;
  EXPECT_EQ(target.error().code, ErrorCode::kIo);
  EXPECT_NE(target.error().message.find(fragment), std::string::npos) << target.error().message;
}

TEST(OutputTarget, ClassifiesNewRegularAndLinkedFiles) {
  TempDir dir;
  const OutputTarget fresh = resolved((dir / "new.glb").string());
  EXPECT_EQ(fresh.kind, TargetKind::kNew);
  EXPECT_EQ(fresh.path, (dir / "new.glb").string());

  write_file_text(dir / "old.glb", "x");
  ::chmod((dir / "old.glb").c_str(), 0640);
  const OutputTarget old = resolved((dir / "old.glb").string());
  EXPECT_EQ(old.kind, TargetKind::kRegular);
  EXPECT_EQ(old.mode, 0640u);

  fs::create_symlink("old.glb", dir / "link.glb");
  fs::create_symlink("link.glb", dir / "link2.glb");
  const OutputTarget linked = resolved((dir / "link2.glb").string());
  EXPECT_EQ(linked.kind, TargetKind::kRegular);
  EXPECT_EQ(fs::path(linked.path).filename(), "old.glb");  // the end of the chain

  fs::create_symlink("sub/../made.glb", dir / "dangling.glb");
  fs::create_directory(dir / "sub");
  const OutputTarget dangling = resolved((dir / "dangling.glb").string());
  EXPECT_EQ(dangling.kind, TargetKind::kNew);
  EXPECT_EQ(fs::path(dangling.path).lexically_normal(), (dir / "made.glb").lexically_normal());
}

TEST(OutputTarget, DevicesFifosAndDescriptorPathsAreStreams) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  for (const std::string& path : std::vector<std::string>{"/dev/null", "/dev/full", "/dev/stdout", "/dev/stderr",
                                                          "/dev/fd/1", "/proc/self/fd/2", (dir / "fifo").string()}) {
    EXPECT_EQ(resolved(path).kind, TargetKind::kStream) << path;
    EXPECT_EQ(resolved(path).path, path) << "streams are opened by the name given";
  }
}

TEST(OutputTarget, FoldersLoopsAndMissingFoldersAreIoErrors) {
  TempDir dir;
  fs::create_directory(dir / "folder");
  expect_io_error((dir / "folder").string(), "it is a folder");
  expect_io_error((dir / "missing/out.glb").string(), "does not exist (outputs never create it)");
  write_file_text(dir / "file", "x");
  expect_io_error((dir / "file/out.glb").string(), "Not a directory");
  fs::create_symlink("loop-b", dir / "loop-a");
  fs::create_symlink("loop-a", dir / "loop-b");
  expect_io_error((dir / "loop-a").string(), "symbolic links");
  fs::create_symlink("missing/x.glb", dir / "dangling-nowhere");
  expect_io_error((dir / "dangling-nowhere").string(), "does not exist");
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST(OutputTarget, WriteOutputFileReplacesAtomicallyAndStreamsDevices) {
  TempDir dir;
  write_file_text(dir / "out.txt", "old");
  ::chmod((dir / "out.txt").c_str(), 0600);
  const Bytes bytes = {'n', 'e', 'w'};
  ASSERT_TRUE(write_output_file((dir / "out.txt").string(), bytes).has_value());
  EXPECT_EQ(read_file_text(dir / "out.txt"), "new");
  struct stat st {};
  ::stat((dir / "out.txt").c_str(), &st);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  const auto full = write_output_file("/dev/full", bytes);
  ASSERT_FALSE(full.has_value());
  EXPECT_EQ(full.error().code, ErrorCode::kIo);
  EXPECT_NE(full.error().message.find("No space left on device"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1) << "no temp file";
}

TEST(OutputTarget, SideFilesMustBePlainRelativePathsInsideTheFolder) {
  TempDir dir;
  const Bytes main = {'{', '}'}, side = {'s'};
  const std::vector<std::span<const std::uint8_t>> side_pieces = {side};
  for (const std::string bad : {"../x.bin", "/tmp/x.bin", "a/../../x.bin"}) {
    const auto r = write_output_with_side_files((dir / "out.gltf").string(), main, {{bad, side_pieces}});
    ASSERT_FALSE(r.has_value()) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::kInternal) << bad;
  }
  const auto same = write_output_with_side_files((dir / "out.gltf").string(), main, {{"out.gltf", side_pieces}});
  ASSERT_FALSE(same.has_value());
  EXPECT_EQ(same.error().code, ErrorCode::kUsage);
  EXPECT_NE(same.error().message.find("would replace the output"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "a refused write leaves nothing";

  ASSERT_TRUE(
      write_output_with_side_files((dir / "out.gltf").string(), main, {{"tex/a/b.png", side_pieces}}).has_value());
  EXPECT_EQ(read_file_text(dir / "tex/a/b.png"), "s");
  EXPECT_EQ(read_file_text(dir / "out.gltf"), "{}");
}

}  // namespace
}  // namespace anim::tools
