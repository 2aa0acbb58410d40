// Tests for run_tool (tools/common/tool.cpp): strict decimal numbers on every
// numeric option, escaped error and warning lines, and the catch-all that turns an escaping
// exception into exit 5 with one line.
#include "tools/common/tool.h"

#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace anim::tools {
namespace {

const ToolInfo kInfo{"test-tool", "A tool for tests.", "Does nothing.", "test-tool in.glb"};

struct Ran {
  int exit_code = -1;
  std::string err;
};

// Runs run_tool on `args` (after the program name) with stderr captured.
Ran run_with(std::vector<std::string> args, const std::function<void(CLI::App&)>& configure,
             const std::function<Result<void>(Context&)>& run) {
  args.insert(args.begin(), "test-tool");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::testing::internal::CaptureStderr();
  Ran ran;
  ran.exit_code = run_tool(static_cast<int>(args.size()), argv.data(), kInfo, configure, run);
  ran.err = ::testing::internal::GetCapturedStderr();
  return ran;
}

Ran run_throwing(const std::function<void()>& thrower) {
  return run_with(
      {"in.glb"}, [](CLI::App&) {},
      [&](Context&) -> Result<void> {
        thrower();
        return {};
      });
}

int line_count(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

bool all_printable_ascii(const std::string& line) {
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    if (static_cast<unsigned char>(line[i]) < 0x20 || static_cast<unsigned char>(line[i]) >= 0x7F) return false;
  return line.back() == '\n';
}

TEST(RunTool, BadAllocEscapingRunIsExit5WithOneLine) {
  const Ran r = run_throwing([] { throw std::bad_alloc(); });
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_EQ(r.err, "test-tool: error: in.glb: internal error: std::bad_alloc (out of memory)\n");
}

TEST(RunTool, JsonTypeErrorEscapingRunIsExit5WithOneLine) {
  const Ran r = run_throwing([] {
    const nlohmann::json j = 7;
    (void)j.get<std::string>();  // throws type_error 302
  });
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("test-tool: error: in.glb: internal error: [json.exception.type_error.302]", 0), 0u) << r.err;
}

TEST(RunTool, ExceptionTextIsEscapedAndAnyTypeIsCaught) {
  const Ran raw = run_throwing([] { throw std::runtime_error("bad \x82 byte\nsecond line"); });
  EXPECT_EQ(raw.exit_code, 5);
  EXPECT_EQ(raw.err, "test-tool: error: in.glb: internal error: bad \\x82 byte\\x0Asecond line\n");
  const Ran odd = run_throwing([] { throw 42; });
  EXPECT_EQ(odd.exit_code, 5);
  EXPECT_EQ(odd.err, "test-tool: error: in.glb: internal error: an exception of unknown type\n");
}

TEST(RunTool, ErrorAndWarningLinesAreEscaped) {
  const Ran r = run_with(
      {"in.glb"}, [](CLI::App&) {},
      [](Context& ctx) -> Result<void> {
        ctx.warn("node '\x1b[31mred\x1b[0m' is odd", "/nodes/0");
        return make_error(ErrorCode::kBadInput, "name 'caf\xc3\xa9 \xff' holds a raw byte", "/nodes/1/name");
      });
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "test-tool: warning: in.glb: /nodes/0: node '\\x1B[31mred\\x1B[0m' is odd\n"
            "test-tool: error: in.glb: /nodes/1/name: name 'caf\xc3\xa9 \\xFF' holds a raw byte\n");
}

TEST(RunTool, UsageErrorLinesFromCli11AreEscaped) {
  const Ran r = run_with(
      {"--no-such-\x82", "in.glb"}, [](CLI::App&) {}, [](Context&) -> Result<void> { return {}; });
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_TRUE(all_printable_ascii(r.err)) << r.err;
  EXPECT_NE(r.err.find("--no-such-\\x82"), std::string::npos) << r.err;
}

// Options of every numeric type CLI11 knows, as tools declare them.
struct Numbers {
  double real = 1;
  float single = 1;
  int whole = 1;
  unsigned count = 1;
  std::optional<double> maybe;
  std::size_t size = 1;
};

Ran run_numbers(const std::vector<std::string>& args, Numbers& n) {
  return run_with(
      args,
      [&](CLI::App& app) {
        app.add_option("--real", n.real, "a double");
        app.add_option("--single", n.single, "a float")->capture_default_str();
        app.add_option("--whole", n.whole, "an int")->default_str("auto");
        app.add_option("--count", n.count, "an unsigned");
        app.add_option("--maybe", n.maybe, "an optional double");
        app.add_option("--size", n.size, "a size_t");
      },
      [](Context&) -> Result<void> { return {}; });
}

