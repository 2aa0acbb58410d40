// The command-line contract shared by every tool: input/output options, reading input, writing
// output atomically, error and warning lines, exit codes. A tool's main.cpp adds its flags (filling
// the op's options struct), then calls `ctx.transform(op)`: read the input, run the op, print its
// warnings, write the output.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "libanim/core/progress.h"
#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "tools/common/flag_values.h"

namespace anim::tools {

struct ToolInfo {
  const char* name;         // "anim-retime"
  const char* summary;      // one line: what it does
  const char* description;  // paragraphs shown in --help after the summary
  const char* example;      // one example pipe
  // Option fields whose flag is not "--" + the field in kebab-case: {"animation", "--anim"}.
  std::vector<std::pair<std::string, std::string>> field_flags = {};
  // The input's format when it is not glTF ("BVH" for anim-import): named in --help, and a batch
  // then writes each output as <input's stem>.glb (or .gltf with --format) instead of keeping the
  // input's name and format.
  const char* input_format = nullptr;
};

// A field_flags table made of a shared one (kMotionFieldFlags) and a tool's own entries.
inline std::vector<std::pair<std::string, std::string>> with_flags(
    std::vector<std::pair<std::string, std::string>> shared,
    const std::vector<std::pair<std::string, std::string>>& own) {
  shared.insert(shared.end(), own.begin(), own.end());
  return shared;
}

// `field` -> the tool's flag, for every backquoted option field of a libanim message (see
// libanim/core/result.h): the table's flag, else "--" + the field with '_' -> '-'. Text in
// backquotes that is no field name (lower case, digits, '_', '.') and all other text stay as they are.
std::string flags_for_fields(const std::string& message,
                             const std::vector<std::pair<std::string, std::string>>& field_flags);

struct IoOptions {
  std::string input = "-";   // the input this run reads (one of `inputs`)
  std::string output = "-";  // where this run writes (for a batch: DIR/<input's name>)
  // The inputs as given: several with -o DIR/ make a batch (tools/common/batch.h).
  std::vector<std::string> inputs;
  unsigned jobs = 0;       // --jobs N: processes for a batch; 0: every core this process may use
  bool fail_fast = false;  // --fail-fast: a batch starts no input after one failed
  // A batch run without --format writes each input's own format (GLB, .gltf + .bin, embedded).
  bool keep_input_format = false;
  // -o DIR/: outputs share a folder, so each names its image side files after itself
  // (own_side_file_names in output_target.h) and two inputs' textures never land on one file.
  bool own_side_files = false;
  std::optional<FileFormat>
      format;            // --format glb | gltf | embedded; unset: from the output's extension, GLB on stdout
  std::string base_dir;  // where relative URIs of stdin input resolve
  // --allow-outside-uris DIR (repeatable): folders besides the asset's own that its uris may read.
  std::vector<std::string> allowed_uri_roots;
  bool no_draco = false;
};

// What a tool writes: glTF (adds --format and --no-draco), a text report, or a PNG image (written as a
// report is, but never to a terminal; a batch names each output <input's name>.png).
enum class Output { kGltf, kText, kPng };

// How a text tool joins the reports of several inputs on stdout (`anim-info A.glb B.glb`) into one
// output: what comes before the first report, between two and after the last of those written (an
// input that fails writes none). Default: the reports one after the other.
struct ReportJoin {
  std::string open, separator, close;
};

// A file's worth of bytes for a tool that reports sizes: the input as read (the main file and every
// side file its uris named) and the output as it is about to be written (every file of it).
struct FileBytes {
  std::size_t input = 0;
  std::size_t output = 0;
};

// The output serialised in the chosen format (Context::prepare_output), not yet written.
struct PreparedOutput {
  std::vector<OutputFile> files;  // the main file first or among them (empty relative_path)
  FileFormat format = FileFormat::kGlb;
  std::size_t size() const;  // bytes over every file
};

// What a tool's run function gets: the parsed I/O options and a way to report warnings/progress.
class Context {
 public:
  Context(const ToolInfo& info, IoOptions& io) : info_(info), io_(io) {}
  const IoOptions& io() const { return io_; }
  // The input as error lines name it: its path, or "<stdin>".
  std::string input_name() const;
  // Whether this run's report is one of several on stdout (several inputs, no -o DIR/), which the
  // tool's ReportJoin joins: a text report then says which input it is about.
  bool one_of_several_reports() const { return io_.inputs.size() > 1 && io_.output == "-"; }
  // "tool: warning: INPUT: POINTER: message" on stderr unless -q (with 'FILE': after INPUT when
  // the warning is about another file); option fields become flags (flags_for_fields).
  void warn(const Warning& warning) const;
  void warn(const std::string& message, const std::string& pointer = {}) const { warn(Warning{message, pointer, {}}); }
  // Shown with -v only.
  void info(const std::string& message) const;
  bool verbose() const { return verbose_ > 0; }
  // For an op's `progress` option: draws "tool: LABEL done/total" in place on stderr while stderr is
  // a terminal and -q is not given (cleared when done reaches total); an empty function otherwise.
  ProgressFn progress(const std::string& label) const;

