// Images, depth buffers and copying one image into another.
#include "libanim/render/image.h"

#include <algorithm>
#include <cstring>

namespace anim::render {

Image::Image(int w, int h, Rgba fill) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4) {
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = fill.r;
    rgba[i + 1] = fill.g;
    rgba[i + 2] = fill.b;
    rgba[i + 3] = fill.a;
  }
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
