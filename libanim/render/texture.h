// Base-colour textures of previews: an image, its box-filtered mip levels and glTF's sampler (wrap
// modes, nearest or bilinear filtering), and the sRGB <-> linear conversions that colour them.
// Invariants of a Texture: levels[0] is the image; each next level halves each side (rounding down,
// at least 1 pixel), each texel the mean of the 2x2 texels under it; there are levels past the first
// only when the sampler asks for mipmaps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/render/image.h"

namespace anim::render {

// glTF's sampler.wrapS / wrapT (10497, 33071, 33648).
enum class TextureWrap { kRepeat, kClampToEdge, kMirroredRepeat };
// glTF's magFilter and the base of minFilter (NEAREST or LINEAR; no filtering across mip levels).
enum class TextureFilter { kNearest, kLinear };

struct TextureSampler {
  TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
  TextureFilter mag = TextureFilter::kLinear, min = TextureFilter::kLinear;
  bool mipmaps = true;  // a minified triangle reads the nearest mip level (minFilter *_MIPMAP_*, or none given)
};

struct Texture {
  std::vector<Image> levels;
  TextureSampler sampler;
};

// The texture of `image` (not empty), with its mip levels when the sampler asks for them.
Texture make_texture(Image image, const TextureSampler& sampler);

// What a triangle reads: the level whose texels are nearest one per pixel, for a triangle covering
// `texel_area` texels of level 0 over `pixel_area` pixels, and the filter for it (the sampler's
// `min` when level 0's texels are smaller than a pixel, else `mag`).
struct TextureRead {
  const Image* level = nullptr;
  TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
  TextureFilter filter = TextureFilter::kLinear;
};
TextureRead texture_read(const Texture& texture, float texel_area, float pixel_area);

// The colour at texture coordinates `uv` (glTF's: (0, 0) the top-left corner of the image, v down),
// wrapped and filtered as `read` says. A non-finite coordinate reads as 0.
Rgba sample_texture(const TextureRead& read, glm::vec2 uv);

// glTF's linear colour (0..1, clamped) as an sRGB byte, and back.
std::uint8_t srgb_byte(float linear);
float linear_of_srgb(std::uint8_t srgb);

// An sRGB colour times a linear one (a texel times the base colour factor and vertex colours),
// computed in linear space; alpha kept.
Rgba tint_srgb(Rgba srgb, glm::vec3 linear);

}  // namespace anim::render
