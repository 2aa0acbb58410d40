// JPEG decoding in memory through libjpeg (Debian's libjpeg62-turbo): base-colour textures of
// previews. The library's error exit longjmps only inside functions that hold no C++ object.
#pragma once

#include <cstdint>
#include <span>

#include "libanim/core/result.h"
#include "libanim/render/image.h"

namespace anim::render {

// Decodes a baseline or progressive JPEG (grey, YCbCr or RGB) to opaque 8-bit RGBA with libjpeg's
// exact integer DCT, so the same bytes always give the same pixels with one libjpeg. kUnsupported for
// an image past `bounds` (judged from its header, before the pixels are allocated) or a CMYK one;
// kBadInput for a damaged or truncated file (libjpeg's warnings, such as a premature end of data,
// count as damage: it would fill the rest with grey).
Result<Image> decode_jpeg_image(std::span<const std::uint8_t> bytes, const ImageBounds& bounds);

}  // namespace anim::render
