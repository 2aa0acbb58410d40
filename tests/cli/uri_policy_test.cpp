// The URI policy through the built tools: a buffer or image uri reads only regular files inside the
// asset's folder (or an --allow-outside-uris folder); every refusal is one error line naming the pointer.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

// The fixture with its buffer moved out of the data URI into a file named by `uri`; the bytes the
// file must hold are returned in `bin`.
std::string fixture_with_buffer_uri(const std::string& uri, std::string* bin = nullptr) {
  auto j = fixture_json();
  const auto bytes = *decode_data_uri(j["buffers"][0]["uri"].get<std::string>());
  if (bin != nullptr) *bin = std::string(bytes.begin(), bytes.end());
  j["buffers"][0]["uri"] = uri;
  return j.dump();
}

// The fixture (buffer embedded) with one image named by `uri`.
std::string fixture_with_image_uri(const std::string& uri) {
  auto j = fixture_json();
  j["images"] = {{{"uri", uri}}};
  return j.dump();
}

// Every file name in `dir` that does not start with a dot (the test runner's own files do).
std::vector<std::string> visible_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.') names.push_back(fs::relative(e.path(), dir).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

struct Refusal {
  std::string name;
  std::string uri;
  std::string mentions;
};

// The case the issue reports (../../etc/passwd landing in the output GLB) and its variants.
TEST(UriPolicy, BufferUrisOutsideTheAssetFolderAreRefusedWithExit1) {
  const std::vector<Refusal> cases = {
      {"climbing", "../../../../../../etc/passwd", "leaves the asset's folder"},
      {"encoded-absolute", "%2Fetc%2Fpasswd", "absolute path '/etc/passwd'"},
      {"absolute", "/etc/passwd", "absolute path '/etc/passwd'"},
      {"encoded-climb", "%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/etc/passwd", "leaves the asset's folder"},
      {"climb-through-subfolder", "sub/../../x.bin", "leaves the asset's folder"},
      {"file-scheme", "file:///etc/passwd", "'file:'"},
  };
  for (const Refusal& c : cases) {
    TempDir dir;
    fs::create_directory(dir / "sub");
    const std::string text = fixture_with_buffer_uri(c.uri);
    write_file_text(dir / "in.gltf", text);
    for (const std::string tool : {"anim-retime", "anim-info"}) {
      const RunResult r = run(tool + " in.gltf -o out.glb", dir.path());
      EXPECT_EQ(r.exit_code, 1) << c.name << " " << tool << ": " << r.err;
      EXPECT_TRUE(is_error_line(r.err, tool, {"in.gltf: /buffers/0/uri: ", c.mentions})) << c.name;
      if (c.name != "file-scheme") {
        EXPECT_TRUE(is_error_line(r.err, tool, {"--allow-outside-uris"})) << c.name;
      }
      EXPECT_EQ(r.err.find("root:x"), std::string::npos) << "no bytes of /etc/passwd";
      EXPECT_TRUE(r.out.empty());
      EXPECT_EQ(visible_files(dir.path()), (std::vector<std::string>{"in.gltf", "sub"})) << c.name;
      EXPECT_EQ(read_file_text(dir / "in.gltf"), text);
    }
  }
}

TEST(UriPolicy, StdinUrisResolveInsideTheBaseDir) {
  TempDir dir;
  fs::create_directories(dir / "assets/a");
  std::string bin;
  const std::string text = fixture_with_buffer_uri("scene.bin", &bin);
  write_file_text(dir / "assets/a/scene.bin", bin);
  const RunResult ok = run("anim-info --base-dir assets/a", dir.path(), text);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // A file beside the base dir exists, but lies outside it.
  write_file_text(dir / "assets/b.bin", bin);
  const RunResult refused = run("anim-info --base-dir assets/a", dir.path(), fixture_with_buffer_uri("../b.bin"));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_TRUE(is_error_line(refused.err, "anim-info", {"<stdin>: /buffers/0/uri: ", "leaves the asset's folder"}));
  // Without --base-dir, stdin's uris resolve in the working folder.
  write_file_text(dir / "scene.bin", bin);
  const RunResult working = run("anim-info", dir.path(), text);
  EXPECT_EQ(working.exit_code, 0) << working.err;
}

