// Baseline for docs/performance.md: a plain tinygltf (Debian's libtinygltf) load and write of a .glb,
// images passed through as bytes, so whole-process timings can be compared with anim-tools.
#include <cstdio>
#include <string>

#include <tiny_gltf.h>

namespace {

bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

bool write_image_as_is(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: tinygltf-roundtrip IN.glb OUT.glb\n");
    return 2;
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);
  loader.SetImageWriter(write_image_as_is, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, argv[1])) {
    std::fprintf(stderr, "tinygltf: %s\n", err.c_str());
    return 1;
  }
  if (!loader.WriteGltfSceneToFile(&model, argv[2], /*embedImages=*/true, /*embedBuffers=*/true,
                                   /*prettyPrint=*/false, /*writeBinary=*/true)) {
    std::fprintf(stderr, "tinygltf: write failed\n");
    return 1;
  }
  return 0;
}