TEST(RunTool, NumericOptionsTakeDecimalNumbers) {
  Numbers n;
  const Ran r = run_numbers({"--real", "-1.5e3", "--single", ".25", "--whole", "+7", "--count", "010", "--maybe", "2.",
                             "--size", "0", "in.glb"},
                            n);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(n.real, -1500.0);
  EXPECT_EQ(n.single, 0.25f);
  EXPECT_EQ(n.whole, 7);
  EXPECT_EQ(n.count, 10u) << "leading zeros are decimal, not octal";
  EXPECT_EQ(n.maybe, 2.0);
  EXPECT_EQ(n.size, 0u);
  Numbers m;
  EXPECT_EQ(run_numbers({"--whole=-010", "--real=1E+2", "in.glb"}, m).exit_code, 0);
  EXPECT_EQ(m.whole, -10);
  EXPECT_EQ(m.real, 100.0);
}

TEST(RunTool, EveryNumericOptionRefusesWhatIsNotADecimalNumber) {
  struct Case {
    std::string option, value, mentions;
  };
  const std::vector<Case> cases = {
      {"--real", "", "the value is empty"},
      {"--real", "0x10", "'0x10' is not a decimal number"},
      {"--real", "inf", "not a decimal number"},
      {"--real", "nan", "not a decimal number"},
      {"--real", " 2", "not a decimal number"},
      {"--real", "2 ", "not a decimal number"},
      {"--real", "1e", "not a decimal number"},
      {"--real", ".", "not a decimal number"},
      {"--real", "1,5", "not a decimal number"},
      {"--real", "1e999", "out of the range"},
      {"--single", "0x1p3", "not a decimal number"},
      {"--maybe", "", "the value is empty"},
      {"--maybe", "-inf", "not a decimal number"},
      {"--whole", "0x10", "not a whole decimal number"},
      {"--whole", "", "the value is empty"},
      {"--whole", "1.5", "not a whole decimal number"},
      {"--whole", "1e3", "not a whole decimal number"},
      {"--count", "-1", "not a whole number >= 0"},
      {"--count", " 1", "not a whole decimal number"},
      {"--size", "0x2", "not a whole decimal number"},
  };
  for (const Case& c : cases) {
    Numbers n;
    // As a shell passes `--real ''`: the value its own argument (CLI11 reads "--real=" as no value).
    const Ran r = run_numbers({c.option, c.value, "in.glb"}, n);
    EXPECT_EQ(r.exit_code, 2) << c.option << " '" << c.value << "'";
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("test-tool: error: " + c.option + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << c.option << " '" << c.value << "': " << r.err;
  }
}

TEST(RunTool, FlagsAndTextOptionsAreLeftAlone) {
  std::string text;
  bool flag = false;
  const Ran r = run_with(
      {"-vv", "--flag", "--text", "0x10", "in.glb"},
      [&](CLI::App& app) {
        app.add_flag("--flag", flag, "a flag");
        app.add_option("--text", text, "a string");
      },
      [](Context&) -> Result<void> { return {}; });
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(flag);
  EXPECT_EQ(text, "0x10");
}

enum class Shape { kRound, kSquare, kFlat };

TEST(AddChoice, TakesTheNamedValuesAndKeepsTheDefault) {
  Shape shape = Shape::kRound;
  std::optional<Shape> maybe;
  const auto configure = [&](CLI::App& app) {
    add_choice(app, "--shape", shape, {{"round", Shape::kRound}, {"square", Shape::kSquare}, {"flat", Shape::kFlat}},
               "a shape");
    add_choice(app, "--maybe", maybe, {{"round", Shape::kRound}, {"flat", Shape::kFlat}}, "an optional shape");
  };
  const auto ok = [](Context&) -> Result<void> { return {}; };
  EXPECT_EQ(run_with({"in.glb"}, configure, ok).exit_code, 0);
  EXPECT_EQ(shape, Shape::kRound);
  EXPECT_FALSE(maybe.has_value()) << "not given: unset";
  EXPECT_EQ(run_with({"--shape", "flat", "--maybe", "round", "in.glb"}, configure, ok).exit_code, 0);
  EXPECT_EQ(shape, Shape::kFlat);
  EXPECT_EQ(maybe, Shape::kRound);
}

TEST(AddChoice, RefusesOtherValuesNamingTheChoices) {
  Shape shape = Shape::kRound;
  std::optional<Shape> maybe;
  bool ran = false;
  const auto configure = [&](CLI::App& app) {
    add_choice(app, "--shape", shape, {{"round", Shape::kRound}, {"square", Shape::kSquare}, {"flat", Shape::kFlat}},
               "a shape");
    add_choice(app, "--maybe", maybe, {{"round", Shape::kRound}, {"flat", Shape::kFlat}}, "an optional shape");
  };
  const auto run = [&](Context&) -> Result<void> {
    ran = true;
    return {};
  };
  const Ran bad = run_with({"--shape", "oval", "in.glb"}, configure, run);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "test-tool: error: --shape must be round, square or flat, not 'oval'\n");
  EXPECT_FALSE(ran) << "the value is checked before the tool runs";
  EXPECT_EQ(run_with({"--maybe", "Round", "in.glb"}, configure, run).err,
            "test-tool: error: --maybe must be round or flat, not 'Round'\n");
  EXPECT_EQ(run_with({"--format", "obj", "in.glb"}, configure, run).err,
            "test-tool: error: --format must be glb, gltf or embedded, not 'obj'\n");
  EXPECT_EQ(run_with({"--shape", "square", "in.glb"}, configure, run).exit_code, 0);
  EXPECT_TRUE(ran);
}

