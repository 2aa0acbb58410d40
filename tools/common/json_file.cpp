// JSON side files for tool options.
#include "tools/common/json_file.h"

#include "tools/common/tool.h"

namespace anim::tools {

Result<Json> read_json_file(const std::string& path, const std::string& option) {
  auto bytes = read_option_file(path);
  if (!bytes) return make_error(ErrorCode::kIo, option + " " + path + ": " + bytes.error().message);
  auto json = parse_json_text(*bytes);
  if (!json) return make_error(ErrorCode::kUsage, option + " " + path + ": " + json.error().message);
  return json;
}

}  // namespace anim::tools
