// Batches of inputs in a pool of worker processes (see batch.h).
#include "tools/common/batch.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>

#include <fcntl.h>
#include <malloc.h>
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tools/common/output_target.h"
#include "tools/common/progress.h"

namespace anim::tools {
namespace {

// What one finished input printed, and how it ended.
struct Finished {
  int code = 0;
  std::string out;
  std::string err;
};

// A file that holds what a worker prints until the parent reads it back (memory-backed, no path).
int capture_file() {
  const int fd = ::memfd_create("anim-tools-batch", MFD_CLOEXEC);
  if (fd >= 0) return fd;
  std::FILE* f = std::tmpfile();  // older kernels: an unlinked temp file
  return f == nullptr ? -1 : ::fcntl(::fileno(f), F_DUPFD_CLOEXEC, 3);
}

// The whole of a capture file, read from its start (the worker's file offset is left alone).
std::string read_back(int fd) {
  std::string text;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 14];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    at += n;
  }
  return text;
}

void copy_out(int fd, const std::string& text) {
  write_fully(fd, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// Reads or writes exactly `size` bytes; false at end of file or on an error.
bool read_exactly(int fd, void* data, std::size_t size) {
  auto* at = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, at, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool write_exactly(int fd, const void* data, std::size_t size) {
  return write_fully(fd, static_cast<const std::uint8_t*>(data), size);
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

// Free memory a worker keeps between inputs before it hands pages back to the system: below this,
// the next input reuses the pages already faulted in; above it (a large input went before), the
// heap is trimmed so that a batch holds no more than one input's memory.
// (The tools start with 30 MiB of free heap: large_allocations.h's reserve_heap.)
constexpr std::size_t kKeptFreeBytes = std::size_t{128} << 20;

void release_memory() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33)
  if (::mallinfo2().fordblks > kKeptFreeBytes) ::malloc_trim(kKeptFreeBytes);
#else
  ::malloc_trim(kKeptFreeBytes);
#endif
}

// One worker process: it reads the index of its next input from `command`, runs it with stdout and
// stderr going to its two capture files (emptied first) and answers with the exit code on `result`.
// End of file on `command` ends it.
struct Worker {
  pid_t pid = -1;
  int command = -1;  // parent -> worker: the next item's index (std::uint64_t)
  int result = -1;   // worker -> parent: the item's exit code (std::int32_t)
  int out = -1;
  int err = -1;
  std::optional<std::size_t> item;  // the input it runs now
};

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

void close_worker(Worker& w) {
  close_fd(w.command);
  close_fd(w.result);
  close_fd(w.out);
  close_fd(w.err);
}

[[noreturn]] void worker_loop(int command, int result, int out, int err, const std::vector<BatchItem>& items,
                              const std::function<int(const BatchItem&)>& run_one) {
  ::dup2(out, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  for (std::uint64_t index = 0; read_exactly(command, &index, sizeof index);) {
    ::ftruncate(out, 0);
    ::ftruncate(err, 0);
    ::lseek(out, 0, SEEK_SET);
    ::lseek(err, 0, SEEK_SET);
    const std::int32_t code = index < items.size() ? run_one(items[index]) : 5;
    std::fflush(nullptr);
    release_memory();
    if (!write_exactly(result, &code, sizeof code)) break;
  }
  ::_exit(0);
}

}  // namespace

unsigned available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<unsigned>(n) : 1;
}

namespace {

// One batch in flight: `jobs` workers, each given the next input in input order as it finishes the
// one before; what each input printed is copied out in input order as soon as every earlier input
// has been copied out. A worker that dies (a signal, an exit inside an input) fails its input and
// is replaced.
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
    std::fflush(nullptr);  // a worker must not inherit (and print again) what our buffers hold
    const std::size_t jobs = std::min<std::size_t>(std::max(1u, options_.jobs), items_.size());
    workers_.resize(jobs);
    for (Worker& w : workers_) {
      if (!more() || !start(w)) break;
      give_next(w);
    }
    if (busy() == 0) fail_unstarted();
    while (busy() > 0) {
      wait_for_results();
      replay();
      progress_.update(done_, items_.size());
    }
    for (Worker& w : workers_) stop(w);
    replay();
    return finish();
  }

 private:
  bool more() const { return !stop_ && next_ < items_.size(); }

  std::size_t busy() const {
    return static_cast<std::size_t>(
        std::count_if(workers_.begin(), workers_.end(), [](const Worker& w) { return w.item.has_value(); }));
  }

  // Forks a worker with its pipes and capture files; false (errno set) when it cannot.
  bool start(Worker& w) {
    int command[2] = {-1, -1}, result[2] = {-1, -1};
    w.out = capture_file();
    w.err = capture_file();
    const bool made = w.out >= 0 && w.err >= 0 && ::pipe2(command, O_CLOEXEC) == 0 && ::pipe2(result, O_CLOEXEC) == 0;
    const pid_t pid = made ? ::fork() : -1;
    if (pid == 0) {
      for (Worker& other : workers_)
        if (&other != &w) close_worker(other);  // so that each worker sees the end of its own pipe
      ::close(command[1]);
      ::close(result[0]);
      worker_loop(command[0], result[1], w.out, w.err, items_, run_one_);
    }
    const int saved = errno;
    for (int fd : {command[0], result[1]})
      if (fd >= 0) ::close(fd);
    w.command = command[1];
    w.result = result[0];
    if (pid < 0) close_worker(w);
    w.pid = pid;
    errno = saved;
    return pid > 0;
  }

  void give_next(Worker& w) {
    const std::uint64_t index = next_++;
    w.item = index;
    if (!write_exactly(w.command, &index, sizeof index)) lost(w);
  }

  // No worker could be started: every input fails with why, as one that could not run.
  void fail_unstarted() {
    const std::string why = std::strerror(errno);
    for (; more(); ++next_)
      record(next_,
             Finished{
                 3, {}, tool_ + ": error: " + items_[next_].input + ": cannot start a process for it: " + why + "\n"});
  }

  void wait_for_results() {
    std::vector<pollfd> fds;
    std::vector<Worker*> polled;
    for (Worker& w : workers_)
      if (w.item) {
        fds.push_back({w.result, POLLIN, 0});
        polled.push_back(&w);
      }
    if (::poll(fds.data(), fds.size(), -1) < 0) return;  // EINTR: the caller polls again
    for (std::size_t i = 0; i < fds.size(); ++i)
      if (fds[i].revents != 0) collect(*polled[i]);
  }

  void collect(Worker& w) {
    std::int32_t code = 0;
    if (!read_exactly(w.result, &code, sizeof code)) return lost(w);
    const std::size_t item = *w.item;
    w.item.reset();
    record(item, Finished{code, read_back(w.out), read_back(w.err)});
    if (more()) give_next(w);
  }

  // The worker ended while it ran an input: that input failed (its exit status, or the signal), and
  // a new worker takes the inputs left.
  void lost(Worker& w) {
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    Finished f{WIFEXITED(status) ? WEXITSTATUS(status) : 5, read_back(w.out), read_back(w.err)};
    if (f.code == 0) f.code = 5;  // it ended without answering
    if (WIFSIGNALED(status))
      f.err += tool_ + ": error: " + items_[*w.item].input + ": internal error: the process ended by signal " +
               std::to_string(WTERMSIG(status)) + "\n";
    const std::size_t item = *w.item;
    w.item.reset();
    w.pid = -1;
    close_worker(w);
    record(item, std::move(f));
    if (more() && start(w)) give_next(w);
  }

  void stop(Worker& w) {
    if (w.pid <= 0) return;
    close_fd(w.command);  // end of its pipe: the worker exits
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    close_worker(w);
    w.pid = -1;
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
    // Only when an input never ran to an end (cannot happen once every worker is stopped): what did
    // finish, after the gap it leaves.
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
  std::vector<Worker> workers_;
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
