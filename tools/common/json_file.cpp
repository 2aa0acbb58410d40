// JSON side files for tool options.
#include "tools/common/json_file.h"

#include "tools/common/tool.h"

namespace anim::tools {

Result<Json> read_json_file(const std::string& path, const std::string& option) {
  auto bytes = read_option_file(path);
  if (!bytes) return make_error(ErrorCode::kIo, option + " " + path + ": " + bytes.error().message);
  try {
    return Json::parse(bytes->begin(), bytes->end());
  } catch (const Json::exception& e) {
    std::string what = e.what();
    if (const auto close = what.find("] "); !what.empty() && what.front() == '[' && close != std::string::npos)
      what = what.substr(close + 2);
    return make_error(ErrorCode::kUsage, option + " " + path + ": invalid JSON: " + what);
  }
}

}  // namespace anim::tools
