// The shared command-line contract: options, input, atomic output, error lines, exit codes.
#include "tools/common/tool.h"

#include "libanim/core/limits.h"

#include "libanim/gltf/draco_mesh.h"
#include "tools/common/batch.h"
#include "tools/common/output_target.h"
#include "tools/common/printable.h"
#include "tools/common/progress.h"
#include "tools/common/suggest.h"
#include "tools/common/uri_reader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace anim::tools {
namespace {

namespace fs = std::filesystem;

constexpr const char* kExitCodes =
    "Exit codes (the same for every anim-tools program):\n"
    "  0  success\n"
    "  1  bad input data (malformed or inconsistent glTF)\n"
    "  2  usage error (unknown option, bad value, unknown animation or joint)\n"
    "  3  I/O error (a file cannot be read or written, closed output pipe)\n"
    "  4  unsupported feature (valid glTF this tool cannot handle)\n"
    "  5  internal error (a bug: please report it)\n";

Result<Bytes> read_stream(std::FILE* f, const std::string& name) {
  Bytes bytes;
  std::size_t used = 0;
  bytes.resize(1 << 16);
  while (true) {
    const std::size_t n = std::fread(bytes.data() + used, 1, bytes.size() - used, f);
    used += n;
    if (used < bytes.size()) break;
    if (used > kMaxInputBytes)
      return bad_input_error(name + " holds more than " + std::to_string(kMaxInputBytes) +
                             " bytes (kMaxInputBytes, the most a GLB can declare)");
    bytes.resize(std::min(bytes.size() * 2, kMaxInputBytes + 1));
  }
  if (std::ferror(f)) return io_error("cannot read " + name + ": " + std::strerror(errno));
  bytes.resize(used);
  return bytes;
}

Result<Bytes> read_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return io_error("cannot read '" + path.string() + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    ::close(fd);
    return io_error("cannot read '" + path.string() +
                    "': " + (S_ISDIR(st.st_mode) ? "it is a directory" : std::strerror(errno)));
  }
  // The user's own input, bounded only by what a GLB can declare (a device such as /dev/zero ends).
  if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > kMaxInputBytes) {
    ::close(fd);
    return bad_input_error("'" + path.string() + "' holds " + std::to_string(st.st_size) + " bytes, more than " +
                           std::to_string(kMaxInputBytes) + " (kMaxInputBytes, the most a GLB can declare)");
  }
  auto bytes = read_descriptor(fd, static_cast<std::size_t>(st.st_size), kMaxInputBytes, "'" + path.string() + "'");
  ::close(fd);
  return bytes;
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// The output format the options ask for, before any input is read: --format, else the output's
// extension (any case), else GLB for stdout, a device or a FIFO. A batch that keeps each input's
// format decides when the input is read (write_output).
Result<FileFormat> choose_format(const IoOptions& io) {
  if (io.format == FileFormat::kGltf && io.output == "-")
    return usage_error(
        "--format gltf writes a .bin file beside the output; use -o FILE, or --format embedded for stdout");
  if (io.format) return *io.format;
  if (io.output == "-") return FileFormat::kGlb;
  const std::string ext = lower_extension(io.output);
  if (ext == ".gltf") return FileFormat::kGltf;
  if (ext == ".glb") return FileFormat::kGlb;
  if (io.keep_input_format) return FileFormat::kGlb;  // replaced by the input's own format
  if (auto target = resolve_output_target(io.output); target && target->kind == TargetKind::kStream)
    return FileFormat::kGlb;
  return usage_error("cannot tell the output format from the name '" + io.output +
                     "': name it .glb or .gltf, or give --format glb|gltf|embedded");
}

// Whether two paths name one existing file (an input edited in place).
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return a != "-" && b != "-" && fs::equivalent(a, b, ec) && !ec;
}

