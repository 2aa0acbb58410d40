// The command-line contract shared by every tool: input/output options, reading input, writing
// output atomically, error lines and exit codes. A tool's main.cpp adds its own options and calls
// one libanim operation between read_input and write_output.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim::tools {

struct ToolInfo {
  const char* name;         // "anim-retime"
  const char* summary;      // one line: what it does
  const char* description;  // paragraphs shown in --help after the summary
  const char* example;      // one example pipe
};

struct IoOptions {
  std::string input = "-";
  std::string output = "-";
  std::string format;    // glb | gltf | embedded; empty: from the output's extension, GLB on stdout
  std::string base_dir;  // where relative URIs of stdin input resolve
  // --allow-outside-uris DIR (repeatable): folders besides the asset's own that its uris may read.
  std::vector<std::string> allowed_uri_roots;
  bool no_draco = false;
};

// What a tool writes: glTF (adds --format and --no-draco) or a text report.
enum class Output { kGltf, kText };

// What a tool's run function gets: the parsed I/O options and a way to report warnings/progress.
class Context {
 public:
  Context(const ToolInfo& info, IoOptions& io) : info_(info), io_(io) {}
  const IoOptions& io() const { return io_; }
  // The input as error lines name it: its path, or "<stdin>".
  std::string input_name() const;
  // "tool: warning: INPUT: POINTER: message" on stderr unless -q.
  void warn(const std::string& message, const std::string& pointer = {}) const;
  // Shown with -v only.
  void info(const std::string& message) const;
  bool verbose() const { return verbose_ > 0; }

  // Reads and parses the input (all of it, before any output is opened). Its uris read files under
  // the URI policy (tools/common/uri_reader.h): inside the input's folder (--base-dir for stdin) or
  // an --allow-outside-uris folder, regular files only.
  Result<Document> read_input() const;
  // Reads and parses another glTF file named by an option (--then-file, --from-file), the way
  // read_input reads a file: relative URIs resolve, and must stay, beside it. Its errors name that file.
  Result<Document> read_other(const std::string& path) const;
  // Writes the document to -o in the chosen format (tools/common/output_target.h): a regular file
  // atomically (temp files renamed into place, mode kept, a symlink's target replaced), a device or
  // FIFO straight through; a .gltf's side files stay inside its folder.
  Result<void> write_output(Document&& doc) const;
  // Writes text (a report) to -o or stdout, the same way.
  Result<void> write_text(const std::string& text) const;

 private:
  friend int run_tool(int, char**, const ToolInfo&, const std::function<void(CLI::App&)>&,
                      const std::function<Result<void>(Context&)>&, Output);
  const ToolInfo& info_;
  IoOptions& io_;
  bool quiet_ = false;
  int verbose_ = 0;
};

// Runs a tool: builds the CLI (common options + `configure`), parses argv, calls `run`, prints the
// error line and returns the exit code. Every numeric option `configure` adds (CLI11 type FLOAT,
// INT, UINT) takes decimal numbers only (see parse_number). An exception escaping `run` is exit 5
// with one "internal error" line, never a crash.
int run_tool(int argc, char** argv, const ToolInfo& info, const std::function<void(CLI::App&)>& configure,
             const std::function<Result<void>(Context&)>& run, Output output = Output::kGltf);

// Parses one number of an option value ("X,Y,Z" lists, "FROM:TO" ranges): a finite decimal number,
// [+-]digits[.digits][e[+-]digits] (or .digits), nothing else. Empty text, hex (0x10), inf, nan,
// spaces and values that overflow a double are kUsage naming the option.
Result<double> parse_number(const std::string& text, const std::string& option);

// Parses exactly `count` comma-separated finite numbers ("X,Y,Z"); kUsage naming the option.
Result<std::vector<double>> parse_numbers(const std::string& text, std::size_t count, const std::string& option);

// Reads a file named by an option (--limits, --target-track): kIo naming it when it cannot be read.
Result<Bytes> read_option_file(const std::string& path);
// Writes a side output named by an option (--report) the way -o is written; "-" writes stderr.
Result<void> write_option_file(const std::string& path, const std::string& text);

// Error helper for tools: a usage error naming the option.
Error usage_error(const std::string& message);

}  // namespace anim::tools
