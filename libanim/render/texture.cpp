// Texture mip levels, wrapping, nearest and bilinear sampling, sRGB conversions.
#include "libanim/render/texture.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace anim::render {
namespace {

Image half_of(const Image& src) {
  const int w = std::max(1, src.width / 2), h = std::max(1, src.height / 2);
  Image out(w, h, Rgba{});
  for (int y = 0; y < h; ++y) {
    const int y0 = std::min(2 * y, src.height - 1), y1 = std::min(2 * y + 1, src.height - 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::min(2 * x, src.width - 1), x1 = std::min(2 * x + 1, src.width - 1);
      const Rgba a = src.at(x0, y0), b = src.at(x1, y0), c = src.at(x0, y1), d = src.at(x1, y1);
      auto mean = [](int p, int q, int r, int s) { return static_cast<std::uint8_t>((p + q + r + s + 2) / 4); };
      out.set(x, y,
              {mean(a.r, b.r, c.r, d.r), mean(a.g, b.g, c.g, d.g), mean(a.b, b.b, c.b, d.b), mean(a.a, b.a, c.a, d.a)});
    }
  }
  return out;
}

int wrap_index(int i, int n, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::kClampToEdge:
      return std::clamp(i, 0, n - 1);
    case TextureWrap::kMirroredRepeat: {
      int m = i % (2 * n);
      if (m < 0) m += 2 * n;
      return m < n ? m : 2 * n - 1 - m;
    }
    case TextureWrap::kRepeat:
      break;
  }
  const int m = i % n;
  return m < 0 ? m + n : m;
}

// The coordinate brought near [0, 1] (one period of its wrap, or clamped) so that texel indices stay
// small whatever the input holds.
float reduce(float u, TextureWrap wrap) {
  if (!std::isfinite(u)) return 0;
  switch (wrap) {
    case TextureWrap::kClampToEdge:
      return std::clamp(u, -1.0f, 2.0f);
    case TextureWrap::kMirroredRepeat:
      return u - 2.0f * std::floor(0.5f * u);
    case TextureWrap::kRepeat:
      break;
  }
  return u - std::floor(u);
}

}  // namespace

Texture make_texture(Image image, const TextureSampler& sampler) {
  Texture t;
  t.sampler = sampler;
  t.levels.push_back(std::move(image));
  while (sampler.mipmaps && (t.levels.back().width > 1 || t.levels.back().height > 1))
    t.levels.push_back(half_of(t.levels.back()));
  return t;
}

TextureRead texture_read(const Texture& texture, float texel_area, float pixel_area) {
  TextureRead read{&texture.levels.front(), texture.sampler.wrap_s, texture.sampler.wrap_t, texture.sampler.mag};
  const float ratio = texel_area / pixel_area;
  if (!(ratio > 1.0f) || !std::isfinite(ratio)) return read;
  read.filter = texture.sampler.min;
  // Each level halves each side: a quarter of the texels per pixel.
  const long level = std::lround(0.5f * std::log2(ratio));
  read.level = &texture.levels[static_cast<std::size_t>(std::clamp<long>(level, 0, texture.levels.size() - 1))];
  return read;
}

Rgba sample_texture(const TextureRead& read, glm::vec2 uv) {
  const Image& image = *read.level;
  const float u = reduce(uv.x, read.wrap_s) * static_cast<float>(image.width);
  const float v = reduce(uv.y, read.wrap_t) * static_cast<float>(image.height);
  if (read.filter == TextureFilter::kNearest)
    return image.at(wrap_index(static_cast<int>(std::floor(u)), image.width, read.wrap_s),
                    wrap_index(static_cast<int>(std::floor(v)), image.height, read.wrap_t));
  const float fx = u - 0.5f, fy = v - 0.5f;
  const float bx = std::floor(fx), by = std::floor(fy);
  const float tx = fx - bx, ty = fy - by;
  const int x0 = wrap_index(static_cast<int>(bx), image.width, read.wrap_s);
  const int x1 = wrap_index(static_cast<int>(bx) + 1, image.width, read.wrap_s);
  const int y0 = wrap_index(static_cast<int>(by), image.height, read.wrap_t);
  const int y1 = wrap_index(static_cast<int>(by) + 1, image.height, read.wrap_t);
  const std::uint8_t* p00 = &image.rgba[(static_cast<std::size_t>(y0) * image.width + x0) * 4];
  const std::uint8_t* p10 = &image.rgba[(static_cast<std::size_t>(y0) * image.width + x1) * 4];
  const std::uint8_t* p01 = &image.rgba[(static_cast<std::size_t>(y1) * image.width + x0) * 4];
  const std::uint8_t* p11 = &image.rgba[(static_cast<std::size_t>(y1) * image.width + x1) * 4];
  std::uint8_t out[4];
  for (int k = 0; k < 4; ++k) {
    const float top = static_cast<float>(p00[k]) + (static_cast<float>(p10[k]) - p00[k]) * tx;
    const float bottom = static_cast<float>(p01[k]) + (static_cast<float>(p11[k]) - p01[k]) * tx;
    out[k] = round_to_byte(std::clamp(top + (bottom - top) * ty, 0.0f, 255.0f));
  }
  return {out[0], out[1], out[2], out[3]};
}

std::uint8_t srgb_byte(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(255.0f * s));
}

float linear_of_srgb(std::uint8_t srgb) {
  static const std::array<float, 256> kTable = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const float s = static_cast<float>(i) / 255.0f;
      t[i] = s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
    }
    return t;
  }();
  return kTable[srgb];
}

Rgba tint_srgb(Rgba srgb, glm::vec3 linear) {
  if (linear == glm::vec3(1.0f)) return srgb;
  return {srgb_byte(linear_of_srgb(srgb.r) * linear.r), srgb_byte(linear_of_srgb(srgb.g) * linear.g),
          srgb_byte(linear_of_srgb(srgb.b) * linear.b), srgb.a};
}

}  // namespace anim::render