// The format written: the options' choice, except that a .gltf output keeps an embedded input
// embedded when it is that input edited in place, and a batch without --format keeps each input's.
FileFormat output_format(const IoOptions& io, FileFormat chosen, const Document& doc) {
  if (io.format) return chosen;
  if (io.keep_input_format) return doc.source_format;
  if (chosen == FileFormat::kGltf && doc.source_format == FileFormat::kEmbedded && same_file(io.input, io.output))
    return FileFormat::kEmbedded;
  return chosen;
}

Result<void> write_stdout(ByteSpans pieces) {
  if (!write_fully(STDOUT_FILENO, pieces)) {
    if (errno == EPIPE) return io_error("");  // the reader went away: end quietly
    return io_error(std::string("cannot write to stdout: ") + std::strerror(errno));
  }
  return {};
}

Result<void> write_stdout(const Bytes& bytes) {
  const std::span<const std::uint8_t> one[] = {bytes};
  return write_stdout(one);
}

// One line on stderr, escaped: names, pointers and parser messages come from untrusted bytes.
void print_line(const std::string& line) { std::fprintf(stderr, "%s\n", printable(line).c_str()); }

// "INPUT: " (not for a usage error about the command line alone), then "'FILE': " when the error or
// warning is about another file, then "POINTER: ".
std::string where(const std::string& input, const std::string& file, const std::string& pointer, bool usage) {
  std::string line;
  // A usage error is about the command line, unless it points into the document (an unknown --anim).
  if (!usage || (file.empty() && !pointer.empty())) line += input + ": ";
  if (!file.empty()) line += "'" + file + "': ";
  if (!pointer.empty()) line += pointer + ": ";
  return line;
}

void print_error(const ToolInfo& info, const std::string& input, const Error& error) {
  if (error.code == ErrorCode::kIo && error.message.empty()) return;  // EPIPE
  print_line(std::string(info.name) +
             ": error: " + where(input, error.file, error.pointer, error.code == ErrorCode::kUsage) +
             flags_for_fields(error.message, info.field_flags));
}

// The folder a glTF file's relative uris resolve in: the file's own ("" when it has none).
std::string folder_of(const std::string& path) { return fs::path(path).parent_path().string(); }

// The value as CLI11 should convert it, or the reason it is no number: CLI11 alone takes '' as the
// default, "0x10" as 16 and "010" as 8 (strtoll with base 0), inf and nan as numbers.
std::string check_numeric_value(std::string& value, const std::string& type) {
  const bool integer = type != "FLOAT";
  const std::string shown = "'" + value + "'";
  if (value.empty()) return "the value is empty; give a decimal number";
  if (!is_decimal(value, integer))
    return shown + (integer ? " is not a whole decimal number" : " is not a decimal number");
  if (type == "UINT" && value.front() == '-') return shown + " is not a whole number >= 0";
  if (integer) {
    // Leading zeros are dropped, so that "010" is ten, as a reader of the command line sees it.
    const std::size_t sign = value.front() == '+' || value.front() == '-';
    std::size_t first = sign;
    while (first + 1 < value.size() && value[first] == '0') ++first;
    value.erase(sign, first - sign);
  } else {
    errno = 0;
    const double v = std::strtod(value.c_str(), nullptr);
    if (!std::isfinite(v)) return shown + " is out of the range of a double";
  }
  return {};
}

// Numeric options take decimal numbers only, for every tool, without each main.cpp saying so.
void make_numbers_strict(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size_max() == 0) continue;  // a flag
    const std::string type = opt->get_type_name();
    if (type != "FLOAT" && type != "INT" && type != "UINT" && type != "NUMBER") continue;
    const std::string kind = type == "NUMBER" ? "FLOAT" : type;
    // A transform runs first, before other validators and the conversion, and may normalise.
    opt->transform(CLI::Validator([kind](std::string& value) { return check_numeric_value(value, kind); }, ""));
  }
}

}  // namespace

std::string Context::input_name() const { return io_.input == "-" ? "<stdin>" : io_.input; }

