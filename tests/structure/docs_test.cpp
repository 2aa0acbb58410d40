// CONTRIBUTING.md's worked example is the real tools/anim-offset/main.cpp: the fenced block equals
// the file, the help description's lines standing as one "... (the --help description)" line.
#include <gtest/gtest.h>

#include <sstream>

#include "structure/source_scan.h"

namespace anim::test {
namespace {

const fs::path kRoot = ANIM_SOURCE_DIR;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// The first ```cpp block of a Markdown text that starts with `first_line`.
std::vector<std::string> fenced_block(const std::string& markdown, const std::string& first_line) {
  const std::string open = "```cpp\n" + first_line + "\n";
  const std::size_t start = markdown.find(open);
  if (start == std::string::npos) return {};
  const std::size_t body = start + 7;
  return lines_of(markdown.substr(body, markdown.find("```", body) - body));
}

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a);
}

// Where a copy differs from the file, or "" when they agree: the lines before the copy's placeholder
// open the file, the lines after it close the file, and what the placeholder stands for in the file
// is one or more string literal lines.
std::string divergence(const std::vector<std::string>& copy, const std::vector<std::string>& file) {
  std::size_t placeholder = copy.size();
  for (std::size_t i = 0; i < copy.size(); ++i)
    if (copy[i].find("(the --help description)") != std::string::npos) placeholder = i;
  if (placeholder == copy.size()) return "the copy has no '(the --help description)' line";
  const std::size_t after = copy.size() - placeholder - 1;
  if (placeholder + after >= file.size()) return "the copy is longer than the file";
  for (std::size_t i = 0; i < placeholder; ++i)
    if (copy[i] != file[i]) return "line " + std::to_string(i + 1) + " differs: '" + copy[i] + "' vs '" + file[i] + "'";
  for (std::size_t k = 1; k <= after; ++k)
    if (copy[copy.size() - k] != file[file.size() - k])
      return "line " + std::to_string(file.size() - k + 1) + " of the file differs: '" + copy[copy.size() - k] +
             "' vs '" + file[file.size() - k] + "'";
  for (std::size_t i = placeholder; i < file.size() - after; ++i)
    if (trimmed(file[i]).rfind('"', 0) != 0)
      return "line " + std::to_string(i + 1) + " of the file is not in the copy: '" + file[i] + "'";
  return "";
}

TEST(Docs, ContributingsWorkedExampleIsTheRealAnimOffset) {
  const std::vector<std::string> file = lines_of(read_source(kRoot / "tools/anim-offset/main.cpp"));
  ASSERT_FALSE(file.empty());
  const std::vector<std::string> copy = fenced_block(read_source(kRoot / "CONTRIBUTING.md"), file[0]);
  ASSERT_FALSE(copy.empty()) << "CONTRIBUTING.md has no ```cpp block starting with '" << file[0] << "'";
  EXPECT_EQ(divergence(copy, file), "");
}

TEST(Docs, ACopyThatDivergesFromTheFileIsCaught) {
  const std::vector<std::string> file = {"// x",
                                         "int main() {",
                                         "  Info info{\"x\",",
                                         "      \"help one\\n\"",
                                         "      \"help two\",",
                                         "      \"example\"};",
                                         "  return run();",
                                         "}"};
  std::vector<std::string> copy = {"// x",
                                   "int main() {",
                                   "  Info info{\"x\",",
                                   "      \"... (the --help description)\",",
                                   "      \"example\"};",
                                   "  return run();",
                                   "}"};
  EXPECT_EQ(divergence(copy, file), "");
  auto changed = copy;
  changed[5] = "  return run(1);";
  EXPECT_NE(divergence(changed, file), "");
  auto missing_code = file;
  missing_code.insert(missing_code.begin() + 4, "  int extra = 0;");
  EXPECT_NE(divergence(copy, missing_code), "");
  auto added_line = copy;
  added_line.insert(added_line.begin() + 1, "#include <x>");
  EXPECT_NE(divergence(added_line, file), "");
  EXPECT_NE(divergence({"// x", "}"}, file), "");
}

}  // namespace
}  // namespace anim::test
