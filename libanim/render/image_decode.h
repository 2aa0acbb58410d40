// A texture's image from its file bytes: PNG through libpng, JPEG through libjpeg, told apart by
// their signatures (what the bytes are wins over what a file claims to be).
#pragma once

#include <cstdint>
#include <span>

#include "libanim/core/result.h"
#include "libanim/render/image.h"

namespace anim::render {

// The bounds a preview's textures are decoded within (libanim/core/limits.h).
ImageBounds texture_bounds();

// RGBA pixels of PNG or JPEG bytes (decode_png_image, decode_jpeg_image). kUnsupported for any other
// format or an image past `bounds`; kBadInput for a damaged or truncated file.
Result<Image> decode_image(std::span<const std::uint8_t> bytes, const ImageBounds& bounds);

}  // namespace anim::render
