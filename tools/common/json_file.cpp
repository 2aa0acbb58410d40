// JSON side files for tool options.
#include "tools/common/json_file.h"

#include "tools/common/tool.h"

namespace anim::tools {

Result<Json> read_json_file(const std::string& path, const std::string& option) {
  auto bytes = read_option_file(path);
  if (!bytes) return option_file_error(option, path, io_error(bytes.error().message));
  auto json = parse_json_text(*bytes);
  if (!json) return option_file_error(option, path, usage_error(json.error().message));
  return json;
}

}  // namespace anim::tools
