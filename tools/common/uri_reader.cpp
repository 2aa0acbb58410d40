// The URI policy on the file system: lexical containment first, then the canonical path (symlinks
// resolved) against the canonical roots, then the opened file's type and size.
#include "tools/common/uri_reader.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "libanim/core/limits.h"
#include "libanim/gltf/uri.h"

namespace anim::tools {
namespace {

namespace fs = std::filesystem;

constexpr const char* kWiden = "--allow-outside-uris DIR lets uris read files inside DIR";

// realpath(3) as a string; nullopt with errno set when some part of the path does not resolve.
std::optional<std::string> real_path(const std::string& path) {
  std::unique_ptr<char, decltype(&std::free)> resolved(::realpath(path.c_str(), nullptr), &std::free);
  if (!resolved) return std::nullopt;
  return std::string(resolved.get());
}

// The folder as an absolute, lexically normal path (the working folder for "").
std::string absolute_folder(const std::string& folder) {
  std::error_code ec;
  const fs::path abs = fs::absolute(folder.empty() ? fs::path(".") : fs::path(folder), ec);
  return lexically_normal_path((ec ? fs::path(folder) : abs).string());
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

// One root a uri may read inside: its lexical absolute path, and its canonical path once resolved.
struct Root {
  std::string lexical;
  std::optional<std::string> canonical;
  int resolve_errno = 0;
};

Root make_root(const std::string& folder) {
  Root root{absolute_folder(folder), real_path(folder.empty() ? "." : folder), 0};
  if (!root.canonical) root.resolve_errno = errno;
  return root;
}

// Reads the regular file `real` (already checked to lie inside a root); `shown` names it in messages.
Result<Bytes> read_regular(const std::string& real, const std::string& shown) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; O_NOFOLLOW: the checked path is final.
  const int fd = ::open(real.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return io_error("cannot read '" + shown + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int saved = errno;
    ::close(fd);
    return io_error("cannot read '" + shown + "': " + std::strerror(saved));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return bad_input_error("uri '" + shown + "' names " + kind_of(st.st_mode) +
                           ", not a regular file; only regular files are read");
  }
  const auto too_big = [&](unsigned long long size) {
    return bad_input_error("uri '" + shown + "' names a file of " + std::to_string(size) + " bytes, more than the " +
                           std::to_string(kMaxUriFileBytes) + " a uri may name");
  };
  if (static_cast<unsigned long long>(st.st_size) > kMaxUriFileBytes) {
    ::close(fd);
    return too_big(static_cast<unsigned long long>(st.st_size));
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  auto bytes = read_descriptor(fd, static_cast<std::size_t>(st.st_size), kMaxUriFileBytes, "uri '" + shown + "'");
  ::close(fd);
  return bytes;
}

}  // namespace

UriReader make_uri_reader(UriPolicy policy) {
  // Roots are resolved once, when the first uri needs them (an embedded GLB never asks).
  struct State {
    UriPolicy policy;
    bool resolved = false;
    Root asset;
    std::vector<Root> trusted;
  };
  auto state = std::make_shared<State>();
  state->policy = std::move(policy);
  return [state](const std::string& path) -> Result<Bytes> {
    if (!state->resolved) {
      state->asset = make_root(state->policy.asset_folder);
      for (const auto& dir : state->policy.trusted_roots) state->trusted.push_back(make_root(dir));
      state->resolved = true;
    }
    const bool absolute = !path.empty() && path.front() == '/';
    // An absolute uri is not portable and names no place in the asset: only a trusted root admits it.
    std::vector<const Root*> roots;
    if (!absolute) roots.push_back(&state->asset);
    for (const Root& r : state->trusted) roots.push_back(&r);

    const std::string lexical = join_path(state->asset.lexical, path);
    bool inside = false;
    for (const Root* r : roots) inside = inside || path_is_inside(lexical, r->lexical);
    if (!inside) {
      if (absolute)
        return bad_input_error("uri names the absolute path '" + path + "', outside the asset's folder; " + kWiden);
      return bad_input_error("uri '" + path + "' leaves the asset's folder; " + kWiden);
    }
    if (!absolute && !state->asset.canonical)
      return io_error("cannot read '" + path + "': the asset's folder '" + state->asset.lexical +
                      "' cannot be resolved: " + std::strerror(state->asset.resolve_errno));
    // The kernel resolves ".." after symlinks, so the canonical path comes from the path as given.
    const std::string given =
        absolute ? path
                 : (fs::path(state->policy.asset_folder.empty() ? "." : state->policy.asset_folder) / path).string();
    const auto real = real_path(given);
    if (!real) return io_error("cannot read '" + path + "' (resolved to '" + lexical + "'): " + std::strerror(errno));
    inside = false;
    for (const Root* r : roots) inside = inside || (r->canonical && path_is_inside(*real, *r->canonical));
    if (!inside)
      return bad_input_error("uri '" + path + "' leads through a symlink out of the asset's folder (to '" + *real +
                             "'); " + kWiden);
    return read_regular(*real, path);
  };
}

Result<Bytes> read_descriptor(int fd, std::size_t size_hint, std::size_t max_bytes, const std::string& shown) {
  // One byte past the hint notices a file that grew; never more than one byte past the limit.
  Bytes bytes(std::min(size_hint, max_bytes) + 1);
  std::size_t used = 0;
  while (true) {
    const ssize_t n = ::read(fd, bytes.data() + used, bytes.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return io_error("cannot read " + shown + ": " + std::strerror(errno));
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
    if (used > max_bytes) return bad_input_error(shown + " holds more than " + std::to_string(max_bytes) + " bytes");
    if (used == bytes.size()) bytes.resize(bytes.size() > max_bytes / 2 ? max_bytes + 1 : bytes.size() * 2);
  }
  bytes.resize(used);
  return bytes;
}

}  // namespace anim::tools
