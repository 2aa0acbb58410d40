// Every example command a user can copy runs as written from the repository root on the shipped
// sample (samples/walker.gltf): each tool's --help (the footer's "Example:" and command lines in the
// description), the README's command blocks and pipelines/*.sh. Each exits 0 and what it writes passes the glTF
// validator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include "generated/build_lists.h"
#include "support/run.h"

namespace anim::test {
namespace {

const char* const kSample = ANIM_SOURCE_DIR "/samples/walker.gltf";

// The tools, as the build makes them (kBuiltTools: every tools/<name>/main.cpp; new tools are tested
// unasked).
const std::vector<std::string>& tool_names() { return kBuiltTools; }

std::string trimmed(const std::string& line) {
  const std::size_t first = line.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return line.substr(first, line.find_last_not_of(" \t") + 1 - first);
}

std::string first_word(const std::string& command) { return command.substr(0, command.find(' ')); }

// Whether a line of text is a command a user would copy: it starts with a tool's name or `cat`.
bool is_command(const std::string& line) {
  const std::string word = first_word(line);
  if (word == "cat") return true;
  const std::vector<std::string> tools = tool_names();
  return std::find(tools.begin(), tools.end(), word) != tools.end() && line.size() > word.size();
}

// The commands in indented lines (a help text's or a README's), a trailing '\' joining the next
// line; comment lines ('#') and lines of prose are skipped.
std::vector<std::string> indented_commands(const std::string& text) {
  std::vector<std::string> commands;
  std::istringstream in(text);
  std::string line, pending;
  while (std::getline(in, line)) {
    const bool indented = !line.empty() && (line[0] == ' ' || line[0] == '\t');
    std::string t = trimmed(line);
    if (!pending.empty()) {
      pending += " ";
    } else if (!indented || t.empty() || t[0] == '#' || !is_command(t)) {
      continue;
    }
    const bool continues = !t.empty() && t.back() == '\\';
    if (continues) t = trimmed(t.substr(0, t.size() - 1));
    pending += t;
    if (!continues) {
      commands.push_back(pending);
      pending.clear();
    }
  }
  if (!pending.empty()) commands.push_back(pending);
  return commands;
}

// `command` inside the single quotes that run() wraps it in.
std::string quoted_for_run(const std::string& command) {
  std::string out;
  for (const char c : command) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out;
}

// The glTF files a command writes with -o (quotes removed).
std::vector<std::string> gltf_outputs(const std::string& command) {
  std::vector<std::string> files;
  std::istringstream words(command);
  std::string word, previous;
  while (words >> word) {
    if (previous == "-o" || previous == "--output") {
      word.erase(std::remove(word.begin(), word.end(), '\''), word.end());
      word.erase(std::remove(word.begin(), word.end(), '"'), word.end());
      const std::string ext = fs::path(word).extension();
      if (ext == ".glb" || ext == ".gltf") files.push_back(word);
    }
    previous = word;
  }
  return files;
}

::testing::AssertionResult valid_gltf(const std::vector<std::string>& files, const fs::path& dir) {
  if (files.empty()) return ::testing::AssertionSuccess();
  return validates(dir, files);
}

// Runs one example as written in `dir`: exit 0, and every glTF it writes (-o files, or stdout) valid.
void expect_runs(const std::string& command, const fs::path& dir) {
  SCOPED_TRACE(command);
  const RunResult r = run(quoted_for_run(command), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> files = gltf_outputs(command);
  for (const std::string& f : files) EXPECT_TRUE(fs::exists(dir / f)) << f << " was not written";
  // GLB on stdout: the magic and version 2 (a text report may start with "glTF" too).
  if (r.out.rfind(std::string("glTF\x02\0\0\0", 8), 0) == 0) {
    write_file_text(dir / "example-stdout.glb", r.out);
    files.push_back("example-stdout.glb");
  }
  EXPECT_TRUE(valid_gltf(files, dir));
}

// The folder an example runs in, as the repository root has the samples: samples/walker.gltf,
// samples/walker_take.gltf, samples/mocap.bvh and samples/mannequin.gltf and nothing else, so an example that names a
// file the repository does not have (walker.glb) fails here as it would for a user. The examples write into the folder.
void add_sample(const fs::path& dir) {
  fs::create_directories(dir / "samples");
  fs::copy_file(kSample, dir / "samples" / "walker.gltf");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/walker_take.gltf", dir / "samples" / "walker_take.gltf");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/mocap.bvh", dir / "samples" / "mocap.bvh");
  fs::copy_file(ANIM_SOURCE_DIR "/samples/mannequin.gltf", dir / "samples" / "mannequin.gltf");
}

class HelpExamples : public ::testing::TestWithParam<std::string> {};

TEST_P(HelpExamples, RunAsWrittenOnTheSample) {
  const std::string tool = GetParam();
  ASSERT_TRUE(fs::exists(fs::path(ANIM_BIN_DIR) / tool)) << tool << " is not built";
  TempDir dir;
  add_sample(dir.path());
  const RunResult help = run(tool + " --help", dir.path());
  ASSERT_EQ(help.exit_code, 0) << help.err;
  const std::size_t footer = help.out.find("\nExample:\n");
  ASSERT_NE(footer, std::string::npos) << tool << " --help has no example:\n" << help.out;
  const std::vector<std::string> examples = indented_commands(help.out);
  // The footer's example is one of them (so that a change of the help layout cannot skip it).
  const std::vector<std::string> in_footer = indented_commands(help.out.substr(footer));
  ASSERT_FALSE(in_footer.empty()) << help.out;
  EXPECT_NE(std::find(examples.begin(), examples.end(), in_footer.front()), examples.end());
  for (const std::string& example : examples) expect_runs(example, dir.path());
}

INSTANTIATE_TEST_SUITE_P(EveryTool, HelpExamples, ::testing::ValuesIn(tool_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(ExampleCommands, FindsIndentedCommandsAndJoinsContinuedLines) {
  const std::string text =
      "anim-retime --scale 2 prose.glb is no example\n"
      "  --anim TEXT  an option line\n"
      "    # a comment\n"
      "    anim-retime --scale 2 walker.glb \\\n"
      "      | anim-info --text\n"
      "  cat walker.glb | anim-info\n"
      "    make demo\n";
  EXPECT_EQ(indented_commands(text), (std::vector<std::string>{"anim-retime --scale 2 walker.glb | anim-info --text",
                                                               "cat walker.glb | anim-info"}));
  EXPECT_EQ(gltf_outputs("anim-retime a.glb -o 'b.glb' | x -o c.json --output d.gltf"),
            (std::vector<std::string>{"b.glb", "d.gltf"}));
}

TEST(ExampleCommands, ReadmeCommandsRunInOrderOnTheSample) {
  const std::string readme = read_file_text(ANIM_SOURCE_DIR "/README.md");
  ASSERT_NE(readme.find("\n## Pipelines\n"), std::string::npos);
  const std::vector<std::string> commands = indented_commands(readme);
  // At least the opening pipe and the three commands of the Pipelines section.
  ASSERT_GE(commands.size(), 4u) << readme;
  TempDir dir;
  add_sample(dir.path());
  // In order, in one folder: a later command reads what an earlier one wrote (walker-reach.glb).
  for (const std::string& command : commands) expect_runs(command, dir.path());
}

// pipelines/*.sh with the arguments their "# Usage:" line names: INPUT is the sample (Fox for a
// pipeline that says it needs Fox), BIN_DIR the tools, other words output names in the folder.
TEST(ExampleCommands, PipelineScriptsRunOnTheSample) {
  std::vector<fs::path> scripts;
  for (const auto& entry : fs::directory_iterator(ANIM_SOURCE_DIR "/pipelines"))
    if (entry.path().extension() == ".sh") scripts.push_back(entry.path());
  std::sort(scripts.begin(), scripts.end());
  ASSERT_FALSE(scripts.empty());
  for (const fs::path& script : scripts) {
    SCOPED_TRACE(script.filename().string());
    const std::string text = read_file_text(script);
    const std::size_t usage = text.find("# Usage: ");
    ASSERT_NE(usage, std::string::npos) << "no '# Usage:' line";
    const std::string line = text.substr(usage, text.find('\n', usage) - usage);
    const std::string input = line.find("Fox") != std::string::npos
                                  ? std::string(ANIM_ASSETS_DIR "/Fox/glTF-Binary/Fox.glb")
                                  : std::string(kSample);
    std::istringstream words(line.substr(0, line.find('(')));
    std::string word, command = "sh \"" + script.string() + "\"";
    std::vector<std::string> outputs;
    words >> word >> word >> word;  // "#", "Usage:", the script
    while (words >> word) {
      if (word == "INPUT") {
        command += " \"" + input + "\"";
      } else if (word == "BIN_DIR") {
        command += " \"" ANIM_BIN_DIR "\"";
      } else {
        std::string name = word;
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
        if (fs::path(name).extension().empty() && name.find("dir") == std::string::npos) name += ".glb";
        if (fs::path(name).extension() == ".glb" || fs::path(name).extension() == ".gltf") outputs.push_back(name);
        command += " " + name;
      }
    }
    TempDir dir;
    const RunResult r = run(command, dir.path());
    ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.err;
    for (const std::string& f : outputs) EXPECT_TRUE(fs::exists(dir / f)) << f << " was not written";
    // Whatever glTF the script wrote (demo.sh writes into its OUT_DIR).
    std::vector<std::string> written;
    for (const auto& entry : fs::recursive_directory_iterator(dir.path()))
      if (entry.path().extension() == ".glb" || entry.path().extension() == ".gltf")
        written.push_back(fs::relative(entry.path(), dir.path()));
    EXPECT_FALSE(written.empty()) << command;
    EXPECT_TRUE(valid_gltf(written, dir.path()));
  }
}

}  // namespace
}  // namespace anim::test
