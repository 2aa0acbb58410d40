// Several inputs in one command (`tool [options] IN... -o DIR/`): `jobs` worker processes, forked
// once, each run the next input as it finishes the one before (its memory freed between inputs, so
// a worker's later inputs start on pages already faulted in); what each input prints is captured and
// replayed in input order. An input's run leaves nothing behind for the next (the tools' run
// functions start from the flags each time), so output bytes do not depend on `jobs`.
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
  unsigned jobs = 1;            // worker processes (>= 1)
  bool fail_fast = false;       // start no new input once one has failed
  std::string progress_prefix;  // "tool: inputs" drawn on a terminal; empty: no progress line
  // What joins the items' stdout into one document (anim-info's JSON array): written before the
  // first item that wrote something, between two such items and after the last; nothing when no
  // item wrote anything (a failed item writes nothing). Empty: one after the other.
  std::string stdout_open, stdout_separator, stdout_close;
};

// Runs `run_one(item)` (which returns the item's exit code) for every item in one of the workers;
// each item's stdout and stderr are captured and copied to ours in input order once it ends. A
// worker that dies inside an item (a signal) fails that item with an internal error line and is
// replaced. Returns 0
// when all succeeded, else the exit code of the first failed item in input order; a summary line
// "TOOL: N of M inputs failed" is printed when any failed (and, with fail_fast, how many were skipped).
int run_batch(const std::vector<BatchItem>& items, const BatchOptions& options, const std::string& tool,
              const std::function<int(const BatchItem&)>& run_one);

// The number of processors this process may run on (sched_getaffinity), at least 1.
unsigned available_cores();

}  // namespace anim::tools
