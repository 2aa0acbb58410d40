// libFuzzer target: write_document of whatever parses, in every FileFormat, and the output read back.
#include <cstdint>

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace anim;
  const fuzz::Input in = fuzz::split_input(data, size);
  auto doc = parse_document(in.document, fuzz::uri_reader(in.header[0]));
  if (!doc) return 0;
  for (FileFormat format : {FileFormat::kGltf, FileFormat::kEmbedded}) {
    Document copy = *doc;
    fuzz::write_and_reread(std::move(copy), format, "write");
  }
  fuzz::write_and_reread(std::move(*doc), FileFormat::kGlb, "write");
  return 0;
}
