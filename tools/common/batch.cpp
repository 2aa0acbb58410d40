// Batches of inputs in child processes (see batch.h).
#include "tools/common/batch.h"

#include <algorithm>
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

namespace {

// One batch in flight: children started in input order, up to `jobs` at a time; what each printed
// is copied out in input order as soon as every earlier input has been copied out.
class BatchRun {
 public:
  BatchRun(const std::vector<BatchItem>& items, const BatchOptions& options, const std::string& tool,
           const std::function<int(const BatchItem&)>& run_one)
      : items_(items),
        options_(options),
        tool_(tool),
        run_one_(run_one),
        progress_(options.progress_prefix, !options.progress_prefix.empty()),
        joined_{options} {}

  int run() {
    std::fflush(nullptr);  // a child must not inherit (and print again) what our buffers hold
    while ((!stop_ && next_ < items_.size()) || !running_.empty()) {
      while (!stop_ && next_ < items_.size() && running_.size() < std::max(1u, options_.jobs)) start_next();
      if (!running_.empty()) {
        int status = 0;
        const pid_t pid = ::waitpid(-1, &status, 0);
        if (pid < 0) {
          if (errno == EINTR) continue;
          break;  // no children left to wait for: cannot happen while `running_` holds one
        }
        end_one(pid, status);
      }
      replay();
      progress_.update(done_, items_.size());
    }
    return finish();
  }

 private:
  void start_next() {
    Running r{next_, capture_file(), capture_file()};
    const pid_t pid = (r.out_fd < 0 || r.err_fd < 0) ? -1 : ::fork();
    if (pid == 0) {
      ::dup2(r.out_fd, STDOUT_FILENO);
      ::dup2(r.err_fd, STDERR_FILENO);
      const int code = run_one_(items_[r.item]);
      std::fflush(nullptr);
      ::_exit(code);
    }
    if (pid < 0) {
      // No process (or capture file) to run it in: the item fails here, the batch goes on.
      const std::string why = std::strerror(errno);
      if (r.out_fd >= 0) ::close(r.out_fd);
      if (r.err_fd >= 0) ::close(r.err_fd);
      record(next_,
             Finished{
                 3, {}, tool_ + ": error: " + items_[next_].input + ": cannot start a process for it: " + why + "\n"});
    } else {
      running_[pid] = r;
    }
    ++next_;
  }

  void end_one(pid_t pid, int status) {
    const auto it = running_.find(pid);
    if (it == running_.end()) return;
    Finished f;
    f.code = WIFEXITED(status) ? WEXITSTATUS(status) : 5;
    f.out = read_back(it->second.out_fd);
    f.err = read_back(it->second.err_fd);
    if (!WIFEXITED(status))
      f.err += tool_ + ": error: " + items_[it->second.item].input + ": internal error: the process ended by signal " +
               std::to_string(WTERMSIG(status)) + "\n";
    const std::size_t item = it->second.item;
    running_.erase(it);
    record(item, std::move(f));
  }

  void record(std::size_t item, Finished f) {
    if (f.code != 0) {
      ++failed_;
      if (options_.fail_fast) stop_ = true;
    }
    finished_[item] = std::move(f);
    ++done_;
  }

  void copy_out_one(const Finished& f) {
    joined_.write(f.out);
    copy_out(STDERR_FILENO, f.err);
    if (f.code != 0 && first_code_ == 0) first_code_ = f.code;
  }

  void replay() {
    for (auto it = finished_.find(replayed_); it != finished_.end(); it = finished_.find(replayed_)) {
      if (!it->second.out.empty() || !it->second.err.empty()) progress_.finish();
      copy_out_one(it->second);
      finished_.erase(it);
      ++replayed_;
    }
  }

  int finish() {
    // Only when waitpid failed with children still listed: what did finish, after the gap they leave.
    for (const auto& [index, f] : finished_) copy_out_one(f);
    joined_.close();
    progress_.finish();
    if (failed_ > 0) {
      std::string line =
          tool_ + ": " + std::to_string(failed_) + " of " + std::to_string(items_.size()) + " inputs failed";
      if (next_ < items_.size()) line += " (--fail-fast: " + std::to_string(items_.size() - next_) + " not started)";
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    return first_code_;
  }

  const std::vector<BatchItem>& items_;
  const BatchOptions& options_;
  const std::string& tool_;
  const std::function<int(const BatchItem&)>& run_one_;
  ProgressLine progress_;
  JoinedStdout joined_;
  std::map<pid_t, Running> running_;
  std::map<std::size_t, Finished> finished_;  // ended, not yet replayed
  std::size_t next_ = 0;                      // the next item to start
  std::size_t replayed_ = 0;                  // items [0, replayed_) have been copied out
  std::size_t done_ = 0;
  std::size_t failed_ = 0;
  int first_code_ = 0;
  bool stop_ = false;
};

}  // namespace

int run_batch(const std::vector<BatchItem>& items, const BatchOptions& options, const std::string& tool,
              const std::function<int(const BatchItem&)>& run_one) {
  return BatchRun(items, options, tool, run_one).run();
}

}  // namespace anim::tools