void Context::warn(const Warning& warning) const {
  if (quiet_) return;
  print_line(std::string(info_.name) + ": warning: " + where(input_name(), warning.file, warning.pointer, false) +
             flags_for_fields(warning.message, info_.field_flags));
}

void Context::info(const std::string& message) const {
  if (verbose_ > 0) print_line(std::string(info_.name) + ": " + message);
}

ProgressFn Context::progress(const std::string& label) const {
  if (quiet_ || !stderr_is_terminal()) return {};
  auto line = std::make_shared<ProgressLine>(std::string(info_.name) + ": " + label, true);
  return [line](std::size_t done, std::size_t total) {
    line->update(done, total);
    if (done >= total) line->finish();
  };
}

Result<Bytes> Context::read_input_bytes() const {
  const bool from_stdin = io_.input == "-";
  if (from_stdin && ::isatty(STDIN_FILENO))
    return usage_error("no input file given, and stdin is a terminal: name an input file, or pipe one in");
  Result<Bytes> bytes = from_stdin ? read_stream(stdin, "stdin") : read_file(io_.input);
  if (!bytes) return bytes.error();
  // Nothing to parse: a pipe whose writer failed, or a file that holds no byte (the error line names it).
  if (bytes->empty())
    return bad_input_error(from_stdin ? "no input on stdin (did the previous stage fail?)" : "empty file");
  return bytes;
}

Result<Document> Context::read_input() const {
  const bool from_stdin = io_.input == "-";
  if (from_stdin && ::isatty(STDIN_FILENO))
    return usage_error("no input file given, and stdin is a terminal: name a .gltf or .glb file, or pipe one in");
  Result<Bytes> bytes = read_input_bytes();
  if (!bytes) return bytes.error();
  const std::string folder = from_stdin ? io_.base_dir : folder_of(io_.input);
  input_bytes_ = bytes->size();
  const UriReader reader = make_uri_reader({folder, io_.allowed_uri_roots});
  // Side files count towards the input's size as they are read.
  const UriReader counting = [&](const std::string& path) {
    Result<Bytes> side = reader(path);
    if (side) input_bytes_ += side->size();
    return side;
  };
  auto doc = parse_document(std::move(*bytes), counting);
  const auto about_a_file_uri = [](const Error& e) {
    const std::string tail = "/uri";
    return e.pointer.size() > tail.size() &&
           e.pointer.compare(e.pointer.size() - tail.size(), tail.size(), tail) == 0 &&
           (e.message.rfind("cannot read", 0) == 0 || e.message.rfind("uri ", 0) == 0);
  };
  if (!doc && from_stdin && io_.base_dir.empty() && about_a_file_uri(doc.error())) {
    Error error = doc.error();
    error.message +=
        " (a .gltf on stdin reads its relative uris from the working folder: give --base-dir DIR, the "
        "folder it came from)";
    return error;
  }
  return doc;
}

Result<Document> Context::read_other(const std::string& path) const {
  ANIM_TRY_ASSIGN(Bytes bytes, read_file(path));  // its message names the file
  if (bytes.empty()) return in_file(bad_input_error("empty file"), path);
  auto doc = parse_document(std::move(bytes), make_uri_reader({folder_of(path), io_.allowed_uri_roots}));
  if (!doc) return in_file(doc.error(), path);
  return doc;
}

std::size_t PreparedOutput::size() const {
  std::size_t bytes = 0;
  for (const OutputFile& file : files) bytes += file.size();
  return bytes;
}

Result<PreparedOutput> Context::prepare_output(Document&& doc) const {
  auto format = choose_format(io_);
  if (!format) return format.error();
  if (io_.output == "-" && *format == FileFormat::kGlb && ::isatty(STDOUT_FILENO))
    return usage_error("refusing to write binary glTF to a terminal: use -o FILE or a pipe");
  if (io_.no_draco) ANIM_TRY(decompress_draco_meshes(doc));
  WriteOptions options;
  options.format = output_format(io_, *format, doc);
  if (io_.output != "-") options.bin_name = fs::path(io_.output).stem().string() + ".bin";
  if (options.format == FileFormat::kGltf && io_.own_side_files)
    own_side_file_names(doc, fs::path(io_.output).stem().string());
  options.bytes = OutputBytes::kPieces;  // written piece by piece: the buffers are never copied whole
  auto files = write_document(std::move(doc), options);
  if (!files) return files.error();
  return PreparedOutput{std::move(*files), options.format};
}

