// Tests for unknown_option_message (tools/common/suggest.h): the mistyped option named, and the
// nearest option suggested only when it is near, through CLI11's own parse of a command line.
#include "tools/common/suggest.h"

#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace anim::tools {
namespace {

// A tool's options as CLI11 holds them: an input, -o, -v, a few long options and an alias.
struct Tool {
  CLI::App app{"test", "test-tool"};
  std::string input, output, anim;
  double scale = 1, at = 0;
  bool verbose = false;
  Tool() {
    app.add_option("input", input);
    app.add_option("-o,--output", output);
    app.add_flag("-v,--verbose", verbose);
    app.add_option("--scale", scale);
    app.add_option("--anim,--from", anim);
    app.add_option("--time,--at", at);
  }
  // The message for a command line, as run_tool would get it from CLI11's ExtrasError.
  std::optional<std::string> message_for(std::vector<std::string> args) {
    args.insert(args.begin(), "test-tool");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ExtrasError&) {
      return unknown_option_message(app, app.remaining());
    }
    ADD_FAILURE() << "CLI11 raised no ExtrasError";
    return std::nullopt;
  }
};

TEST(UnknownOption, SuggestsTheNearestLongName) {
  Tool tool;
  EXPECT_EQ(tool.message_for({"--scael", "2", "in.glb"}), "unknown option --scael (did you mean --scale?)");
}

TEST(UnknownOption, TakesTheNameBeforeAnEqualsSign) {
  Tool tool;
  EXPECT_EQ(tool.message_for({"--scael=2", "in.glb"}), "unknown option --scael (did you mean --scale?)");
}

TEST(UnknownOption, SuggestsAliasesAndShortNames) {
  Tool tool;
  EXPECT_EQ(tool.message_for({"--fro", "Walk", "in.glb"}), "unknown option --fro (did you mean --from?)");
  Tool other;
  EXPECT_EQ(other.message_for({"--verbos", "in.glb"}), "unknown option --verbos (did you mean --verbose?)");
  Tool single_dash;
  // A long name typed with one dash: CLI11 reads it as short options, the suggestion is the long one.
  EXPECT_EQ(single_dash.message_for({"-scale", "2", "in.glb"}), "unknown option -scale (did you mean --scale?)");
}

TEST(UnknownOption, NoSuggestionWhenNothingIsNear) {
  Tool tool;
  EXPECT_EQ(tool.message_for({"--frobnicate", "in.glb"}), "unknown option --frobnicate");
  Tool short_option;
  // One letter is too short to guess from: every other short name is as near.
  EXPECT_EQ(short_option.message_for({"-x", "in.glb"}), "unknown option -x");
}

TEST(UnknownOption, TheDistanceAllowedGrowsWithTheLength) {
  // Three edits from --duration-limit, allowed for 11 letters (11 / 3 = 3) ...
  CLI::App app{"test", "test-tool"};
  double limit = 0;
  app.add_option("--duration-limit", limit);
  EXPECT_EQ(unknown_option_message(app, {"--duratonlimt"}),
            "unknown option --duratonlimt (did you mean --duration-limit?)");
  // ... but not for 5 (at most 2).
  EXPECT_EQ(unknown_option_message(app, {"--dlimt"}), "unknown option --dlimt");
  Tool tool;
  EXPECT_EQ(tool.message_for({"--sxxle", "in.glb"}), "unknown option --sxxle (did you mean --scale?)");
  Tool far;
  EXPECT_EQ(far.message_for({"--sxxxe", "in.glb"}), "unknown option --sxxxe");
}

TEST(UnknownOption, TheFirstOptionLikeExtraIsNamed) {
  Tool tool;
  EXPECT_EQ(tool.message_for({"in.glb", "second.glb", "--scael", "2", "--anmi"}),
            "unknown option --scael (did you mean --scale?)");
}

TEST(UnknownOption, NulloptWhenNoExtraLooksLikeAnOption) {
  Tool tool;
  // A second input, stdin's "-" and a negative number are no options: CLI11's message stays.
  EXPECT_EQ(tool.message_for({"in.glb", "second.glb"}), std::nullopt);
  EXPECT_EQ(unknown_option_message(tool.app, {"-", "-0.5", "--", "-.5"}), std::nullopt);
  EXPECT_EQ(unknown_option_message(tool.app, {}), std::nullopt);
}

TEST(UnknownOption, ARequiredOptionMistypedIsNamedToo) {
  // CLI11 checks required options before extras, so `--joit X` raises RequiredError for --joint;
  // the extras are known by then, and the typo is the better message (run_tool asks for both).
  CLI::App app{"test", "test-tool"};
  std::string joint, input;
  app.add_option("input", input);
  app.add_option("--joint", joint)->required();
  std::vector<std::string> args = {"test-tool", "--joit", "Hand", "in.glb"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  EXPECT_THROW(app.parse(static_cast<int>(argv.size()), argv.data()), CLI::RequiredError);
  EXPECT_EQ(unknown_option_message(app, app.remaining()), "unknown option --joit (did you mean --joint?)");
}

TEST(UnknownOption, NulloptForAnOptionTheToolHas) {
  Tool tool;
  // Not a typo: CLI11 refused it for another reason, and its message says which.
  EXPECT_EQ(unknown_option_message(tool.app, {"--scale"}), std::nullopt);
}

}  // namespace
}  // namespace anim::tools
