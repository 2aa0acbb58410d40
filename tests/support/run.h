// Test helpers that run the built tools as a user would: a shell command with stdin, stdout and
// stderr in files, and small file utilities.
#pragma once

#include <concepts>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace anim::test {

namespace fs = std::filesystem;

inline std::string read_file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file_text(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// A fresh folder for one test, removed when the test ends.
class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "anim-test-XXXXXX").string();
    path_ = ::mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `command` with /bin/sh in `dir`, the tools' folder first on PATH, stdin from `input`.
inline RunResult run(const std::string& command, const fs::path& dir, const std::string& input = {}) {
  const fs::path in = dir / ".stdin", out = dir / ".stdout", err = dir / ".stderr";
  write_file_text(in, input);
  const std::string full = "cd '" + dir.string() + "' && PATH='" ANIM_BIN_DIR "':\"$PATH\" " + "sh -c '" + command +
                           "' < '" + in.string() + "' > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(full.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file_text(out);
  r.err = read_file_text(err);
  fs::remove(in);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// Number of lines in a text.
inline int line_count(const std::string& text) {
  int n = 0;
  for (const char c : text) n += c == '\n';
  return n;
}

// One line on stderr, starting "TOOL: error: " and containing every one of `parts`.
inline ::testing::AssertionResult is_error_line(const std::string& err, const std::string& tool,
                                                const std::vector<std::string>& parts) {
  if (line_count(err) != 1) return ::testing::AssertionFailure() << "expected one line on stderr, got:\n" << err;
  if (err.rfind(tool + ": error: ", 0) != 0) return ::testing::AssertionFailure() << "bad prefix: " << err;
  for (const auto& p : parts)
    if (err.find(p) == std::string::npos) return ::testing::AssertionFailure() << "'" << p << "' missing in: " << err;
  return ::testing::AssertionSuccess();
}

// The Khronos glTF-Validator (tests/validator, pinned) over `files` (relative to `dir` or absolute):
// success when it reports zero errors in every one, else its report. The one way tests run it.
inline ::testing::AssertionResult validates(const fs::path& dir, const std::vector<fs::path>& files) {
  if (!fs::exists(ANIM_SOURCE_DIR "/tests/validator/node_modules/gltf-validator"))
    return ::testing::AssertionFailure() << "the validator is not installed: run make deps (npm ci in tests/validator)";
  std::string command = "node " ANIM_SOURCE_DIR "/tests/validator/validate.js";
  for (const auto& f : files) command += " \"" + f.string() + "\"";
  const RunResult r = run(command, dir);
  if (r.exit_code != 0) return ::testing::AssertionFailure() << command << ":\n" << r.out << r.err;
  return ::testing::AssertionSuccess();
}

// The same for names held as strings.
template <typename Name>
requires(std::same_as<Name, std::string>)::testing::AssertionResult
    validates(const fs::path& dir, const std::vector<Name>& files) {
  return validates(dir, std::vector<fs::path>(files.begin(), files.end()));
}

// A command a tool must refuse: its exit code and the parts its one error line holds.
struct Refusal {
  std::string command;
  int exit_code;
  std::vector<std::string> parts;
};

// Each command run in `dir` with " -o out.glb" appended: the exit code, one error line of `tool`
// holding every part, no output file and nothing on stdout.
inline void expect_refusals(const std::vector<Refusal>& cases, const std::string& tool, const fs::path& dir) {
  for (const Refusal& c : cases) {
    const RunResult r = run(c.command + " -o out.glb", dir);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.command << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, tool, c.parts)) << c.command;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.command;
    EXPECT_TRUE(r.out.empty()) << c.command;
  }
}

// Each command (ending in its output file) runs in `dir` with exit 0 and nothing on stderr when
// `quiet`; the outputs pass the validator; a second run writes the same bytes.
inline void expect_valid_and_deterministic(const std::vector<std::string>& commands, const fs::path& dir,
                                           bool quiet = true) {
  std::vector<std::string> files;
  for (const std::string& command : commands) {
    const RunResult r = run(command, dir);
    ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.err;
    if (quiet) {
      EXPECT_TRUE(r.err.empty()) << command << "\n" << r.err;
    }
    files.push_back(command.substr(command.rfind(' ') + 1));
  }
  EXPECT_TRUE(validates(dir, files));
  for (const std::string& command : commands) {
    const std::string file = command.substr(command.rfind(' ') + 1);
    const std::string first = read_file_text(dir / file);
    ASSERT_EQ(run(command, dir).exit_code, 0) << command;
    EXPECT_EQ(read_file_text(dir / file), first) << command;
  }
}

}  // namespace anim::test