Result<void> Context::commit_output(const PreparedOutput& output) const {
  const std::vector<OutputFile>& files = output.files;
  if (files.empty()) return internal_error("the writer gave no file");
  if (io_.output == "-") return write_stdout(pieces_of(files[0]));
  if (output.format != FileFormat::kGltf) return write_output_file(io_.output, pieces_of(files[0]));
  std::vector<SideFile> side_files;
  const OutputFile* main_file = nullptr;
  for (const OutputFile& file : files) {
    if (file.relative_path.empty())
      main_file = &file;
    else
      side_files.push_back({file.relative_path, pieces_of(file)});
  }
  if (main_file == nullptr) return internal_error("the writer gave no main .gltf file");
  return write_output_with_side_files(io_.output, pieces_of(*main_file), side_files);
}

Result<void> Context::write_output(Document&& doc) const {
  ANIM_TRY_ASSIGN(const PreparedOutput output, prepare_output(std::move(doc)));
  return commit_output(output);
}

Result<void> Context::write_text(const std::string& text) const {
  const Bytes bytes(text.begin(), text.end());
  if (io_.output == "-") return write_stdout(bytes);
  return write_output_file(io_.output, bytes);
}

Result<void> Context::write_image(const Bytes& bytes) const {
  if (io_.output == "-" && ::isatty(STDOUT_FILENO))
    return usage_error("refusing to write an image to a terminal: use -o FILE.png or a pipe");
  if (io_.output == "-") return write_stdout(bytes);
  return write_output_file(io_.output, bytes);
}

Result<Bytes> read_option_file(const std::string& path) { return read_file(path); }

Result<std::optional<std::string>> read_optional_text_file(const std::string& path) {
  if (path.empty()) return std::optional<std::string>();
  ANIM_TRY_ASSIGN(const Bytes bytes, read_file(path));
  return std::optional<std::string>(std::string(bytes.begin(), bytes.end()));
}

Result<void> write_option_file(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fputs(text.c_str(), stderr);
    return {};
  }
  const Bytes bytes(text.begin(), text.end());
  return write_output_file(path, bytes);
}

Error option_file_error(const std::string& option, const std::string& path, Error error) {
  error.message = option + " " + path + (error.pointer.empty() ? "" : " " + error.pointer) + ": " + error.message;
  error.pointer.clear();
  error.file.clear();
  return error;
}

std::string flags_for_fields(const std::string& message,
                             const std::vector<std::pair<std::string, std::string>>& field_flags) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = message.find('`', at);
    const std::size_t close = open == std::string::npos ? open : message.find('`', open + 1);
    if (close == std::string::npos) break;
    const std::string field = message.substr(open + 1, close - open - 1);
    const bool is_field =
        !field.empty() && field.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_.") == std::string::npos;
    out += message.substr(at, open - at);
    if (is_field) {
      std::string flag;
      for (const auto& [name, mapped] : field_flags)
        if (name == field) flag = mapped;
      if (flag.empty()) {
        flag = "--" + field;
        std::replace(flag.begin(), flag.end(), '_', '-');
      }
      out += flag;
    } else {
      out += message.substr(open, close - open + 1);
    }
    at = close + 1;
  }
  return out + message.substr(at);
}

namespace detail {

// The checks add_choice defers, per App; run_tool drops an App's entry when the App goes away.
std::map<const CLI::App*, std::vector<std::function<Result<void>()>>>& deferred_checks() {
  static std::map<const CLI::App*, std::vector<std::function<Result<void>()>>> checks;
  return checks;
}

void defer_check(const CLI::App& app, std::function<Result<void>()> check) {
  deferred_checks()[&app].push_back(std::move(check));
}

std::string choice_list(const std::vector<std::string>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return list;
}

}  // namespace detail

