// Output targets: what -o (and --report) names decides how it is written; see output_target.h.
#include "tools/common/output_target.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include "libanim/gltf/uri.h"

namespace anim::tools {
namespace {

namespace fs = std::filesystem;

Error cannot_write(const std::string& shown, int err) {
  return io_error("cannot write '" + shown + "': " + std::strerror(err));
}

std::optional<std::string> real_path(const std::string& path) {
  std::unique_ptr<char, decltype(&std::free)> resolved(::realpath(path.c_str(), nullptr), &std::free);
  if (!resolved) return std::nullopt;
  return std::string(resolved.get());
}

std::string parent_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// mkstemp creates files 0600; new outputs get the mode any new file would (0666 less the umask).
mode_t new_file_mode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

// Paths that name an open descriptor (/dev/stdout, /dev/fd/3, /proc/self/fd/1): whatever the
// descriptor is, the shell opened it for us, so it is written in place, never replaced.
bool is_descriptor_path(const std::string& path) {
  const std::string p = lexically_normal_path(path);
  return p == "/dev/stdout" || p == "/dev/stderr" || p.rfind("/dev/fd/", 0) == 0 || p.rfind("/proc/", 0) == 0;
}

// Follows symlinks the way open(2) would, to the path the chain ends at (which need not exist).
Result<std::string> follow_links(const std::string& path) {
  std::string current = path;
  for (int hop = 0; hop < 40; ++hop) {  // 40: Linux's own limit on symlinks in one lookup
    struct stat st {};
    if (::lstat(current.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return current;
    std::string target(PATH_MAX, '\0');
    const ssize_t n = ::readlink(current.c_str(), target.data(), target.size());
    if (n < 0) return cannot_write(path, errno);
    target.resize(static_cast<std::size_t>(n));
    current = target.front() == '/' ? target : (fs::path(parent_of(current)) / target).string();
  }
  return cannot_write(path, ELOOP);
}

// A device, FIFO or descriptor path: opened for writing as it is (no O_CREAT, no temp file, nothing
// renamed over it), so /dev/null stays a device and a FIFO's reader gets the bytes.
Result<void> write_stream(const std::string& path, ByteSpans bytes) {
  // /dev/stdout while stdout is redirected: write the descriptor itself, so that the shell's
  // redirection (its offset, >> appending) holds.
  struct stat st {
  }, std_st{};
  int fd = -1;
  bool own = true;
  if (::stat(path.c_str(), &st) == 0) {
    for (const int std_fd : {STDOUT_FILENO, STDERR_FILENO}) {
      if (::fstat(std_fd, &std_st) == 0 && std_st.st_dev == st.st_dev && std_st.st_ino == st.st_ino) {
        fd = std_fd;
        own = false;
        break;
      }
    }
  }
  if (fd < 0) fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return cannot_write(path, errno);
  const bool ok = write_fully(fd, bytes);
  const int saved = errno;
  if (own && ::close(fd) != 0 && ok) return cannot_write(path, errno);
  if (!ok) return cannot_write(path, saved);
  return {};
}

// Temp files written and waiting to be renamed onto their targets.
class PendingRenames {
 public:
  ~PendingRenames() {
    for (const auto& [temp, target] : pending_) ::unlink(temp.c_str());
  }
  // Writes `bytes` to a temp file beside `target.path`, with the mode (and owner) the target keeps.
  Result<void> write(const OutputTarget& target, ByteSpans bytes, const std::string& shown) {
    const fs::path final_path(target.path);
    std::string name = ".";  // built in steps: GCC 12 warns (-Wrestrict) on "." + string here
    name += final_path.filename().string();
    name += ".tmp-XXXXXX";
    std::string temp = (fs::path(parent_of(target.path)) / name).string();
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) return cannot_write(shown, errno);
    pending_.emplace_back(temp, target.path);
    const bool ok = write_fully(fd, bytes);
    const int saved = errno;
    ::fchmod(fd, target.mode);
    if (target.kind == TargetKind::kRegular && (target.uid != ::geteuid() || target.gid != ::getegid())) {
      // Only root may give a file away; for anyone else the replaced file is theirs already.
      if (::fchown(fd, target.uid, target.gid) != 0) {
      }
    }
    if (::close(fd) != 0 && ok) return cannot_write(shown, errno);
    if (!ok) return cannot_write(shown, saved);
    return {};
  }
  Result<void> commit() {
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (std::rename(pending_[i].first.c_str(), pending_[i].second.c_str()) != 0) {
        const int saved = errno;
        const std::string target = pending_[i].second;
        pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(i));
        return cannot_write(target, saved);
      }
    }
    pending_.clear();
    return {};
  }

