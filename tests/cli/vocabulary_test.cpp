// One vocabulary across tools: --anim, --time, --joint and --joints mean the same everywhere, the old
// spellings (--from, --at) still work as aliases, and a left-out --anim does what --help says, in
// the same words for every tool of a kind (tools/common/vocabulary.h).
#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <vector>

#include "support/run.h"
#include "tools/common/vocabulary.h"

namespace anim::test {
namespace {

const std::string kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";

std::string first_word(const std::string& command) { return command.substr(0, command.find(' ')); }

// Runs `command` (on the sample, writing out.glb) and returns the output's bytes.
std::string output_of(const std::string& command, const TempDir& dir) {
  fs::remove(dir / "out.glb");
  const RunResult r = run(command + " \"" + kWalker + "\" -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
  return read_file_text(dir / "out.glb");
}

TEST(Vocabulary, OldSpellingsAreAliasesThatGiveTheSameBytes) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"track-copy --anim Wave --joints 'Hand_*' --to Walk", "track-copy --from Wave --joints 'Hand_*' --to Walk"},
      {"fk-rotate --joint UpperArm_L --angle 30 --anim Walk --time 0.5",
       "fk-rotate --joint UpperArm_L --angle 30 --anim Walk --at 0.5"},
      {"ik-solve --effector Hand_L --target 0.4,1.3,0.3 --anim Walk --time 0.25",
       "ik-solve --joint Hand_L --target 0.4,1.3,0.3 --anim Walk --at 0.25"},
  };
  for (const auto& [primary, alias] : pairs) {
    const std::string expected = output_of(primary, dir);
    ASSERT_FALSE(expected.empty()) << primary;
    EXPECT_EQ(output_of(alias, dir), expected) << alias;
  }
  // The time matters (so the pairs above compare something): another --time gives other bytes.
  EXPECT_NE(output_of("fk-rotate --joint UpperArm_L --angle 30 --anim Walk --time 0.1", dir),
            output_of("fk-rotate --joint UpperArm_L --angle 30 --anim Walk --time 0.5", dir));
}

TEST(Vocabulary, HelpShowsThePrimaryNameFirst) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> shown = {{"track-copy", "  --anim,--from TEXT"},
                                                                  {"fk-rotate", "  --time,--at FLOAT"},
                                                                  {"ik-solve", "  --time,--at FLOAT"},
                                                                  {"ik-solve", "  --effector,--joint TEXT"}};
  for (const auto& [tool, names] : shown) {
    const RunResult help = run(tool + " --help", dir.path());
    ASSERT_EQ(help.exit_code, 0) << help.err;
    EXPECT_NE(help.out.find(names), std::string::npos) << tool << " --help lacks '" << names << "':\n" << help.out;
  }
}

TEST(Vocabulary, EachHelpSaysWhatALeftOutAnimMeansInTheSharedWords) {
  TempDir dir;
  const std::vector<std::pair<std::string, const char*>> cases = {
      {"anim-retime", tools::kAnimDefaultAll},   {"anim-offset", tools::kAnimDefaultAll},
      {"track-concat", tools::kAnimDefaultOnly}, {"track-copy", tools::kAnimDefaultOnly},
      {"track-mirror", tools::kAnimDefaultOnly}, {"fk-rotate", tools::kAnimDefaultRest},
      {"ik-solve", tools::kAnimDefaultRest},     {"bake-skin", tools::kAnimDefaultRest}};
  for (const auto& [tool, words] : cases) {
    const RunResult help = run(tool + " --help", dir.path());
    ASSERT_EQ(help.exit_code, 0) << help.err;
    // CLI11 wraps option descriptions: compare with runs of spaces and newlines made one space.
    std::string flat;
    for (const char c : help.out)
      if (!(std::isspace(static_cast<unsigned char>(c)) && !flat.empty() && flat.back() == ' '))
        flat += std::isspace(static_cast<unsigned char>(c)) ? ' ' : c;
    EXPECT_NE(flat.find(words), std::string::npos) << tool << " --help does not say '" << words << "'";
  }
}

TEST(Vocabulary, ALeftOutAnimOnTwoAnimationsIsAUsageErrorListingTheirNames) {
  TempDir dir;
  for (const std::string command :
       {"track-concat --then Walk", "track-copy --name Copy", "track-mirror", "track-copy --to Walk"}) {
    const RunResult r = run(command + " \"" + kWalker + "\" -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, first_word(command),
                              {"/animations: ", "--anim is needed: the file has 2 animations (#0 'Walk', #1 'Wave')"}))
        << command;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
  }
  // Named, each of them runs.
  for (const std::string command :
       {"track-concat --anim Wave --then Walk", "track-copy --anim Wave --name Copy", "track-mirror --anim Walk"})
    EXPECT_FALSE(output_of(command, dir).empty()) << command;
}

TEST(Vocabulary, ALeftOutAnimEditsEveryAnimationOrStartsFromTheRestPose) {
  TempDir dir;
  // anim-retime and anim-offset: every animation (-v names each one it edited).
  for (const std::string command : {"anim-retime -v --scale 2", "anim-offset -v --by 0.5"}) {
    const RunResult r = run(command + " \"" + kWalker + "\" -o out.glb", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("'Walk' (#0)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'Wave' (#1)"), std::string::npos) << r.err;
  }
  // fk-rotate and ik-solve: the rest pose, the same as no animation at all in the file.
  for (const std::string command :
       {"fk-rotate -v --joint UpperArm_L --angle 30", "ik-solve -v --effector Hand_L --target 0.4,1.3,0.3"}) {
    const RunResult r = run(command + " \"" + kWalker + "\" -o out.glb", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find(" from the rest pose: "), std::string::npos) << r.err;
    const RunResult named = run(command + " --anim Walk \"" + kWalker + "\" -o out.glb", dir.path());
    ASSERT_EQ(named.exit_code, 0) << named.err;
    EXPECT_NE(named.err.find(" from 'Walk' (#0)"), std::string::npos) << named.err;
  }
}

}  // namespace
}  // namespace anim::test
