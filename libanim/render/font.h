// A built-in 5x7 bitmap font for labels ("t=0.417s"), so previews need no font files at run time.
// It has the digits, upper- and lower-case ASCII letters, space and . , : - + = / _ ( ) # ' [ ] %;
// any other byte draws as a hollow box.
#pragma once

#include <string_view>

#include "libanim/render/image.h"

namespace anim::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;  // columns from one glyph to the next (one blank)

// Width in pixels of `text` drawn at `scale` (each font pixel a scale x scale square).
int text_width(std::string_view text, int scale);

// Draws `text` with its top-left corner at (x, y), clipped to `clip`.
void draw_text(Image& image, const Rect& clip, int x, int y, std::string_view text, int scale, Rgba color);

}  // namespace anim::render