 private:
  std::vector<std::pair<std::string, std::string>> pending_;
};

// True when the regular file `path` already holds exactly `bytes` (an image written beside its own
// input), compared piece by piece.
bool holds_bytes(const std::string& path, ByteSpans bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return false;
  std::size_t size = 0;
  for (const auto& piece : bytes) size += piece.size();
  struct stat st {};
  bool same = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) == size;
  for (std::size_t i = 0; same && i < bytes.size(); ++i) {
    Bytes existing(bytes[i].size());
    std::size_t used = 0;
    while (same && used < existing.size()) {
      const ssize_t n = ::read(fd, existing.data() + used, existing.size() - used);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        same = false;
      else
        used += static_cast<std::size_t>(n);
    }
    same = same && std::equal(existing.begin(), existing.end(), bytes[i].begin());
  }
  ::close(fd);
  return same;
}

// Creates the side file's subfolders inside `root` (canonical) one at a time, refusing a symlink or
// file on the way that leads out of it; returns the canonical folder the side file goes into.
Result<std::string> side_folder(const std::string& root, const fs::path& relative_dir, const std::string& shown) {
  std::string current = root;
  for (const auto& part : relative_dir) {
    const std::string segment = part.string();
    if (segment.empty() || segment == "." || segment == "..")
      return internal_error("side file path '" + shown + "' is not a plain relative path");
    current = (fs::path(current) / segment).string();
    struct stat st {};
    if (::lstat(current.c_str(), &st) != 0) {
      if (errno != ENOENT) return cannot_write(shown, errno);
      if (::mkdir(current.c_str(), 0777) != 0 && errno != EEXIST) return cannot_write(shown, errno);
      continue;
    }
    if (S_ISLNK(st.st_mode)) {
      const auto real = real_path(current);
      struct stat real_st {};
      if (!real || !path_is_inside(*real, root) || ::stat(real->c_str(), &real_st) != 0 || !S_ISDIR(real_st.st_mode))
        return io_error("refusing to write '" + shown + "': the folder '" + segment +
                        "' is a symlink that leads out of the output's folder");
      current = *real;
    } else if (!S_ISDIR(st.st_mode)) {
      return io_error("cannot write '" + shown + "': '" + segment + "' is not a folder");
    }
  }
  return current;
}

}  // namespace

bool write_fully(int fd, const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> one[] = {{data, size}};
  return write_fully(fd, one);
}

bool write_fully(int fd, ByteSpans pieces) {
  std::size_t next = 0, done = 0;  // the first piece not fully written, and how much of it is
  std::vector<iovec> iov;
  while (next < pieces.size()) {
    iov.clear();
    for (std::size_t i = next; i < pieces.size() && iov.size() < IOV_MAX; ++i) {
      const std::size_t skip = i == next ? done : 0;
      if (pieces[i].size() == skip) continue;
      iov.push_back({const_cast<std::uint8_t*>(pieces[i].data() + skip), pieces[i].size() - skip});
    }
    if (iov.empty()) return true;
    const ssize_t n = ::writev(fd, iov.data(), static_cast<int>(iov.size()));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    std::size_t left = static_cast<std::size_t>(n);
    while (next < pieces.size() && left >= pieces[next].size() - done) {
      left -= pieces[next].size() - done;
      ++next;
      done = 0;
    }
    done += left;
  }
  return true;
}

std::vector<std::span<const std::uint8_t>> pieces_of(const OutputFile& file) {
  std::vector<std::span<const std::uint8_t>> pieces{std::span<const std::uint8_t>(file.bytes)};
  pieces.insert(pieces.end(), file.tail.begin(), file.tail.end());
  return pieces;
}

Result<OutputTarget> resolve_output_target(const std::string& path) {
  OutputTarget target;
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  const int stat_errno = errno;
  if (is_descriptor_path(path) || (exists && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))) {
    target.kind = TargetKind::kStream;
    target.path = path;
    return target;
  }
  if (exists) {
    if (S_ISDIR(st.st_mode)) return io_error("cannot write '" + path + "': it is a folder");
    // A regular file, perhaps behind symlinks: the file itself is replaced, the links stay.
    const auto real = real_path(path);
    if (!real) return cannot_write(path, errno);
    target.kind = TargetKind::kRegular;
    target.path = *real;
    target.mode = st.st_mode & 0777;
    target.uid = st.st_uid;
    target.gid = st.st_gid;
    return target;
  }
  if (stat_errno != ENOENT) return cannot_write(path, stat_errno);
  // Nothing there, or a dangling symlink: the file the chain ends at is created, in a folder that
  // must exist already.
  auto final_path = follow_links(path);
  if (!final_path) return final_path.error();
  const std::string folder = parent_of(*final_path);
  struct stat folder_st {};
  if (::stat(folder.c_str(), &folder_st) != 0) {
    if (errno == ENOENT)
      return io_error("cannot write '" + path + "': the folder '" + folder +
                      "' does not exist (outputs never create it)");
    return cannot_write(path, errno);
  }
  if (!S_ISDIR(folder_st.st_mode)) return io_error("cannot write '" + path + "': '" + folder + "' is not a folder");
  target.kind = TargetKind::kNew;
  target.path = *final_path;
  target.mode = new_file_mode();
  return target;
}

