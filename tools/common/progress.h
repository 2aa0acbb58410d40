// Progress of long work on a terminal: "tool: LABEL 12/100" rewritten in place on stderr while stderr
// is a TTY (and not -q); nothing at all otherwise, so logs and pipes stay clean.
#pragma once

#include <cstddef>
#include <string>

#include "libanim/core/progress.h"

namespace anim::tools {

class ProgressLine {
 public:
  // `enabled` false (not a TTY, -q) makes every call a no-op.
  ProgressLine(std::string prefix, bool enabled) : prefix_(std::move(prefix)), enabled_(enabled) {}
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Shows "PREFIX done/total" when the shown percentage changes (and at the end).
  void update(std::size_t done, std::size_t total);
  // Clears the line, so that what follows on stderr starts at column 0.
  void finish();

 private:
  std::string prefix_;
  bool enabled_;
  bool shown_ = false;
  std::size_t last_per_mille_ = static_cast<std::size_t>(-1);
};

// Whether progress lines should be drawn: stderr is a terminal.
bool stderr_is_terminal();

}  // namespace anim::tools
