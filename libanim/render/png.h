// PNG encoding of a preview image in memory (libpng): 8-bit RGB, or RGBA when asked, no time or text
// chunks, a fixed zlib level and filter, so the same pixels always give the same bytes.
#pragma once

#include <cstdint>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/render/image.h"

namespace anim::render {

enum class PngAlpha { kDrop, kKeep };

// The PNG file of `image`. kInternal when libpng fails (it does not for a valid image).
Result<std::vector<std::uint8_t>> encode_png(const Image& image, PngAlpha alpha = PngAlpha::kDrop);

// Decodes an 8-bit RGB or RGBA PNG (as encode_png writes them) back to RGBA: for tests and checks
// of written previews. kBadInput for anything else or a damaged file.
Result<Image> decode_png(const std::vector<std::uint8_t>& bytes);

}  // namespace anim::render
