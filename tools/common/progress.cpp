// Progress lines on a terminal (see progress.h).
#include "tools/common/progress.h"

#include <cstdio>
#include <string>

#include <unistd.h>

namespace anim::tools {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void ProgressLine::update(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  const std::size_t per_mille = done >= total ? 1000 : done * 1000 / total;
  if (per_mille / 10 == last_per_mille_ / 10 && done < total) return;  // redraw per whole percent
  last_per_mille_ = per_mille;
  std::fprintf(stderr, "\r%s %zu/%zu (%zu%%)\033[K", prefix_.c_str(), done, total, per_mille / 10);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::finish() {
  if (!shown_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace anim::tools
