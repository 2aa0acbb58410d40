// libFuzzer target: parse_document on GLB or JSON bytes (both overloads), uris answered by the
// header's UriReader mode.
#include <cstdint>

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace anim;
  const fuzz::Input in = fuzz::split_input(data, size);
  const UriReader reader = fuzz::uri_reader(in.header[0]);
  if (in.header[1] & 1) {
    auto doc = parse_document(Bytes(in.document.begin(), in.document.end()), reader);
    (void)doc;
  } else {
    auto doc = parse_document(in.document, reader);
    (void)doc;
  }
  return 0;
}
