// libanim speaks in option fields, never in command-line flags: no string literal of libanim/**/*.cpp
// or *.h holds `--flag` text (CONTRIBUTING.md, "Errors, warnings and messages").
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace anim::test {
namespace {

namespace fs = std::filesystem;

struct Literal {
  int line = 0;
  std::string text;  // the literal's characters between its quotes, escapes as written
};

// The string literals of C++ source text, comments and character literals skipped; raw strings
// (R"delim(...)delim") included.
std::vector<Literal> string_literals(const std::string& src) {
  std::vector<Literal> out;
  int line = 1;
  std::size_t i = 0;
  const auto advance = [&](std::size_t to) {
    line += static_cast<int>(std::count(src.begin() + static_cast<std::ptrdiff_t>(i),
                                        src.begin() + static_cast<std::ptrdiff_t>(std::min(to, src.size())), '\n'));
    i = std::min(to, src.size());
  };
  while (i < src.size()) {
    const char c = src[i];
    if (c == '/' && i + 1 < src.size() && src[i + 1] == '/') {
      advance(src.find('\n', i) == std::string::npos ? src.size() : src.find('\n', i));
    } else if (c == '/' && i + 1 < src.size() && src[i + 1] == '*') {
      const std::size_t end = src.find("*/", i + 2);
      advance(end == std::string::npos ? src.size() : end + 2);
    } else if (c == 'R' && i + 1 < src.size() && src[i + 1] == '"' &&
               (i == 0 || !(std::isalnum(static_cast<unsigned char>(src[i - 1])) || src[i - 1] == '_'))) {
      const std::size_t open = src.find('(', i + 2);
      if (open == std::string::npos) break;
      const std::string close = ")" + src.substr(i + 2, open - i - 2) + "\"";
      const std::size_t end = src.find(close, open + 1);
      const std::size_t stop = end == std::string::npos ? src.size() : end;
      out.push_back({line, src.substr(open + 1, stop - open - 1)});
      advance(stop + close.size());
    } else if (c == '"' || c == '\'') {
      std::size_t j = i + 1;
      while (j < src.size() && src[j] != c && src[j] != '\n') j += src[j] == '\\' ? 2 : 1;
      if (c == '"') out.push_back({line, src.substr(i + 1, std::min(j, src.size()) - i - 1)});
      advance(j + 1);
    } else {
      advance(i + 1);
    }
  }
  return out;
}

// Whether the text holds a long flag: "--" then a letter, not inside a word or a longer dash run.
bool holds_flag(const std::string& text) {
  for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at + 1)) {
    const bool starts = at == 0 || !(std::isalnum(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '-');
    if (starts && at + 2 < text.size() && std::islower(static_cast<unsigned char>(text[at + 2]))) return true;
  }
  return false;
}

// "path:line: "text"" for every literal holding a flag.
std::vector<std::string> flag_literals(const std::string& path, const std::string& src) {
  std::vector<std::string> found;
  for (const Literal& l : string_literals(src))
    if (holds_flag(l.text)) found.push_back(path + ":" + std::to_string(l.line) + ": \"" + l.text + "\"");
  return found;
}

TEST(NoFlagsInLibanim, TheScannerFindsFlagTextInLiteralsOnly) {
  const std::string planted =
      "// --comment is fine\n"
      "/* and --this\n too */\n"
      "int f() { --depth; return '-'; }\n"
      "auto a = usage_error(\"`effector` must name a node\");\n"
      "auto b = usage_error(\"--effector must name a node\");\n"
      "auto c = std::string(\"say \\\"quoted\\\" then --pair A=B\");\n"
      "auto d = R\"x(raw --plane text)x\";\n"
      "auto e = \"a dash -- between words, x--y, ---, --\";\n"
      "auto g = \"-v\";\n";
  EXPECT_EQ(flag_literals("planted.cpp", planted),
            (std::vector<std::string>{"planted.cpp:6: \"--effector must name a node\"",
                                      "planted.cpp:7: \"say \\\"quoted\\\" then --pair A=B\"",
                                      "planted.cpp:8: \"raw --plane text\""}));
}

TEST(NoFlagsInLibanim, NoLiteralOfLibanimNamesAFlag) {
  const fs::path root = fs::path(ANIM_SOURCE_DIR);
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root / "libanim"))
    if (entry.is_regular_file() && (entry.path().extension() == ".cpp" || entry.path().extension() == ".h"))
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 50u) << "libanim's sources not found under " << root;
  std::vector<std::string> found;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string rel = fs::relative(file, root).generic_string();
    for (const Literal& l : string_literals(text.str())) {
      if (!holds_flag(l.text)) continue;
      found.push_back(rel + ":" + std::to_string(l.line) + ": \"" + l.text + "\"");
    }
  }
  std::string list;
  for (const std::string& f : found) list += "\n  " + f;
  EXPECT_TRUE(found.empty()) << "libanim names command-line flags; name the option field in backquotes instead "
                                "(`effector`) and map it in the tool's ToolInfo::field_flags:"
                             << list;
}

}  // namespace
}  // namespace anim::test