  // Reads and parses the input (all of it, before any output is opened). Its uris read files under
  // the URI policy (tools/common/uri_reader.h): inside the input's folder (--base-dir for stdin) or
  // an --allow-outside-uris folder, regular files only.
  Result<Document> read_input() const;
  // The input's bytes as they are (all of it, before any output is opened), for a tool whose input
  // is not glTF (anim-import): the same stdin and size rules as read_input.
  Result<Bytes> read_input_bytes() const;
  // Reads and parses another glTF file named by an option (--then-file, --from-file), the way
  // read_input reads a file: relative URIs resolve, and must stay, beside it. Its errors name that file.
  Result<Document> read_other(const std::string& path) const;
  // Writes the document to -o in the chosen format (tools/common/output_target.h): a regular file
  // atomically (temp files renamed into place, mode kept, a symlink's target replaced), a device or
  // FIFO straight through; a .gltf's side files stay inside its folder.
  Result<void> write_output(Document&& doc) const;
  // write_output in two steps: the document serialised as it will be written (refusals about the
  // output, such as binary glTF to a terminal, come here), then written.
  Result<PreparedOutput> prepare_output(Document&& doc) const;
  Result<void> commit_output(const PreparedOutput& output) const;
  // The bytes read_input read: the input file (or stdin) and the side files its uris named.
  std::size_t input_bytes() const { return input_bytes_; }
  // Writes text (a report) to -o or stdout, the same way.
  Result<void> write_text(const std::string& text) const;
  // Writes an image's bytes the same way; a usage error when they would go to a terminal.
  Result<void> write_image(const Bytes& bytes) const;

  // Prints a report's warnings, in order (a report type without warnings prints nothing).
  template <typename Report>
  void warn_all(const Report& report) const {
    if constexpr (requires { report.warnings; })
      for (const Warning& w : report.warnings) warn(w);
  }

  // The template of a tool: reads the input, runs `op(doc)` (returning Result<Report>), prints the
  // report's `warnings` (when it has them), then `after(report)` (info lines, side outputs, a
  // refusal: void or Result<void>), then writes the document.
  template <typename Op, typename After>
  Result<void> transform(Op&& op, After&& after) const {
    ANIM_TRY_ASSIGN(Document doc, read_input());
    ANIM_TRY_ASSIGN(auto report, op(doc));
    warn_all(report);
    if constexpr (std::is_void_v<decltype(after(report))>)
      after(report);
    else
      ANIM_TRY(after(report));
    return write_output(std::move(doc));
  }
  template <typename Op>
  Result<void> transform(Op&& op) const {
    return transform(std::forward<Op>(op), [](const auto&) {});
  }

  // transform for a tool that reports file sizes: `after(report, FileBytes)` (returning Result<void>)
  // runs once the output is serialised and before it is written, so a refusal there still leaves
  // no output.
  template <typename Op, typename After>
  Result<void> transform_measured(Op&& op, After&& after) const {
    ANIM_TRY_ASSIGN(Document doc, read_input());
    ANIM_TRY_ASSIGN(auto report, op(doc));
    warn_all(report);
    ANIM_TRY_ASSIGN(const PreparedOutput output, prepare_output(std::move(doc)));
    ANIM_TRY(after(report, FileBytes{input_bytes_, output.size()}));
    return commit_output(output);
  }

  // The same for a tool that makes a new document from input that is not glTF: `op(bytes, doc)` fills
  // the empty `doc` and returns Result<Report>.
  template <typename Op, typename After>
  Result<void> create(Op&& op, After&& after) const {
    ANIM_TRY_ASSIGN(const Bytes bytes, read_input_bytes());
    Document doc;
    ANIM_TRY_ASSIGN(auto report, op(bytes, doc));
    warn_all(report);
    after(report);
    return write_output(std::move(doc));
  }

  // The same for a tool whose output is text: `op(doc)` returns Result<std::string>.
  template <typename Op>
  Result<void> report(Op&& op) const {
    ANIM_TRY_ASSIGN(const Document doc, read_input());
    ANIM_TRY_ASSIGN(const std::string text, op(doc));
    return write_text(text);
  }

