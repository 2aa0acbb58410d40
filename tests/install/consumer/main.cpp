// Uses the installed libanim headers and library: parses a glTF given on the command line and
// prints its animation count and the first animation's duration.
#include <cstdio>
#include <fstream>
#include <iterator>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/document.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  std::ifstream in(argv[1], std::ios::binary);
  const anim::Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto doc = anim::parse_document(bytes, [](const std::string&) -> anim::Result<anim::Bytes> {
    return anim::make_error(anim::ErrorCode::kIo, "no side files in this check");
  });
  if (!doc) return 1;
  auto clip = anim::read_clip(*doc, 0);
  if (!clip) return 1;
  std::printf("%zu %.3f\n", anim::count_of(doc->json, "animations"), clip->duration_s());
  return 0;
}
