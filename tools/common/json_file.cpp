// JSON side files for tool options.
#include "tools/common/json_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace anim::tools {

Result<Json> read_json_file(const std::string& path, const std::string& option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::kIo, option + " " + path + ": cannot read: " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    std::string what = e.what();
    if (const auto close = what.find("] "); !what.empty() && what.front() == '[' && close != std::string::npos)
      what = what.substr(close + 2);
    return make_error(ErrorCode::kUsage, option + " " + path + ": invalid JSON: " + what);
  }
}

}  // namespace anim::tools
