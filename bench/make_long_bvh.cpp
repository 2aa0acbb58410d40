// make-long-bvh: writes the import benchmark's take (docs/performance.md): a generated BVH of JOINTS
// joints (samples/bvh_sample.h's chain_take, centimetres, every joint ZXY, the root with positions)
// over FRAMES frames at FPS.  Usage: make-long-bvh FRAMES JOINTS FPS OUTPUT.bvh
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "samples/bvh_sample.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: make-long-bvh FRAMES JOINTS FPS OUTPUT.bvh\n");
    return 2;
  }
  const long frames = std::atol(argv[1]), joints = std::atol(argv[2]);
  const double fps = std::atof(argv[3]);
  if (frames < 1 || frames > 10000000 || joints < 6 || joints > 1000 || !(fps > 0)) {
    std::fprintf(stderr, "make-long-bvh: error: FRAMES 1..1e7, JOINTS 6..1000, FPS > 0\n");
    return 2;
  }
  const std::string text = anim::samples::write_bvh(
      anim::samples::chain_take(static_cast<std::size_t>(joints), static_cast<std::size_t>(frames), fps, 100.0));
  std::ofstream out(argv[4], std::ios::binary);
  out << text;
  if (!out.flush()) {
    std::fprintf(stderr, "make-long-bvh: error: %s: cannot write\n", argv[4]);
    return 3;
  }
  return 0;
}
