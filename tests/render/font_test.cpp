// Tests of the label font: lower-case letters are glyphs of their own (not upper case, not the box),
// each letter distinct, drawn where asked and clipped.
#include "libanim/render/font.h"

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace anim::render {
namespace {

constexpr Rgba kPaper{255, 255, 255, 255};
constexpr Rgba kInk{0, 0, 0, 255};

// The glyph of `c` as drawn at scale 1: 7 rows of 5 characters, '#' for ink.
std::vector<std::string> drawn(char c) {
  Image image(kGlyphWidth, kGlyphHeight, kPaper);
  draw_text(image, {0, 0, kGlyphWidth, kGlyphHeight}, 0, 0, std::string(1, c), 1, kInk);
  std::vector<std::string> rows;
  for (int y = 0; y < kGlyphHeight; ++y) {
    std::string row;
    for (int x = 0; x < kGlyphWidth; ++x) row += image.at(x, y) == kInk ? '#' : '.';
    rows.push_back(row);
  }
  return rows;
}

TEST(Font, LowerCaseLettersAreGlyphsOfTheirOwn) {
  const std::vector<std::string> box = drawn('\x01');
  std::set<std::vector<std::string>> seen;
  for (char c = 'a'; c <= 'z'; ++c) {
    const std::vector<std::string> lower = drawn(c);
    EXPECT_NE(lower, box) << c;
    EXPECT_NE(lower, drawn(static_cast<char>(c - 'a' + 'A'))) << c;
    EXPECT_TRUE(seen.insert(lower).second) << c << " draws as another letter";
  }
  // Letters without an ascender stay below the x-height: rows 0 and 1 are blank.
  for (const char c : std::string("acemnorsuvwxz")) {
    const auto rows = drawn(c);
    EXPECT_EQ(rows[0] + rows[1], "..........") << c;
  }
  EXPECT_EQ(drawn('o'), (std::vector<std::string>{".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}));
}

TEST(Font, RestPoseIsDrawnInLowerCase) {
  auto text_image = [](const std::string& text) {
    Image image(text_width(text, 2) + 4, 2 * kGlyphHeight + 4, kPaper);
    draw_text(image, {0, 0, image.width, image.height}, 2, 2, text, 2, kInk);
    return image;
  };
  const Image lower = text_image("rest pose"), upper = text_image("REST POSE");
  EXPECT_EQ(lower.width, upper.width);
  EXPECT_NE(lower.rgba, upper.rgba);
  // The top two font rows of "rest pose" hold only the stem of 't' (column 1 of the fourth glyph).
  for (int y = 2; y < 2 + 2 * 2; ++y)
    for (int x = 0; x < lower.width; ++x) {
      const int t_stem = 2 + 3 * kGlyphAdvance * 2 + 2;
      const bool stem_of_t = x >= t_stem && x < t_stem + 2;
      EXPECT_EQ(lower.at(x, y) == kInk, stem_of_t) << x << "," << y;
    }
}

TEST(Font, TextIsClippedToItsRectangle) {
  Image image(40, 10, kPaper);
  draw_text(image, {0, 0, 6, 10}, 0, 0, "HH", 1, kInk);
  for (int y = 0; y < 10; ++y)
    for (int x = 6; x < 40; ++x) EXPECT_EQ(image.at(x, y), kPaper);
  EXPECT_EQ(image.at(0, 0), kInk);  // H's left stem
}

}  // namespace
}  // namespace anim::render