Result<void> check_choices(const CLI::App& app) {
  auto& all = detail::deferred_checks();
  const auto it = all.find(&app);
  if (it == all.end()) return {};
  const std::vector<std::function<Result<void>()>> checks = std::move(it->second);
  all.erase(it);
  for (const auto& check : checks) ANIM_TRY(check());
  return {};
}

namespace {

// Usage errors that need no input: they come before any input is read (a terminal on stdout is
// refused before the work, not after it; a terminal on stdin as well is refused by the read, first).
Result<void> check_io_options(const IoOptions& io, Output output) {
  const bool to_terminal = io.output == "-" && ::isatty(STDOUT_FILENO) && !(io.input == "-" && ::isatty(STDIN_FILENO));
  if (output == Output::kPng) {
    if (to_terminal) return usage_error("refusing to write an image to a terminal: use -o FILE.png or a pipe");
    const std::string ext = lower_extension(io.output);
    if (io.output != "-" && !ext.empty() && ext != ".png" && ext != ".apng")
      return usage_error("the output is a PNG image, and '" + io.output + "' names another format: name it .png");
  }
  if (output == Output::kGltf) {
    auto format = choose_format(io);
    if (!format) return format.error();
    if (*format == FileFormat::kGlb && to_terminal)
      return usage_error("refusing to write binary glTF to a terminal: use -o FILE or a pipe");
    if (*format == FileFormat::kGltf) {
      auto target = resolve_output_target(io.output);
      if (target && target->kind == TargetKind::kStream)
        return usage_error("--format gltf writes side files beside the output, and '" + io.output +
                           "' is not a regular file: use --format glb or --format embedded");
    }
  }
  for (const std::string& dir : io.allowed_uri_roots) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      return usage_error("--allow-outside-uris '" + dir + "' is not a folder");
  }
  return {};
}

}  // namespace