TEST(AddChoice, HelpShowsTheDefaultName) {
  Shape shape = Shape::kSquare;
  CLI::App app;
  add_choice(app, "--shape", shape, {{"round", Shape::kRound}, {"square", Shape::kSquare}}, "a shape");
  EXPECT_NE(app.help().find("--shape TEXT=square"), std::string::npos) << app.help();
  EXPECT_TRUE(check_choices(app).has_value());
}

TEST(FlagsForFields, BackquotedFieldsBecomeFlags) {
  const std::vector<std::pair<std::string, std::string>> table{{"animation", "--anim"}, {"by_s", "--by"}};
  EXPECT_EQ(flags_for_fields("`to` and `name` cannot be combined", table), "--to and --name cannot be combined");
  EXPECT_EQ(flags_for_fields("`animation` 'Walk' not found; `by_s` is 2", table), "--anim 'Walk' not found; --by is 2");
  EXPECT_EQ(flags_for_fields("`max_iterations` must be >= 1", table), "--max-iterations must be >= 1");
  EXPECT_EQ(flags_for_fields("`from.animation` is unknown", {{"from.animation", "--from"}}), "--from is unknown");
}

TEST(FlagsForFields, OtherTextPassesUnchanged) {
  for (const char* text : {"--to and --name cannot be combined", "no quotes at all", "a lone ` backquote",
                           "`Not A Field` stays", "empty `` stays", "node 'a`b' is odd"})
    EXPECT_EQ(flags_for_fields(text, {}), text);
}

TEST(RunTool, ErrorsAndWarningsNameFlagsForFields) {
  const ToolInfo info{"test-tool", "A tool.", "Does nothing.", "test-tool in.glb", {{"animation", "--anim"}}};
  std::vector<std::string> args{"test-tool", "in.glb"};
  std::vector<char*> argv{args[0].data(), args[1].data(), nullptr};
  ::testing::internal::CaptureStderr();
  const int code = run_tool(
      2, argv.data(), info, [](CLI::App&) {},
      [](Context& ctx) -> Result<void> {
        ctx.warn(Warning{"`clamp_deg` cut the turn", "/nodes/2", {}});
        return usage_error("`animation` 'Run' is not in the file", "/animations");
      });
  EXPECT_EQ(code, 2);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "test-tool: warning: in.glb: /nodes/2: --clamp-deg cut the turn\n"
            "test-tool: error: in.glb: /animations: --anim 'Run' is not in the file\n");
}

TEST(RunTool, AnErrorInAnotherFileNamesItAfterTheInput) {
  const Ran bad = run_with(
      {"in.glb"}, [](CLI::App&) {},
      [](Context& ctx) -> Result<void> {
        ctx.warn(Warning{"odd", "/nodes/0", "other.glb"});
        return in_file(bad_input_error("broken", "/accessors/1"), "other.glb");
      });
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err,
            "test-tool: warning: in.glb: 'other.glb': /nodes/0: odd\n"
            "test-tool: error: in.glb: 'other.glb': /accessors/1: broken\n");
  // A usage error about the other file is about the command line: no main input in the line.
  const Ran usage = run_with(
      {"in.glb"}, [](CLI::App&) {},
      [](Context&) -> Result<void> { return in_file(usage_error("no animation"), "other.glb"); });
  EXPECT_EQ(usage.err, "test-tool: error: 'other.glb': no animation\n");
  const Ran plain = run_with(
      {"in.glb"}, [](CLI::App&) {}, [](Context&) -> Result<void> { return bad_input_error("broken"); });
  EXPECT_EQ(plain.err, "test-tool: error: in.glb: broken\n");
}

TEST(OptionFileError, NamesTheOptionAndTheFile) {
  const Error e = option_file_error("--spec", "s.json", usage_error("must be > 0", "/layers/0/weight"));
  EXPECT_EQ(e.code, ErrorCode::kUsage);
  EXPECT_EQ(e.message, "--spec s.json /layers/0/weight: must be > 0");
  EXPECT_TRUE(e.pointer.empty());
  EXPECT_EQ(option_file_error("--spec", "s.json", io_error("cannot read")).message, "--spec s.json: cannot read");
}

}  // namespace
}  // namespace anim::tools
