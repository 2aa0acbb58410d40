// Tests for make_uri_reader (tools/common/uri_reader.cpp) on real files: every branch of the URI
// policy, with the message fragment a user sees.
#include "tools/common/uri_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "libanim/core/limits.h"
#include "support/run.h"

namespace anim::tools {
namespace {

using test::TempDir;
using test::write_file_text;
namespace fs = std::filesystem;

void expect_refused(const UriReader& read, const std::string& path, ErrorCode code, const std::string& fragment) {
  const auto bytes = read(path);
  ASSERT_FALSE(bytes.has_value()) << path;
  EXPECT_EQ(bytes.error().code, code) << path << ": " << bytes.error().message;
  EXPECT_NE(bytes.error().message.find(fragment), std::string::npos) << path << ": " << bytes.error().message;
}

TEST(UriReader, ReadsRegularFilesInsideTheAssetFolder) {
  TempDir dir;
  fs::create_directories(dir / "asset/textures");
  write_file_text(dir / "asset/textures/a.png", "png");
  const UriReader read = make_uri_reader({(dir / "asset").string(), {}});
  const auto bytes = read("textures/a.png");
  ASSERT_TRUE(bytes.has_value()) << bytes.error().message;
  EXPECT_EQ(std::string(bytes->begin(), bytes->end()), "png");
  // Climbing out and back in stays inside.
  EXPECT_TRUE(read("textures/../textures/a.png").has_value());
  EXPECT_TRUE(read("../asset/textures/a.png").has_value());
}

TEST(UriReader, RefusesPathsLeavingTheFolderLexically) {
  TempDir dir;
  fs::create_directories(dir / "asset");
  write_file_text(dir / "secret.bin", "secret");
  const UriReader read = make_uri_reader({(dir / "asset").string(), {}});
  expect_refused(read, "../secret.bin", ErrorCode::kBadInput, "leaves the asset's folder; --allow-outside-uris DIR");
  expect_refused(read, (dir / "asset/x.bin").string(), ErrorCode::kBadInput, "absolute path");
  expect_refused(read, "/etc/passwd", ErrorCode::kBadInput, "absolute path '/etc/passwd'");
}

TEST(UriReader, RefusesSymlinksLeadingOutOfTheFolder) {
  TempDir dir;
  fs::create_directories(dir / "asset/sub");
  write_file_text(dir / "secret.bin", "secret");
  fs::create_symlink(dir / "secret.bin", dir / "asset/link.bin");
  fs::create_directory_symlink(dir.path(), dir / "asset/up");
  const UriReader read = make_uri_reader({(dir / "asset").string(), {}});
  expect_refused(read, "link.bin", ErrorCode::kBadInput, "leads through a symlink out of the asset's folder");
  expect_refused(read, "up/secret.bin", ErrorCode::kBadInput, "symlink out");
  // ".." after a symlinked folder is resolved where the symlink leads, as the kernel does.
  fs::create_directory_symlink(dir / "asset/sub", dir / "asset/inner");
  write_file_text(dir / "asset/x.bin", "x");
  EXPECT_TRUE(read("inner/../x.bin").has_value());
}

TEST(UriReader, RefusesSpecialFilesAndFilesPastTheLimit) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  fs::create_directory(dir / "folder");
  // A sparse file one byte past the limit: its size alone refuses it, nothing is read.
  const int fd = ::open((dir / "huge.bin").c_str(), O_CREAT | O_WRONLY, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(kMaxUriFileBytes) + 1), 0);
  ::close(fd);
  const UriReader read = make_uri_reader({dir.path().string(), {"/dev"}});
  expect_refused(read, "fifo", ErrorCode::kBadInput, "names a FIFO, not a regular file");
  expect_refused(read, "folder", ErrorCode::kBadInput, "names a folder, not a regular file");
  expect_refused(read, "/dev/zero", ErrorCode::kBadInput, "names a character device");
  expect_refused(read, "huge.bin", ErrorCode::kBadInput,
                 "a file of " + std::to_string(kMaxUriFileBytes + 1) + " bytes, more than the " +
                     std::to_string(kMaxUriFileBytes));
}

TEST(UriReader, MissingFilesAreIoErrors) {
  TempDir dir;
  const UriReader read = make_uri_reader({dir.path().string(), {}});
  expect_refused(read, "missing.bin", ErrorCode::kIo, "cannot read 'missing.bin'");
  const UriReader nowhere = make_uri_reader({(dir / "no-such-folder").string(), {}});
  expect_refused(nowhere, "a.bin", ErrorCode::kIo, "cannot be resolved");
}

TEST(UriReader, TrustedRootsWidenThePolicy) {
  TempDir dir;
  fs::create_directories(dir / "asset");
  fs::create_directories(dir / "shared");
  write_file_text(dir / "shared/a.bin", "a");
  write_file_text(dir / "other.bin", "o");
  fs::create_symlink(dir / "shared/a.bin", dir / "asset/link.bin");
  const UriReader read = make_uri_reader({(dir / "asset").string(), {(dir / "shared").string()}});
  EXPECT_TRUE(read("../shared/a.bin").has_value());
  EXPECT_TRUE(read((dir / "shared/a.bin").string()).has_value());
  EXPECT_TRUE(read("link.bin").has_value());  // a symlink into a trusted root
  expect_refused(read, "../other.bin", ErrorCode::kBadInput, "leaves the asset's folder");
  expect_refused(read, (dir / "other.bin").string(), ErrorCode::kBadInput, "absolute path");
}

}  // namespace
}  // namespace anim::tools