namespace {

// Runs `body` (returning an exit code); whatever escapes it (bad_alloc, a third-party exception
// nobody caught) is a bug: one "internal error" line, exit 5, never a crash.
template <typename Body>
int without_escapes(const ToolInfo& info, const Context& context, Body&& body) {
  const auto escaped = [&](const std::string& what) {
    print_error(info, context.input_name(), internal_error("internal error: " + what));
    return static_cast<int>(ErrorCode::kInternal);
  };
  try {
    return body();
  } catch (const std::bad_alloc& e) {
    return escaped(std::string(e.what()) + " (out of memory)");
  } catch (const std::exception& e) {
    return escaped(e.what());
  } catch (...) {
    return escaped("an exception of unknown type");
  }
}

// One input's run, with `io` naming its input and output: every error printed as one line, the exit
// code returned.
int run_once(const ToolInfo& info, Context& context, const IoOptions& io, Output output,
             const std::function<Result<void>(Context&)>& run) {
  return without_escapes(info, context, [&] {
    Result<void> result = check_io_options(io, output);
    if (result) result = run(context);
    if (!result) print_error(info, context.input_name(), result.error());
    return result ? 0 : static_cast<int>(result.error().code);
  });
}

bool is_folder(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

// The runs the command line asks for: none listed (one run, io.input and io.output set) or a batch,
// one item per input with its output DIR/<input's name> (the extension of --format when given; a
// text report's .json, or .txt with --text).
Result<std::vector<BatchItem>> plan_batch(IoOptions& io, const CLI::App& app, Output output, bool gltf_input) {
  if (io.inputs.empty()) io.inputs.emplace_back("-");
  const bool to_folder = io.output != "-" && (io.output.back() == '/' || is_folder(io.output));
  if (!to_folder) {
    if (io.inputs.size() == 1) {
      io.input = io.inputs[0];
      return std::vector<BatchItem>{};
    }
    if (output == Output::kText && io.output == "-") {  // several reports, one after the other
      std::vector<BatchItem> items;
      for (const std::string& input : io.inputs) items.push_back({input, "-"});
      return items;
    }
    return usage_error(std::to_string(io.inputs.size()) +
                       " inputs need -o DIR/ (a folder for their outputs), not -o '" + io.output + "'");
  }
  if (!is_folder(io.output))
    return usage_error("the output folder '" + io.output + "' does not exist (outputs never create folders)");
  const CLI::Option* text = app.get_option_no_throw("--text");
  const bool text_report = text != nullptr && text->count() > 0;
  std::vector<BatchItem> items;
  std::map<std::string, std::string> written_by;
  for (const std::string& input : io.inputs) {
    if (input == "-") return usage_error("stdin (-) cannot be an input of -o DIR/: name the files");
    const fs::path path(input);
    std::string name = path.filename().string();
    if (output == Output::kText) name += text_report ? ".txt" : ".json";
    if (output == Output::kPng) name += ".png";
    if (output == Output::kGltf && (io.format || !gltf_input))
      name = path.stem().string() + (io.format.value_or(FileFormat::kGlb) == FileFormat::kGlb ? ".glb" : ".gltf");
    const std::string out = (fs::path(io.output) / name).string();
    if (auto [it, added] = written_by.emplace(out, input); !added) {
      std::string message = "the inputs '";
      message.append(it->second).append("' and '").append(input).append("' would both write '").append(out);
      message += "'";
      return usage_error(message);
    }
    items.push_back({input, out});
  }
  io.keep_input_format = output == Output::kGltf && !io.format && gltf_input;
  io.own_side_files = true;
  if (items.size() > 1) return items;
  io.input = items[0].input;
  io.output = items[0].output;
  return std::vector<BatchItem>{};
}

// How a batch of `items` inputs runs: -j, --fail-fast, a progress line on a terminal, and the
// tool's ReportJoin for reports on stdout.
BatchOptions batch_options(const ToolInfo& info, const IoOptions& io, std::size_t items, bool quiet,
                           const std::function<ReportJoin()>& join) {
  BatchOptions options;
  options.jobs = std::min<unsigned>(io.jobs == 0 ? available_cores() : io.jobs, items);
  options.fail_fast = io.fail_fast;
  if (!quiet && stderr_is_terminal()) options.progress_prefix = std::string(info.name) + ": inputs";
  if (join && io.output == "-") {
    const ReportJoin j = join();
    options.stdout_open = j.open;
    options.stdout_separator = j.separator;
    options.stdout_close = j.close;
  }
  return options;
}

}  // namespace

namespace {

// The input, output, batch and URI options every tool has.
void add_io_options(CLI::App& app, IoOptions& io, const ToolInfo& info, Output output) {
  const std::string input_help =
      info.input_format == nullptr
          ? std::string(
                "input .gltf or .glb file (default -: stdin); several files with -o DIR/ run as a batch, "
                "each written to DIR/<its name>")
          : std::string("input ") + info.input_format +
                " file (default -: stdin); several files with -o DIR/ run as a batch, each written to "
                "DIR/<its name without extension>.glb (.gltf with --format gltf or embedded)";
  app.add_option("input", io.inputs, input_help)->type_name("IN...");
  app.add_option("-j,--jobs", io.jobs, "a batch runs this many inputs at once (default: every core)")
      ->default_str("all");
  app.add_flag("--fail-fast", io.fail_fast, "a batch starts no further input once one has failed");
  app.add_option("-o,--output", io.output,
                 "output file; - writes stdout. A regular file is replaced atomically and keeps its mode "
                 "(through a symlink, the link's target); a device or FIFO is written straight through")
      ->capture_default_str();
  if (output == Output::kGltf) {
    add_choice(app, "--format", io.format,
               {{"glb", FileFormat::kGlb}, {"gltf", FileFormat::kGltf}, {"embedded", FileFormat::kEmbedded}},
               "glb | gltf (with a .bin beside it) | embedded (base64 data URIs); "
               "default: from the output's extension (.glb or .gltf, any case; an embedded input edited in place "
               "stays embedded), glb for stdout, a batch keeps each input's own");
    app.add_flag("--no-draco", io.no_draco, "write Draco-compressed meshes decompressed");
  }
  app.add_option("--base-dir", io.base_dir, "folder that relative URIs of stdin input resolve against (default: .)");
  app.add_option("--allow-outside-uris", io.allowed_uri_roots,
                 "uris may also read files inside DIR (repeatable); by default a uri reads only "
                 "regular files inside the input's folder (--base-dir for stdin)")
      ->allow_extra_args(false)
      ->type_name("DIR")
      ->default_str("");
}

// The one usage line of a command line CLI11 refused.
int parse_failure(CLI::App& app, const ToolInfo& info, const CLI::ParseError& e) {
  // A mistyped option is named with the nearest real one. CLI11 checks required options before
  // extras, so `--joit X` would otherwise read "--joint is required".
  std::optional<std::string> unknown;
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr || dynamic_cast<const CLI::RequiredError*>(&e) != nullptr)
    unknown = unknown_option_message(app, app.remaining());
  const bool suggested = unknown && unknown->find("(did you mean") != std::string::npos;
  print_line(std::string(info.name) + ": error: " + (unknown ? *unknown : std::string(e.what())) +
             (suggested ? "" : std::string(" (see ") + info.name + " --help)"));
  return static_cast<int>(ErrorCode::kUsage);
}

}  // namespace

