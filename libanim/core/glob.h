// Shell-style glob matching of joint and node names (*, ?, [abc]), shared by every tool option
// that takes a JOINT pattern.
#pragma once

#include <string>

namespace anim {

bool glob_match(const std::string& pattern, const std::string& text);

}  // namespace anim
