// Reading a JSON side file named by an option (--spec, --limits, ...), with errors that name it.
#pragma once

#include <string>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim::tools {

// The parsed JSON of `path`. kIo when it cannot be read, kUsage when it is not valid JSON; the
// message starts with the file name and `option`.
Result<Json> read_json_file(const std::string& path, const std::string& option);

}  // namespace anim::tools