int run_tool(int argc, char** argv, const ToolInfo& info, const std::function<void(CLI::App&)>& configure,
             const std::function<Result<void>(Context&)>& run, Output output, const std::function<ReportJoin()>& join) {
  std::setlocale(LC_ALL, "C");
  std::signal(SIGPIPE, SIG_IGN);  // EPIPE is handled as an error value instead
  IoOptions io;
  Context context(info, io);
  return without_escapes(info, context, [&]() -> int {
    CLI::App app(std::string(info.summary) + "\n\n" + info.description, info.name);
    // add_choice's checks refer to this App's variables: never let them outlive it.
    const std::unique_ptr<const CLI::App, void (*)(const CLI::App*)> forget_checks(
        &app, [](const CLI::App* a) { detail::deferred_checks().erase(a); });
    app.option_defaults()->always_capture_default();
    app.get_formatter()->column_width(30);
    app.footer(std::string("Example:\n  ") + info.example + "\n\n" + kExitCodes);
    app.set_version_flag("--version", std::string(info.name) + " (anim-tools) " + ANIM_VERSION);
    add_io_options(app, io, info, output);
    app.add_flag("-q,--quiet", context.quiet_, "hide warnings");
    app.add_flag("-v,--verbose", context.verbose_, "report what was done on stderr");
    configure(app);
    make_numbers_strict(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::fputs(app.help().c_str(), stdout);
      return 0;
    } catch (const CLI::CallForVersion&) {
      std::printf("%s (anim-tools) %s\n", info.name, ANIM_VERSION);
      return 0;
    } catch (const CLI::ParseError& e) {
      return parse_failure(app, info, e);
    }
    if (auto checked = check_choices(app); !checked) {
      print_error(info, context.input_name(), checked.error());
      return static_cast<int>(checked.error().code);
    }
    auto batch = plan_batch(io, app, output, info.input_format == nullptr);
    if (!batch) {
      print_error(info, context.input_name(), batch.error());
      return static_cast<int>(batch.error().code);
    }
    if (batch->empty()) return run_once(info, context, io, output, run);
    const BatchOptions options = batch_options(info, io, batch->size(), context.quiet_, join);
    return run_batch(*batch, options, info.name, [&](const BatchItem& item) {
      io.input = item.input;
      io.output = item.output;
      return run_once(info, context, io, output, run);
    });
  });
}

}  // namespace anim::tools