TEST(UriPolicy, ImageUriNamingProcEnvironIsRefusedAndNoEnvironFileIsWritten) {
  TempDir dir;
  const std::string text = fixture_with_image_uri("%2Fproc%2Fself%2Fenviron");
  write_file_text(dir / "in.gltf", text);
  for (const std::string format : {"gltf", "glb", "embedded"}) {
    const RunResult r = run("anim-retime --format " + format + " in.gltf -o out.gltf", dir.path());
    EXPECT_EQ(r.exit_code, 1) << format << ": " << r.err;
    EXPECT_TRUE(
        is_error_line(r.err, "anim-retime",
                      {"in.gltf: /images/0/uri: ", "absolute path '/proc/self/environ'", "--allow-outside-uris"}));
    EXPECT_EQ(visible_files(dir.path()), (std::vector<std::string>{"in.gltf"})) << format;
  }
  EXPECT_EQ(read_file_text(dir / "in.gltf"), text);
}

TEST(UriPolicy, SymlinkLeadingOutOfTheFolderIsRefusedAndOneInsideIsRead) {
  TempDir outside, dir;
  std::string bin;
  const std::string text = fixture_with_buffer_uri("scene.bin", &bin);
  write_file_text(outside / "secret.bin", bin);  // valid bytes: only the policy can refuse them
  write_file_text(dir / "in.gltf", text);
  fs::create_symlink(outside / "secret.bin", dir / "scene.bin");
  const RunResult out = run("anim-retime in.gltf -o out.glb", dir.path());
  EXPECT_EQ(out.exit_code, 1) << out.err;
  EXPECT_TRUE(
      is_error_line(out.err, "anim-retime",
                    {"in.gltf: /buffers/0/uri: ", "symlink out of the asset's folder", "--allow-outside-uris"}));
  EXPECT_FALSE(fs::exists(dir / "out.glb"));

  // A symlinked folder that leads out is caught the same way, as is ".." behind a symlink.
  fs::remove(dir / "scene.bin");
  fs::create_directory_symlink(outside.path(), dir / "linked");
  write_file_text(dir / "in2.gltf", fixture_with_buffer_uri("linked/secret.bin"));
  const RunResult through_folder = run("anim-retime in2.gltf -o out.glb", dir.path());
  EXPECT_EQ(through_folder.exit_code, 1) << through_folder.err;
  EXPECT_TRUE(is_error_line(through_folder.err, "anim-retime", {"symlink out of the asset's folder"}));

  // Inside the folder, a symlink is just another name for the file.
  fs::create_directory(dir / "data");
  write_file_text(dir / "data/real.bin", bin);
  fs::create_symlink("data/real.bin", dir / "scene.bin");
  const RunResult in = run("anim-retime in.gltf -o out.glb", dir.path());
  EXPECT_EQ(in.exit_code, 0) << in.err;
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
}