  // The same for a tool whose output is an image (Output::kPng): `op(doc)` returns Result<Bytes>.
  template <typename Op>
  Result<void> image(Op&& op) const {
    ANIM_TRY_ASSIGN(const Document doc, read_input());
    ANIM_TRY_ASSIGN(const Bytes bytes, op(doc));
    return write_image(bytes);
  }

 private:
  friend int run_tool(int, char**, const ToolInfo&, const std::function<void(CLI::App&)>&,
                      const std::function<Result<void>(Context&)>&, Output, const std::function<ReportJoin()>&);
  const ToolInfo& info_;
  IoOptions& io_;
  bool quiet_ = false;
  int verbose_ = 0;
  mutable std::size_t input_bytes_ = 0;  // set by read_input
};

// Runs a tool: builds the CLI (common options + `configure`), parses argv, calls `run`, prints the
// error line and returns the exit code. Every numeric option `configure` adds (CLI11 type FLOAT,
// INT, UINT) takes decimal numbers only (see parse_number). An exception escaping `run` is exit 5
// with one "internal error" line, never a crash. `join` (called after parsing, so that it may depend
// on the options) says how a text tool's reports of several inputs share stdout.
int run_tool(int argc, char** argv, const ToolInfo& info, const std::function<void(CLI::App&)>& configure,
             const std::function<Result<void>(Context&)>& run, Output output = Output::kGltf,
             const std::function<ReportJoin()>& join = {});

template <typename T>
inline constexpr bool kIsOptional = false;
template <typename T>
inline constexpr bool kIsOptional<std::optional<T>> = true;

// Adds an option that takes one of `choices` (its name on the command line -> its value). Any other
// value is a usage error "FLAG must be A, B or C, not 'X'", reported after parsing like the errors
// of a run function. The default shown in --help is the name of `value`'s initial value.
template <typename T>
requires(!kIsOptional<T>) CLI::Option* add_choice(CLI::App& app, const std::string& flag, T& value,
                                                  std::vector<std::pair<std::string, T>> choices,
                                                  const std::string& help);
// The same for a value that may be left unset (nullopt: not given); no default is shown.
template <typename T>
CLI::Option* add_choice(CLI::App& app, const std::string& flag, std::optional<T>& value,
                        std::vector<std::pair<std::string, T>> choices, const std::string& help);

// Runs the checks `add_choice` registered on `app`, after app.parse: the first bad value's error.
// run_tool calls it; tests of a configure function call it too.
Result<void> check_choices(const CLI::App& app);

// Reads a file named by an option (--limits, --target-track): kIo naming it when it cannot be read.
Result<Bytes> read_option_file(const std::string& path);
// The same as text, for an optional option (--limits FILE.json): nullopt when `path` is empty.
Result<std::optional<std::string>> read_optional_text_file(const std::string& path);
// Writes a side output named by an option (--report) the way -o is written; "-" writes stderr.
Result<void> write_option_file(const std::string& path, const std::string& text);

// An error from a side file named by an option (--spec FILE): "--spec FILE[ POINTER]: message",
// not about the main input (kept for the tools' messages of today, which name the option).
Error option_file_error(const std::string& option, const std::string& path, Error error);

namespace detail {
// add_choice's deferred check, kept per option of `app` until check_choices runs it.
void defer_check(const CLI::App& app, std::function<Result<void>()> check);
std::string choice_list(const std::vector<std::string>& names);
}  // namespace detail

template <typename T>
CLI::Option* add_choice(CLI::App& app, const std::string& flag, std::optional<T>& value,
                        std::vector<std::pair<std::string, T>> choices, const std::string& help) {
  auto text = std::make_shared<std::optional<std::string>>();
  CLI::Option* option = app.add_option(flag, *text, help)->type_name("TEXT");
  detail::defer_check(app, [text, &value, flag, choices = std::move(choices)]() -> Result<void> {
    if (!text->has_value()) return {};
    std::vector<std::string> names;
    for (const auto& [name, v] : choices) {
      if (name == **text) {
        value = v;
        return {};
      }
      names.push_back(name);
    }
    return usage_error(flag + " must be " + detail::choice_list(names) + ", not '" + **text + "'");
  });
  return option;
}

template <typename T>
requires(!kIsOptional<T>) CLI::Option* add_choice(CLI::App& app, const std::string& flag, T& value,
                                                  std::vector<std::pair<std::string, T>> choices,
                                                  const std::string& help) {
  auto given = std::make_shared<std::optional<T>>();
  std::string shown;
  for (const auto& [name, v] : choices)
    if (v == value) shown = name;
  CLI::Option* option = add_choice(app, flag, *given, std::move(choices), help);
  detail::defer_check(app, [given, &value]() -> Result<void> {
    if (given->has_value()) value = **given;
    return {};
  });
  return option->default_str(shown);
}

}  // namespace anim::tools
