// libFuzzer target: the fast JSON reader and writer (libanim/gltf/json_text.h) against nlohmann on
// arbitrary text: the reader answers only where nlohmann answers the same DOM, and the writer gives
// dump's bytes for whatever nlohmann read.
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz/fuzz_input.h"
#include "libanim/gltf/json_text.h"
#include "libanim/gltf/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace anim;
  const std::span<const std::uint8_t> text(data, size);
  const std::optional<Json> fast = read_json_fast(text);
  std::optional<Json> slow;
  if (check_json_depth(text)) {  // nlohmann recurses per level: only texts the depth check lets through
    try {
      slow = Json::parse(text.begin(), text.end());
    } catch (const Json::exception&) {
    }
  } else if (fast) {
    fuzz::fail("the fast reader took a text nesting deeper than kMaxJsonDepth");
  }
  if (fast && !slow) fuzz::fail("the fast reader took a text nlohmann refuses");
  if (fast && !identical_json(*fast, *slow)) fuzz::fail("the fast reader built a different DOM");
  if (slow) {
    for (const int indent : {-1, 2}) {
      std::optional<std::string> mine, theirs;
      try {
        mine = json_text(*slow, indent);
      } catch (const Json::exception&) {
      }
      try {
        theirs = slow->dump(indent);
      } catch (const Json::exception&) {
      }
      if (mine != theirs) fuzz::fail("json_text differs from dump");
    }
  }
  return 0;
}
