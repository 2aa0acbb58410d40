// Images, depth buffers and copying one image into another.
#include "libanim/render/image.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace anim::render {

Image::Image(int w, int h, Rgba fill) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4) {
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = fill.r;
    rgba[i + 1] = fill.g;
    rgba[i + 2] = fill.b;
    rgba[i + 3] = fill.a;
  }
}

Result<void> check_image_bounds(std::size_t width, std::size_t height, const ImageBounds& bounds, const char* format) {
  if (width == 0 || height == 0) return bad_input_error(std::string("a ") + format + " image without pixels");
  // Each side first, so that the product cannot overflow.
  if (width > bounds.max_side || height > bounds.max_side || width * height > bounds.max_pixels)
    return unsupported_error(std::string("a ") + format + " image of " + std::to_string(width) + "x" +
                             std::to_string(height) + " pixels, more than the " + std::to_string(bounds.max_side) +
                             " a side and " + std::to_string(bounds.max_pixels) + " in all that a texture may have");
  return {};
}

void blit(const Image& src, Image& dst, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(dst.width, x + src.width);
  if (x0 >= x1) return;
  for (int row = std::max(0, y); row < std::min(dst.height, y + src.height); ++row)
    std::memcpy(&dst.rgba[(static_cast<std::size_t>(row) * dst.width + x0) * 4],
                &src.rgba[(static_cast<std::size_t>(row - y) * src.width + (x0 - x)) * 4],
                static_cast<std::size_t>(x1 - x0) * 4);
}

}  // namespace anim::render
