// Pictures as plain data: an RGBA8 image, a depth buffer and a rectangle (a cell of a sheet).
// Invariants: rgba holds width * height * 4 bytes, rows top to bottom, pixels left to right; a depth
// buffer holds width * height floats for the image pixels from (x0, y0) on (a cell's worth, reused
// cell after cell), larger is nearer the camera, -infinity where nothing was drawn.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "libanim/core/result.h"

namespace anim::render {

// v in [0, 255] rounded half away from zero, as std::lround, without its call (per channel of every
// textured pixel): v + 0.5 is exact in double for any float v below 2^24, so truncating it rounds.
inline std::uint8_t round_to_byte(float v) {
  return static_cast<std::uint8_t>(static_cast<double>(v) + 0.5);  // NOLINT(bugprone-incorrect-roundings): exact, above
}

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba&) const = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  Image(int w, int h, Rgba fill);
  Rgba at(int x, int y) const {
    const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  void set(int x, int y, Rgba c) {
    std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    p[3] = c.a;
  }
};

struct DepthBuffer {
  int width = 0;
  int height = 0;
  int x0 = 0, y0 = 0;  // the image pixel of depth[0]
  std::vector<float> depth;

  DepthBuffer() = default;
  DepthBuffer(int w, int h, int x = 0, int y = 0)
      : width(w), height(h), x0(x), y0(y), depth(static_cast<std::size_t>(w) * h, kFar) {}
  // Empties the buffer and moves it to the image pixel (x, y).
  void reset(int x, int y) {
    x0 = x;
    y0 = y;
    std::fill(depth.begin(), depth.end(), kFar);
  }
  float& at(int x, int y) { return depth[static_cast<std::size_t>(y - y0) * width + (x - x0)]; }
  static constexpr float kFar = -std::numeric_limits<float>::infinity();
};

// A rectangle of an image that drawing is clipped to: pixels [x, x + width) x [y, y + height).
struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
};

// How large an image a decoder may allocate, checked from the file's header before any pixel is.
struct ImageBounds {
  std::size_t max_side = 0;
  std::size_t max_pixels = 0;
};

// kUnsupported for a width x height image past `bounds` (the message names `format` and both
// bounds), kBadInput for one without pixels.
Result<void> check_image_bounds(std::size_t width, std::size_t height, const ImageBounds& bounds, const char* format);

// Copies `src` (all of it) into `dst` with its top-left corner at (x, y), clipped to `dst`.
void blit(const Image& src, Image& dst, int x, int y);

}  // namespace anim::render
