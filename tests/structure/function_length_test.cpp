// No function in libanim/ or tools/common/ is longer than kMaxFunctionLines, except the ones listed
// in tests/structure/long_functions.txt (today's, being split), and those may not grow.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "structure/source_scan.h"

namespace anim::test {
namespace {

constexpr int kMaxFunctionLines = 80;
const fs::path kRoot = ANIM_SOURCE_DIR;

// "FILE FUNCTION LINES" per line ('#' comments): the allowed long functions and their length today.
struct Allowed {
  std::string file, name;
  int lines = 0;
};

std::vector<Allowed> allowlist(const std::string& text) {
  std::vector<Allowed> entries;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    Allowed a;
    words >> a.file >> a.name >> a.lines;
    entries.push_back(a);
  }
  return entries;
}

// The problems of one file's functions against the list: a function over the limit that is not
// listed, or longer than listed.
std::vector<std::string> problems(const std::string& file, const std::string& text,
                                  const std::vector<Allowed>& allowed) {
  std::vector<std::string> out;
  for (const FunctionSpan& f : functions_of(text)) {
    if (f.lines <= kMaxFunctionLines) continue;
    int listed = 0;
    for (const Allowed& a : allowed)
      if (a.file == file && a.name == f.name) listed = std::max(listed, a.lines);
    const std::string where =
        file + ":" + std::to_string(f.first_line) + ": " + f.name + " is " + std::to_string(f.lines) + " lines";
    if (listed == 0)
      out.push_back(where + ", more than " + std::to_string(kMaxFunctionLines) + " (split it; list line: " + file +
                    " " + f.name + " " + std::to_string(f.lines) + ")");
    else if (f.lines > listed)
      out.push_back(where + ", grown from " + std::to_string(listed) + " in long_functions.txt");
  }
  return out;
}

std::string long_function(const std::string& name, int body_lines) {
  std::string text = "int " + name + "(int x) {\n";
  for (int i = 0; i < body_lines; ++i) text += "  x += " + std::to_string(i) + ";\n";
  return text + "  return x;\n}\n";
}

TEST(FunctionLength, TheSourcesHaveNoUnlistedLongFunctionAndNoListedOneGrew) {
  const auto allowed = allowlist(read_source(kRoot / "tests/structure/long_functions.txt"));
  std::vector<std::string> files = sources_under(kRoot, "libanim");
  for (const std::string& f : sources_under(kRoot, "tools/common")) files.push_back(f);
  ASSERT_GT(files.size(), 50u);
  std::size_t functions = 0;
  for (const std::string& file : files) {
    const std::string text = read_source(kRoot / file);
    functions += functions_of(text).size();
    for (const std::string& p : problems(file, text, allowed)) ADD_FAILURE() << p;
  }
  EXPECT_GT(functions, 500u) << "the scanner finds almost no functions";
}

TEST(FunctionLength, ScannerMeasuresFunctionsFromSignatureToClosingBrace) {
  const std::string text = "// a file\n#include <x>\nnamespace a {\nnamespace {\n" + long_function("f", 3) +
                           "}  // namespace\n" + long_function("g", 1) + "}\n";
  const auto found = functions_of(text);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].name, "f");
  EXPECT_EQ(found[0].first_line, 5);
  EXPECT_EQ(found[0].lines, 6);
  EXPECT_EQ(found[1].name, "g");
  EXPECT_EQ(found[1].lines, 4);
}

TEST(FunctionLength, BracesInStringsCommentsLambdasAndInitialisersDoNotConfuseIt) {
  const std::string text = R"cpp(const std::vector<int> kTable = {1, 2, {3}};
                                 struct Point {
                                   int x{0};
                                   Point() : x{1} {}
                                   int get() const {
                                     auto f = [](int v) { return v + '}'; };
                                     return f(x);  // }
                                   }
                                 };
                                 template <typename T = int>
                                 Result<std::vector<T>> Point::make(const std::string& s = "{") noexcept {
                                   const char* raw = R"x({{{)x";
                                   /* { */ return {};
                                 }
                                 Foo::Foo(int a) : a_{a}, b_(a) { call(); }
                                 enum class E { kA, kB };
                                 Point& operator=(const Point& other) { return *this; }
  )cpp";
  const auto found = functions_of(text);
  ASSERT_EQ(found.size(), 5u);
  EXPECT_EQ(found[0].name, "Point::Point");
  EXPECT_EQ(found[0].lines, 1);
  EXPECT_EQ(found[1].name, "Point::get");
  EXPECT_EQ(found[1].lines, 4);
  EXPECT_EQ(found[2].name, "Point::make");
  EXPECT_EQ(found[2].first_line, 10);  // the template line starts it
  EXPECT_EQ(found[2].lines, 5);
  EXPECT_EQ(found[3].name, "Foo::Foo");
  EXPECT_EQ(found[3].lines, 1);
  EXPECT_EQ(found[4].name, "operator=");
}

TEST(FunctionLength, AnUnlistedLongFunctionAndAListedOneThatGrewFail) {
  const std::string text = long_function("short_enough", 77) + long_function("too_long", 78) +
                           long_function("listed", 90) + long_function("grown", 90);
  const std::vector<Allowed> allowed = {{"x.cpp", "listed", 93}, {"x.cpp", "grown", 92}, {"y.cpp", "too_long", 200}};
  const auto found = problems("x.cpp", text, allowed);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NE(found[0].find("x.cpp:81: too_long is 81 lines, more than 80"), std::string::npos) << found[0];
  EXPECT_NE(found[1].find("grown is 93 lines, grown from 92"), std::string::npos) << found[1];
}

}  // namespace
}  // namespace anim::test