Result<void> write_output_file(const std::string& path, const Bytes& bytes) {
  const std::span<const std::uint8_t> one[] = {bytes};
  return write_output_file(path, one);
}

Result<void> write_output_file(const std::string& path, ByteSpans bytes) {
  auto target = resolve_output_target(path);
  if (!target) return target.error();
  if (target->kind == TargetKind::kStream) return write_stream(path, bytes);
  PendingRenames pending;
  ANIM_TRY(pending.write(*target, bytes, path));
  return pending.commit();
}

Result<void> write_output_with_side_files(const std::string& main_path, const Bytes& main_bytes,
                                          const std::vector<SideFile>& side_files) {
  const std::span<const std::uint8_t> one[] = {main_bytes};
  return write_output_with_side_files(main_path, one, side_files);
}

Result<void> write_output_with_side_files(const std::string& main_path, ByteSpans main_bytes,
                                          const std::vector<SideFile>& side_files) {
  auto main_target = resolve_output_target(main_path);
  if (!main_target) return main_target.error();
  if (main_target->kind == TargetKind::kStream)
    return usage_error("-o '" + main_path +
                       "' is not a regular file, and --format gltf writes side files "
                       "beside its output: use --format glb or --format embedded");
  // Side files go beside the file actually written (a symlink's target), inside its real folder.
  const auto root = real_path(parent_of(main_target->path));
  if (!root) return cannot_write(main_path, errno);
  const std::string main_final = (fs::path(*root) / fs::path(main_target->path).filename()).string();
  PendingRenames pending;
  for (const SideFile& side : side_files) {
    const fs::path relative(side.relative_path);
    if (side.relative_path.empty() || !path_is_inside(side.relative_path, "") || relative.is_absolute())
      return internal_error("side file path '" + side.relative_path + "' is not a plain relative path");
    const std::string shown = (fs::path(parent_of(main_path)) / relative).lexically_normal().string();
    auto folder = side_folder(*root, relative.parent_path(), shown);
    if (!folder) return folder.error();
    const std::string path = (fs::path(*folder) / relative.filename()).string();
    auto target = resolve_output_target(path);
    if (!target) return target.error();
    if (target->kind == TargetKind::kStream) return io_error("cannot write '" + shown + "': it is not a regular file");
    // A symlink in the folder may lead to a file elsewhere: only a target inside the folder is written.
    const auto target_folder = real_path(parent_of(target->path));
    const std::string final_path =
        target_folder ? (fs::path(*target_folder) / fs::path(target->path).filename()).string() : std::string{};
    if (!target_folder || !path_is_inside(final_path, *root))
      return io_error("refusing to write '" + shown + "': it is a symlink that leads out of the output's folder");
    if (final_path == main_final)
      return usage_error("the side file '" + side.relative_path +
                         "' (named by an image uri) would replace the "
                         "output '" +
                         main_path + "' itself: choose another output name");
    if (target->kind == TargetKind::kRegular && holds_bytes(target->path, side.pieces)) continue;
    ANIM_TRY(pending.write(*target, side.pieces, shown));
  }
  ANIM_TRY(pending.write(*main_target, main_bytes, main_path));
  return pending.commit();
}

void own_side_file_names(Document& doc, const std::string& stem) {
  // The stem as a uri segment: unreserved bytes as they are, every other one %XX.
  std::string prefix;
  for (const char c : stem) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '.' || c == '_' || c == '~') {
      prefix += c;
    } else {
      static const char kHex[] = "0123456789ABCDEF";
      prefix += {'%', kHex[u >> 4], kHex[u & 15]};
    }
  }
  prefix += '-';
  auto images = doc.json.find("images");
  if (images == doc.json.end() || !images->is_array()) return;
  for (std::size_t i = 0; i < images->size() && i < doc.image_bytes.size(); ++i) {
    Json& image = (*images)[i];
    auto uri = image.find("uri");
    if (doc.image_bytes[i].empty() || uri == image.end() || !uri->is_string()) continue;
    const std::string& text = uri->get_ref<const std::string&>();
    if (is_data_uri(text)) continue;
    const std::size_t name = text.find_last_of("/\\") + 1;  // 0 when there is no folder
    if (text.compare(name, prefix.size(), prefix) == 0) continue;
    *uri = text.substr(0, name) + prefix + text.substr(name);
  }
}

}  // namespace anim::tools
