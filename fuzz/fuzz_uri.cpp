// libFuzzer target: the URI helpers of libanim/gltf/uri.h on arbitrary text, with round-trip checks
// (base64 and data URIs decode to what was encoded; a uri's file path never holds a NUL).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "libanim/gltf/uri.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace anim;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::span<const std::uint8_t> bytes(data, size);

  auto path = uri_file_path(text);
  if (path && path->find('\0') != std::string::npos) fuzz::fail("uri_file_path kept a NUL byte");
  if (path && path->empty()) fuzz::fail("uri_file_path returned an empty path");
  const std::string decoded = percent_decode(text);
  if (text.find('%') == std::string_view::npos && decoded != text)
    fuzz::fail("percent_decode changed text without '%'");
  (void)base64_decode(text);
  (void)decode_data_uri(text);
  (void)data_uri_mime(text);
  (void)is_data_uri(text);
  (void)is_relative_uri(text);
  (void)is_remote_uri(text);
  (void)image_mime(bytes, text);

  const auto back = base64_decode(base64_encode(bytes));
  if (!back || !std::equal(back->begin(), back->end(), bytes.begin(), bytes.end()))
    fuzz::fail("base64 round trip differs");
  const std::string mime = size > 0 && data[0] < 128 ? "image/png" : "application/octet-stream";
  const auto payload = decode_data_uri(make_data_uri(mime, bytes));
  if (!payload || !std::equal(payload->begin(), payload->end(), bytes.begin(), bytes.end()))
    fuzz::fail("data URI round trip differs");
  return 0;
}
