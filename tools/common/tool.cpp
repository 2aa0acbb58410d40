// The shared command-line contract: options, input, atomic output, error lines, exit codes.
#include "tools/common/tool.h"

#include "libanim/gltf/draco_mesh.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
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

Error io_error(const std::string& message) { return make_error(ErrorCode::kIo, message); }

Result<Bytes> read_stream(std::FILE* f, const std::string& name) {
  Bytes bytes;
  std::size_t used = 0;
  bytes.resize(1 << 16);
  while (true) {
    const std::size_t n = std::fread(bytes.data() + used, 1, bytes.size() - used, f);
    used += n;
    if (used < bytes.size()) break;
    bytes.resize(bytes.size() * 2);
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
    return io_error("cannot read '" + path.string() + "': " + (S_ISDIR(st.st_mode) ? "it is a directory" : std::strerror(errno)));
  }
  // One read of the size the file has; a file that grows meanwhile is read to its end all the same.
  Bytes bytes(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t used = 0;
  while (true) {
    const ssize_t n = ::read(fd, bytes.data() + used, bytes.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int saved = errno;
      ::close(fd);
      return io_error("cannot read '" + path.string() + "': " + std::strerror(saved));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
    if (used == bytes.size()) bytes.resize(bytes.size() * 2);
  }
  ::close(fd);
  bytes.resize(used);
  return bytes;
}

Result<FileFormat> choose_format(const IoOptions& io) {
  if (io.format == "glb") return FileFormat::kGlb;
  if (io.format == "gltf") {
    if (io.output == "-") return usage_error("--format gltf writes a .bin file beside the output; use -o FILE, or --format embedded for stdout");
    return FileFormat::kGltf;
  }
  if (io.format == "embedded") return FileFormat::kEmbedded;
  if (!io.format.empty()) return usage_error("--format must be glb, gltf or embedded, not '" + io.format + "'");
  if (io.output == "-") return FileFormat::kGlb;
  const std::string ext = fs::path(io.output).extension().string();
  if (ext == ".gltf") return FileFormat::kGltf;
  return FileFormat::kGlb;
}

bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// mkstemp creates files 0600; outputs get the mode any new file would (0666 less the umask).
mode_t regular_file_mode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

// Writes every file to a temporary name beside its target, then renames them all; on any failure
// the temporaries are removed and no target is touched.
Result<void> write_files_atomically(const std::vector<std::pair<fs::path, const Bytes*>>& files) {
  std::vector<std::pair<std::string, fs::path>> written;
  auto cleanup = [&written] {
    for (const auto& [temp, target] : written) ::unlink(temp.c_str());
  };
  for (const auto& [target, bytes] : files) {
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string temp = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) {
      cleanup();
      return io_error("cannot write '" + target.string() + "': " + std::strerror(errno));
    }
    written.emplace_back(temp, target);
    const bool ok = write_all(fd, bytes->data(), bytes->size());
    const int saved = errno;
    ::fchmod(fd, regular_file_mode());
    if (::close(fd) != 0 || !ok) {
      cleanup();
      return io_error("cannot write '" + target.string() + "': " + std::strerror(ok ? errno : saved));
    }
  }
  for (const auto& [temp, target] : written) {
    if (std::rename(temp.c_str(), target.c_str()) != 0) {
      const int saved = errno;
      cleanup();
      return io_error("cannot write '" + target.string() + "': " + std::strerror(saved));
    }
  }
  return {};
}

Result<void> write_stdout(const Bytes& bytes) {
  if (!write_all(STDOUT_FILENO, bytes.data(), bytes.size())) {
    if (errno == EPIPE) return make_error(ErrorCode::kIo, "");  // the reader went away: end quietly
    return io_error(std::string("cannot write to stdout: ") + std::strerror(errno));
  }
  return {};
}

void print_error(const ToolInfo& info, const std::string& input, const Error& error) {
  if (error.code == ErrorCode::kIo && error.message.empty()) return;  // EPIPE
  std::string line = std::string(info.name) + ": error: ";
  // A usage error is about the command line, unless it points into the document (an unknown --anim).
  if (error.code != ErrorCode::kUsage || !error.pointer.empty()) line += input + ": ";
  if (!error.pointer.empty()) line += error.pointer + ": ";
  line += error.message;
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace

std::string Context::input_name() const { return io_.input == "-" ? "<stdin>" : io_.input; }

void Context::warn(const std::string& message, const std::string& pointer) const {
  if (quiet_) return;
  std::fprintf(stderr, "%s: warning: %s: %s%s\n", info_.name, input_name().c_str(),
               pointer.empty() ? "" : (pointer + ": ").c_str(), message.c_str());
}

void Context::info(const std::string& message) const {
  if (verbose_ > 0) std::fprintf(stderr, "%s: %s\n", info_.name, message.c_str());
}

Result<Document> Context::read_input() const {
  Result<Bytes> bytes = io_.input == "-" ? read_stream(stdin, "stdin") : read_file(io_.input);
  if (!bytes) return bytes.error();
  const fs::path base = io_.input == "-" ? fs::path(io_.base_dir.empty() ? "." : io_.base_dir)
                                         : fs::path(io_.input).parent_path();
  const UriReader reader = [&base](const std::string& relative) -> Result<Bytes> {
    auto data = read_file(base / relative);
    if (!data) return make_error(ErrorCode::kIo, "cannot read '" + relative + "' (resolved to '" +
                                                     (base / relative).lexically_normal().string() + "')");
    return data;
  };
  return parse_document(std::move(*bytes), reader);
}

Result<Document> Context::read_other(const std::string& path) const {
  auto bytes = read_file(path);  // its message names the file
  if (!bytes) return bytes.error();
  const fs::path base = fs::path(path).parent_path();
  const UriReader reader = [&base](const std::string& relative) -> Result<Bytes> {
    auto data = read_file(base / relative);
    if (!data) return make_error(ErrorCode::kIo, "cannot read '" + relative + "' (resolved to '" +
                                                     (base / relative).lexically_normal().string() + "')");
    return data;
  };
  auto doc = parse_document(std::move(*bytes), reader);
  if (!doc) {
    // The error line names the main input; the pointer is into this other file, so it goes in the message.
    const Error& e = doc.error();
    return make_error(e.code, "'" + path + "': " + (e.pointer.empty() ? "" : e.pointer + ": ") + e.message);
  }
  return doc;
}

Result<void> Context::write_output(Document&& doc) const {
  auto format = choose_format(io_);
  if (!format) return format.error();
  if (io_.output == "-" && *format == FileFormat::kGlb && ::isatty(STDOUT_FILENO))
    return usage_error("refusing to write binary glTF to a terminal: use -o FILE or a pipe");
  if (io_.no_draco) ANIM_TRY(decompress_draco_meshes(doc));
  WriteOptions options;
  options.format = *format;
  if (io_.output != "-") options.bin_name = fs::path(io_.output).stem().string() + ".bin";
  auto files = write_document(std::move(doc), options);
  if (!files) return files.error();
  if (io_.output == "-") return write_stdout((*files)[0].bytes);
  const fs::path main_path(io_.output);
  const fs::path dir = main_path.parent_path();
  std::vector<std::pair<fs::path, const Bytes*>> targets;
  for (const OutputFile& file : *files) {
    if (file.relative_path.empty()) {
      targets.emplace_back(main_path, &file.bytes);
      continue;
    }
    const fs::path target = dir / file.relative_path;
    // An image the output would overwrite with its own bytes (output beside the input) is left alone.
    auto existing = read_file(target);
    if (existing && *existing == file.bytes) continue;
    std::error_code ec;
    fs::create_directories(target.parent_path().empty() ? fs::path(".") : target.parent_path(), ec);
    targets.emplace_back(target, &file.bytes);
  }
  return write_files_atomically(targets);
}

Result<void> Context::write_text(const std::string& text) const {
  const Bytes bytes(text.begin(), text.end());
  if (io_.output == "-") return write_stdout(bytes);
  return write_files_atomically({{fs::path(io_.output), &bytes}});
}

Result<std::vector<double>> parse_numbers(const std::string& text, std::size_t count, const std::string& option) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    auto v = parse_number(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin), option);
    if (!v) return usage_error(option + ": '" + text + "' is not " + std::to_string(count) + " finite numbers separated by commas");
    out.push_back(*v);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (out.size() != count) return usage_error(option + ": '" + text + "' is not " + std::to_string(count) + " finite numbers separated by commas");
  return out;
}

