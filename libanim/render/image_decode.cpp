// Dispatch of texture bytes to the PNG or the JPEG decoder.
#include "libanim/render/image_decode.h"

#include "libanim/core/limits.h"
#include "libanim/render/jpeg.h"
#include "libanim/render/png.h"

namespace anim::render {

ImageBounds texture_bounds() { return {kMaxTextureSide, kMaxTexturePixels}; }

Result<Image> decode_image(std::span<const std::uint8_t> bytes, const ImageBounds& bounds) {
  if (bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G')
    return decode_png_image(bytes, bounds);
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
    return decode_jpeg_image(bytes, bounds);
  return unsupported_error("not a PNG or JPEG image");
}

}  // namespace anim::render
