// Batches of inputs in child processes (see batch.h).
#include "tools/common/batch.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>

#include <sched.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tools/common/output_target.h"
#include "tools/common/progress.h"

namespace anim::tools {
namespace {

// What one finished child printed, and how it ended.
struct Finished {
  int code = 0;
  std::string out;
  std::string err;
};

// A file that holds what a child prints until the parent reads it back (memory-backed, no path).
int capture_file() {
  const int fd = ::memfd_create("anim-tools-batch", MFD_CLOEXEC);
  if (fd >= 0) return fd;
  std::FILE* f = std::tmpfile();  // older kernels: an unlinked temp file
  return f == nullptr ? -1 : ::dup(::fileno(f));
}

std::string read_back(int fd) {
  std::string text;
  char buffer[1 << 14];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

void copy_out(int fd, const std::string& text) {
  write_fully(fd, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// The items' stdout in input order, joined as BatchOptions says.
struct JoinedStdout {
  const BatchOptions& options;
  bool wrote = false;
  void write(const std::string& out) {
    if (out.empty()) return;
    copy_out(STDOUT_FILENO, wrote ? options.stdout_separator : options.stdout_open);
    copy_out(STDOUT_FILENO, out);
    wrote = true;
  }
  void close() const {
    if (wrote) copy_out(STDOUT_FILENO, options.stdout_close);
  }
};

struct Running {
  std::size_t item = 0;
  int out_fd = -1;
  int err_fd = -1;
};

}  // namespace

unsigned available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<unsigned>(n) : 1;
}

int run_batch(const std::vector<BatchItem>& items, const BatchOptions& options, const std::string& tool,
              const std::function<int(const BatchItem&)>& run_one) {
  ProgressLine progress(options.progress_prefix, !options.progress_prefix.empty());
  std::map<pid_t, Running> running;
  std::map<std::size_t, Finished> finished;  // ended, not yet replayed
  std::size_t next = 0;                      // the next item to start
  std::size_t replayed = 0;                  // items [0, replayed) have been copied out
  std::size_t done = 0, failed = 0;
  int first_code = 0;
  bool stop = false;
  std::fflush(nullptr);  // a child must not inherit (and print again) what our buffers hold
  JoinedStdout joined{options};
  const auto replay = [&] {
    for (auto it = finished.find(replayed); it != finished.end(); it = finished.find(replayed)) {
      if (!it->second.out.empty() || !it->second.err.empty()) progress.finish();
      joined.write(it->second.out);
      copy_out(STDERR_FILENO, it->second.err);
      if (it->second.code != 0 && first_code == 0) first_code = it->second.code;
      finished.erase(it);
      ++replayed;
    }
  };
  const auto end_one = [&](pid_t pid, int status) {
    const auto it = running.find(pid);
    if (it == running.end()) return;
    Finished f;
    f.code = WIFEXITED(status) ? WEXITSTATUS(status) : 5;
    f.out = read_back(it->second.out_fd);
    f.err = read_back(it->second.err_fd);
    if (!WIFEXITED(status))
      f.err += tool + ": error: " + items[it->second.item].input + ": internal error: the process ended by signal " +
               std::to_string(WTERMSIG(status)) + "\n";
    if (f.code != 0) {
      ++failed;
      if (options.fail_fast) stop = true;
    }
    finished[it->second.item] = std::move(f);
    running.erase(it);
    ++done;
  };

  while ((!stop && next < items.size()) || !running.empty()) {
    while (!stop && next < items.size() && running.size() < std::max(1u, options.jobs)) {
      Running r{next, capture_file(), capture_file()};
      const pid_t pid = (r.out_fd < 0 || r.err_fd < 0) ? -1 : ::fork();
      if (pid == 0) {
        ::dup2(r.out_fd, STDOUT_FILENO);
        ::dup2(r.err_fd, STDERR_FILENO);
        const int code = run_one(items[r.item]);
        std::fflush(nullptr);
        ::_exit(code);
      }
      if (pid < 0) {
        // No process (or capture file) to run it in: the item fails here, the batch goes on.
        Finished f{
            3,
            {},
            tool + ": error: " + items[next].input + ": cannot start a process for it: " + std::strerror(errno) + "\n"};
        if (r.out_fd >= 0) ::close(r.out_fd);
        if (r.err_fd >= 0) ::close(r.err_fd);
        finished[next] = std::move(f);
        ++failed;
        ++done;
        if (options.fail_fast) stop = true;
      } else {
        running[pid] = r;
      }
      ++next;
    }
    if (!running.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;
        break;  // no children left to wait for: cannot happen while `running` holds one
      }
      end_one(pid, status);
    }
    replay();
    progress.update(done, items.size());
  }
  // Only when waitpid failed with children still listed: what did finish, after the gap they leave.
  for (auto& [index, f] : finished) {
    joined.write(f.out);
    copy_out(STDERR_FILENO, f.err);
    if (f.code != 0 && first_code == 0) first_code = f.code;
  }
  joined.close();
  progress.finish();
  if (failed > 0) {
    std::string line = tool + ": " + std::to_string(failed) + " of " + std::to_string(items.size()) + " inputs failed";
    if (next < items.size()) line += " (--fail-fast: " + std::to_string(items.size() - next) + " not started)";
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  return first_code;
}

}  // namespace anim::tools