Result<Bytes> read_option_file(const std::string& path) { return read_file(path); }

Result<void> write_option_file(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fputs(text.c_str(), stderr);
    return {};
  }
  const Bytes bytes(text.begin(), text.end());
  return write_files_atomically({{fs::path(path), &bytes}});
}

Error usage_error(const std::string& message) { return make_error(ErrorCode::kUsage, message); }

Result<double> parse_number(const std::string& text, const std::string& option) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    return usage_error(option + ": '" + text + "' is not a finite number");
  return v;
}

int run_tool(int argc, char** argv, const ToolInfo& info, const std::function<void(CLI::App&)>& configure,
             const std::function<Result<void>(Context&)>& run, Output output) {
  std::setlocale(LC_ALL, "C");
  std::signal(SIGPIPE, SIG_IGN);  // EPIPE is handled as an error value instead
  IoOptions io;
  Context context(info, io);
  CLI::App app(std::string(info.summary) + "\n\n" + info.description, info.name);
  app.option_defaults()->always_capture_default();
  app.get_formatter()->column_width(30);
  app.footer(std::string("Example:\n  ") + info.example + "\n\n" + kExitCodes);
  app.set_version_flag("--version", std::string(info.name) + " (anim-tools) " + ANIM_VERSION);
  app.add_option("input", io.input, "input .gltf or .glb file; - reads stdin")->capture_default_str();
  app.add_option("-o,--output", io.output, "output file; - writes stdout")->capture_default_str();
  if (output == Output::kGltf) {
    app.add_option("--format", io.format,
                   "glb | gltf (with a .bin beside it) | embedded (base64 data URIs); "
                   "default: from the output's extension (.gltf -> gltf), glb for stdout");
    app.add_flag("--no-draco", io.no_draco, "write Draco-compressed meshes decompressed");
  }
  app.add_option("--base-dir", io.base_dir, "folder that relative URIs of stdin input resolve against (default: .)");
  app.add_flag("-q,--quiet", context.quiet_, "hide warnings");
  app.add_flag("-v,--verbose", context.verbose_, "report what was done on stderr");
  configure(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::printf("%s (anim-tools) %s\n", info.name, ANIM_VERSION);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see %s --help)\n", info.name, e.what(), info.name);
    return static_cast<int>(ErrorCode::kUsage);
  }
  // Usage errors come before any input is read.
  if (output == Output::kGltf) {
    if (auto format = choose_format(io); !format) {
      print_error(info, context.input_name(), format.error());
      return static_cast<int>(ErrorCode::kUsage);
    }
  }
  Result<void> result = run(context);
  if (!result) {
    print_error(info, context.input_name(), result.error());
    return static_cast<int>(result.error().code);
  }
  return 0;
}

}  // namespace anim::tools
