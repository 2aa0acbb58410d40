// Tests of the PNG encoder: exact round trip, the same bytes every time, no time or text chunks.
#include "libanim/render/png.h"

#include <string>

#include <gtest/gtest.h>

namespace anim::render {
namespace {

Image pattern(int w, int h) {
  Image image(w, h, Rgba{});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image.set(x, y,
                {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 13),
                 static_cast<std::uint8_t>((x ^ y) * 3), 255});
  return image;
}

TEST(Png, RoundTripsExactlyAndDeterministically) {
  const Image image = pattern(37, 23);
  auto a = encode_png(image);
  auto b = encode_png(image);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
  auto back = decode_png(*a);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->width, 37);
  EXPECT_EQ(back->height, 23);
  EXPECT_EQ(back->rgba, image.rgba);
  EXPECT_EQ((*a)[25], 2);  // IHDR colour type: RGB
}

TEST(Png, KeepsAlphaWhenAsked) {
  Image image = pattern(4, 4);
  image.set(1, 1, {9, 9, 9, 0});
  auto bytes = encode_png(image, PngAlpha::kKeep);
  ASSERT_TRUE(bytes);
  EXPECT_EQ((*bytes)[25], 6);  // RGBA
  auto back = decode_png(*bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->at(1, 1), (Rgba{9, 9, 9, 0}));
}

TEST(Png, WritesNoTimeOrTextChunks) {
  auto bytes = encode_png(pattern(8, 8));
  ASSERT_TRUE(bytes);
  const std::string text(bytes->begin(), bytes->end());
  for (const char* chunk : {"tIME", "tEXt", "zTXt", "iTXt"}) EXPECT_EQ(text.find(chunk), std::string::npos) << chunk;
  EXPECT_NE(text.find("IEND"), std::string::npos);
}

TEST(Png, RefusesWhatIsNotAPng) {
  const auto r = decode_png({1, 2, 3});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not a PNG"), std::string::npos);
  auto bytes = encode_png(pattern(8, 8));
  ASSERT_TRUE(bytes);
  bytes->resize(bytes->size() / 2);
  const auto cut = decode_png(*bytes);
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().message.find("damaged"), std::string::npos);
}

}  // namespace
}  // namespace anim::render