TEST(UriPolicy, FifoAndDeviceUrisAreRefusedWithoutHanging) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "scene.bin").c_str(), 0600), 0);
  write_file_text(dir / "in.gltf", fixture_with_buffer_uri("scene.bin"));
  // No writer ever opens the FIFO: a reader that waited for one would never return.
  const RunResult fifo = run("anim-retime in.gltf -o out.glb", dir.path());
  EXPECT_EQ(fifo.exit_code, 1) << fifo.err;
  EXPECT_TRUE(is_error_line(fifo.err, "anim-retime", {"/buffers/0/uri: ", "a FIFO, not a regular file"}));

  // /dev/zero would be read until memory runs out: refused even inside a trusted root.
  write_file_text(dir / "zero.gltf", fixture_with_buffer_uri("/dev/zero"));
  const RunResult zero = run("anim-retime --allow-outside-uris /dev zero.gltf -o out.glb", dir.path());
  EXPECT_EQ(zero.exit_code, 1) << zero.err;
  EXPECT_TRUE(is_error_line(zero.err, "anim-retime", {"/buffers/0/uri: ", "a character device, not a regular file"}));
  // Without the option it is outside the folder in the first place.
  const RunResult zero_default = run("anim-retime zero.gltf -o out.glb", dir.path());
  EXPECT_EQ(zero_default.exit_code, 1);
  EXPECT_TRUE(is_error_line(zero_default.err, "anim-retime", {"absolute path '/dev/zero'"}));

  // A symlink to a device inside the folder leads out of it.
  fs::remove(dir / "scene.bin");
  fs::create_symlink("/dev/zero", dir / "scene.bin");
  const RunResult link = run("anim-retime in.gltf -o out.glb", dir.path());
  EXPECT_EQ(link.exit_code, 1);
  EXPECT_TRUE(is_error_line(link.err, "anim-retime", {"symlink out of the asset's folder"}));

  fs::remove(dir / "scene.bin");
  fs::create_directory(dir / "scene.bin");
  const RunResult folder = run("anim-retime in.gltf -o out.glb", dir.path());
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_TRUE(is_error_line(folder.err, "anim-retime", {"a folder, not a regular file"}));
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(UriPolicy, AllowOutsideUrisAcceptsUrisInsideTheNamedFolderOnly) {
  TempDir dir;
  fs::create_directories(dir / "models");
  fs::create_directories(dir / "shared");
  fs::create_directories(dir / "private");
  std::string bin;
  write_file_text(dir / "models/in.gltf", fixture_with_buffer_uri("../shared/scene.bin", &bin));
  write_file_text(dir / "shared/scene.bin", bin);
  write_file_text(dir / "private/scene.bin", bin);

  const RunResult refused = run("anim-retime models/in.gltf -o out.glb", dir.path());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_TRUE(is_error_line(refused.err, "anim-retime", {"leaves the asset's folder", "--allow-outside-uris DIR"}));

  const RunResult ok = run("anim-retime --allow-outside-uris shared models/in.gltf -o out.glb", dir.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "out.glb"));

  // Repeatable; a folder that is not one of them is still refused.
  write_file_text(dir / "models/private.gltf", fixture_with_buffer_uri("../private/scene.bin"));
  const RunResult other =
      run("anim-retime --allow-outside-uris shared --allow-outside-uris "
          "models models/private.gltf -o out2.glb",
          dir.path());
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_TRUE(is_error_line(other.err, "anim-retime", {"leaves the asset's folder"}));
  const RunResult both =
      run("anim-retime --allow-outside-uris shared --allow-outside-uris private "
          "models/private.gltf -o out2.glb",
          dir.path());
  EXPECT_EQ(both.exit_code, 0) << both.err;

  // An absolute uri inside a trusted folder is read too.
  write_file_text(dir / "models/abs.gltf", fixture_with_buffer_uri((dir / "shared/scene.bin").string()));
  const RunResult absolute =
      run("anim-info --allow-outside-uris " + (dir / "shared").string() + " models/abs.gltf", dir.path());
  EXPECT_EQ(absolute.exit_code, 0) << absolute.err;

  const RunResult missing = run("anim-retime --allow-outside-uris nowhere models/in.gltf -o out3.glb", dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(is_error_line(missing.err, "anim-retime", {"--allow-outside-uris 'nowhere' is not a folder"}));
  EXPECT_FALSE(fs::exists(dir / "out3.glb"));
}

TEST(UriPolicy, OtherFilesReadByOptionsKeepTheirUrisBesideThem) {
  TempDir dir;
  fs::create_directories(dir / "b");
  write_file_text(dir / "a.gltf", fixture_text());
  write_file_text(dir / "b/other.gltf", fixture_with_buffer_uri("../../etc/passwd"));
  const RunResult r = run("track-concat a.gltf --then-file b/other.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(is_error_line(r.err, "track-concat", {"'b/other.gltf': /buffers/0/uri: ", "leaves the asset's folder"}));
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(UriPolicy, MissingFileIsStillAnIoError) {
  TempDir dir;
  write_file_text(dir / "in.gltf", fixture_with_buffer_uri("sub/missing.bin"));
  const RunResult r = run("anim-retime in.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_TRUE(is_error_line(r.err, "anim-retime", {"/buffers/0/uri: ", "cannot read 'sub/missing.bin'"}));
}

TEST(UriPolicy, HelpOfEveryToolDocumentsTheOption) {
  TempDir dir;
  for (const std::string tool : {"anim-info", "anim-retime", "anim-offset", "anim-mix", "track-concat", "track-mirror",
                                 "track-copy", "fk-rotate", "ik-solve", "bake-skin"}) {
    const RunResult r = run(tool + " --help", dir.path());
    EXPECT_NE(r.out.find("--allow-outside-uris"), std::string::npos) << tool;
  }
}

}  // namespace
}  // namespace anim::test
