// PNG (and animated PNG) encoding of preview images in memory (libpng): 8-bit RGB, or RGBA when asked, no time or text
// chunks, a fixed zlib level and filter, so the same pixels always give the same bytes.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/render/image.h"

namespace anim::render {

enum class PngAlpha { kDrop, kKeep };

// The PNG file of `image`. kInternal when libpng fails (it does not for a valid image).
Result<std::vector<std::uint8_t>> encode_png(const Image& image, PngAlpha alpha = PngAlpha::kDrop);

// An animated PNG (APNG) of `frames` (all the same size, at least one), each shown delay_ms
// milliseconds (1..65535), looping forever. Each frame is encode_png's image data (so the same
// determinism); the first is also the still image that viewers without APNG show. kInternal for
// frames of different sizes or a delay out of range.
Result<std::vector<std::uint8_t>> encode_apng(const std::vector<Image>& frames, int delay_ms);

// Decodes an 8-bit RGB or RGBA PNG (as encode_png writes them) back to RGBA: for tests and checks
// of written previews. kBadInput for anything else or a damaged file.
Result<Image> decode_png(const std::vector<std::uint8_t>& bytes);

// Decodes any PNG (palette, grey, 16-bit, interlaced, with or without alpha or tRNS) to 8-bit RGBA,
// opaque where the file has no alpha: a texture. kUnsupported for an image past `bounds` (judged
// from its header, before the pixels are allocated); kBadInput for a damaged or truncated file.
// libpng's errors end in this call: its longjmp stays inside functions that hold no C++ object.
Result<Image> decode_png_image(std::span<const std::uint8_t> bytes, const ImageBounds& bounds);

}  // namespace anim::render
