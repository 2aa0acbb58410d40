// Tests for run_batch (tools/common/batch.cpp): a pool of `jobs` workers, each input's output copied
// out in input order, a worker that dies failing only its input, --fail-fast.
#include "tools/common/batch.h"

#include <csignal>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

namespace anim::tools {
namespace {

struct Captured {
  int code = -1;
  std::string out;
  std::string err;
};

std::string read_all(int fd) {
  std::string text;
  char buffer[4096];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  return text;
}

// Runs a batch of `count` items ("in-0" ...) with our stdout and stderr captured.
Captured run_captured(std::size_t count, const BatchOptions& options, const std::function<int(const BatchItem&)>& one) {
  std::vector<BatchItem> items;
  for (std::size_t i = 0; i < count; ++i) items.push_back({"in-" + std::to_string(i), "-"});
  std::fflush(nullptr);
  const int out = ::memfd_create("out", 0), err = ::memfd_create("err", 0);
  const int saved_out = ::dup(STDOUT_FILENO), saved_err = ::dup(STDERR_FILENO);
  ::dup2(out, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  Captured c;
  c.code = run_batch(items, options, "tool", one);
  std::fflush(nullptr);
  ::dup2(saved_out, STDOUT_FILENO);
  ::dup2(saved_err, STDERR_FILENO);
  ::close(saved_out);
  ::close(saved_err);
  c.out = read_all(out);
  c.err = read_all(err);
  return c;
}

int index_of(const BatchItem& item) { return std::stoi(item.input.substr(3)); }

BatchOptions jobs(unsigned n) {
  BatchOptions options;
  options.jobs = n;
  return options;
}

TEST(RunBatch, WorkersAreReusedAndOutputComesInInputOrder) {
  // Later inputs finish first (earlier ones sleep longer), yet their lines come in input order; the
  // pids printed show that 8 inputs ran in 2 processes, none of them this one.
  const Captured c = run_captured(8, jobs(2), [](const BatchItem& item) {
    ::usleep(static_cast<useconds_t>((8 - index_of(item)) * 2000));
    std::printf("%d %d\n", index_of(item), static_cast<int>(::getpid()));
    std::fprintf(stderr, "err %d\n", index_of(item));
    return 0;
  });
  EXPECT_EQ(c.code, 0);
  EXPECT_EQ(c.err, "err 0\nerr 1\nerr 2\nerr 3\nerr 4\nerr 5\nerr 6\nerr 7\n");
  std::set<int> pids;
  int expected = 0;
  for (std::size_t at = 0; at < c.out.size();) {
    int index = -1, pid = -1;
    ASSERT_EQ(std::sscanf(c.out.c_str() + at, "%d %d", &index, &pid), 2) << c.out;
    EXPECT_EQ(index, expected++);
    pids.insert(pid);
    at = c.out.find('\n', at) + 1;
  }
  EXPECT_EQ(expected, 8);
  EXPECT_EQ(pids.size(), 2u);
  EXPECT_EQ(pids.count(static_cast<int>(::getpid())), 0u);
}

TEST(RunBatch, WhatAnInputPrintsIsNotPrintedAgainWithTheNext) {
  // One worker runs all three: each input's capture starts empty, even after a longer one.
  const Captured c = run_captured(3, jobs(1), [](const BatchItem& item) {
    std::printf("%s\n", index_of(item) == 0 ? "a much longer first line" : item.input.c_str());
    return 0;
  });
  EXPECT_EQ(c.out, "a much longer first line\nin-1\nin-2\n");
}

TEST(RunBatch, AFailingInputInTheMiddleKeepsTheOrderAndTheFirstCode) {
  const auto one = [](const BatchItem& item) {
    const int i = index_of(item);
    std::fprintf(stderr, "%s: %s\n", item.input.c_str(), i == 2 || i == 4 ? "error" : "ok");
    return i == 2 ? 3 : i == 4 ? 1 : 0;
  };
  const Captured one_job = run_captured(6, jobs(1), one);
  const Captured two_jobs = run_captured(6, jobs(2), one);
  EXPECT_EQ(one_job.code, 3);  // the first failure in input order
  EXPECT_EQ(one_job.err,
            "in-0: ok\nin-1: ok\nin-2: error\nin-3: ok\nin-4: error\nin-5: ok\ntool: 2 of 6 inputs failed\n");
  EXPECT_EQ(two_jobs.code, one_job.code);
  EXPECT_EQ(two_jobs.err, one_job.err);
}

TEST(RunBatch, AWorkerKilledInAnInputFailsThatInputOnlyAndIsReplaced) {
  const Captured c = run_captured(5, jobs(1), [](const BatchItem& item) {
    std::fprintf(stderr, "%s started\n", item.input.c_str());
    std::fflush(stderr);
    if (index_of(item) == 1) ::raise(SIGKILL);
    return 0;
  });
  EXPECT_EQ(c.code, 5);
  EXPECT_EQ(c.err,
            "in-0 started\nin-1 started\ntool: error: in-1: internal error: the process ended by signal 9\n"
            "in-2 started\nin-3 started\nin-4 started\ntool: 1 of 5 inputs failed\n");
}

TEST(RunBatch, FailFastStartsNoFurtherInput) {
  BatchOptions options = jobs(1);
  options.fail_fast = true;
  const Captured c = run_captured(4, options, [](const BatchItem& item) {
    std::fprintf(stderr, "%s\n", item.input.c_str());
    return index_of(item) == 1 ? 2 : 0;
  });
  EXPECT_EQ(c.code, 2);
  EXPECT_EQ(c.err, "in-0\nin-1\ntool: 1 of 4 inputs failed (--fail-fast: 2 not started)\n");
}

TEST(RunBatch, ReportsAreJoinedOnStdout) {
  BatchOptions options = jobs(2);
  options.stdout_open = "[";
  options.stdout_separator = ",";
  options.stdout_close = "]\n";
  const Captured c = run_captured(4, options, [](const BatchItem& item) {
    if (index_of(item) != 2) std::printf("%d", index_of(item));  // a failed input writes nothing
    return index_of(item) == 2 ? 1 : 0;
  });
  EXPECT_EQ(c.out, "[0,1,3]\n");
}

}  // namespace
}  // namespace anim::tools
