// Several inputs in one command (`tool [options] IN... -o DIR/`): each input runs in its own child
// process, at most `jobs` at a time, so that an input's run shares nothing with another's and the
// output bytes cannot depend on the number of jobs; what each child prints is replayed in input order.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace anim::tools {

struct BatchItem {
  std::string input;   // the input file
  std::string output;  // DIR/<its name>, or "-" (a text report on stdout)
};

struct BatchOptions {
  unsigned jobs = 1;            // processes at once (>= 1)
  bool fail_fast = false;       // start no new input once one has failed
  std::string progress_prefix;  // "tool: inputs" drawn on a terminal; empty: no progress line
  // What joins the items' stdout into one document (anim-info's JSON array): written before the
  // first item that wrote something, between two such items and after the last; nothing when no
  // item wrote anything (a failed item writes nothing). Empty: one after the other.
  std::string stdout_open, stdout_separator, stdout_close;
};

// Runs `run_one(item)` (which returns the item's exit code) for every item in a forked child; each
// child's stdout and stderr are captured and copied to ours in input order once it ends. Returns 0
// when all succeeded, else the exit code of the first failed item in input order; a summary line
// "TOOL: N of M inputs failed" is printed when any failed (and, with fail_fast, how many were skipped).
int run_batch(const std::vector<BatchItem>& items, const BatchOptions& options, const std::string& tool,
              const std::function<int(const BatchItem&)>& run_one);

// The number of processors this process may run on (sched_getaffinity), at least 1.
unsigned available_cores();

}  // namespace anim::tools
