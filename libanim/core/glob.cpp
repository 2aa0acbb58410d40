// Glob matching through POSIX fnmatch, so patterns mean what they mean in a shell.
#include "libanim/core/glob.h"

#include <fnmatch.h>

namespace anim {

bool glob_match(const std::string& pattern, const std::string& text) {
  return ::fnmatch(pattern.c_str(), text.c_str(), 0) == 0;
}

}  // namespace anim
