// Tests of preview textures: glTF's wrap modes, nearest and bilinear sampling, box mip levels and
// the level a triangle reads, and PNG and JPEG decoding (colours, bounds before allocation, damage).
#include "libanim/render/texture.h"

#include <zlib.h>

#include <gtest/gtest.h>

#include "libanim/core/limits.h"
#include "libanim/render/image_decode.h"
#include "libanim/render/jpeg.h"
#include "libanim/render/png.h"
#include "tests/support/jpeg_encode.h"

namespace anim::render {
namespace {

constexpr Rgba kRed{255, 0, 0, 255}, kGreen{0, 255, 0, 255}, kBlue{0, 0, 255, 255}, kYellow{255, 255, 0, 255};

// A 2x2 image: red, green over blue, yellow.
Image quadrants(int block = 1) {
  Image image(2 * block, 2 * block, Rgba{});
  for (int y = 0; y < 2 * block; ++y)
    for (int x = 0; x < 2 * block; ++x)
      image.set(x, y, y < block ? (x < block ? kRed : kGreen) : (x < block ? kBlue : kYellow));
  return image;
}

TextureRead nearest(const Image& image, TextureWrap wrap) { return {&image, wrap, wrap, TextureFilter::kNearest}; }

TEST(Texture, WrapModesRepeatClampAndMirror) {
  const Image image = quadrants();
  // u past 1 and below 0 on the top row (red | green).
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kRepeat), {1.25f, 0.25f}), kRed);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kClampToEdge), {1.25f, 0.25f}), kGreen);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kMirroredRepeat), {1.25f, 0.25f}), kGreen);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kMirroredRepeat), {1.75f, 0.25f}), kRed);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kRepeat), {-0.25f, 0.25f}), kGreen);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kClampToEdge), {-0.25f, 0.25f}), kRed);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kMirroredRepeat), {-0.25f, 0.25f}), kRed);
  // v as u: down the left column (red over blue); far and non-finite coordinates stay in the image.
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kRepeat), {0.25f, 1.75f}), kBlue);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kRepeat), {1e30f, 0.25f}), kRed);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kClampToEdge), {-1e30f, 1e30f}), kBlue);
  EXPECT_EQ(sample_texture(nearest(image, TextureWrap::kRepeat), {NAN, INFINITY}), kRed);
}

TEST(Texture, BilinearBlendsTheFourNearestTexels) {
  const Image image = quadrants();
  const TextureRead linear{&image, TextureWrap::kClampToEdge, TextureWrap::kClampToEdge, TextureFilter::kLinear};
  EXPECT_EQ(sample_texture(linear, {0.25f, 0.25f}), kRed);  // a texel's centre
  EXPECT_EQ(sample_texture(linear, {0.5f, 0.25f}), (Rgba{128, 128, 0, 255}));
  EXPECT_EQ(sample_texture(linear, {0.5f, 0.5f}), (Rgba{128, 128, 64, 255}));
  // Repeat blends across the edge: u = 0 is half red, half green.
  const TextureRead repeat{&image, TextureWrap::kRepeat, TextureWrap::kRepeat, TextureFilter::kLinear};
  EXPECT_EQ(sample_texture(repeat, {0.0f, 0.25f}), (Rgba{128, 128, 0, 255}));
}

TEST(Texture, MipLevelsAreBoxMeansAndAMinifiedTriangleReadsTheNearestLevel) {
  const Texture t = make_texture(quadrants(2), TextureSampler{});
  ASSERT_EQ(t.levels.size(), 3u);  // 4x4, 2x2, 1x1
  EXPECT_EQ(t.levels[1].width, 2);
  EXPECT_EQ(t.levels[1].at(1, 1), kYellow);
  EXPECT_EQ(t.levels[2].at(0, 0), (Rgba{128, 128, 64, 255}));
  EXPECT_EQ(texture_read(t, 16, 16).level, &t.levels[0]);
  EXPECT_EQ(texture_read(t, 16, 16).filter, TextureFilter::kLinear);
  EXPECT_EQ(texture_read(t, 16, 4).level, &t.levels[1]);  // 4 texels a pixel: half each side
  EXPECT_EQ(texture_read(t, 16, 1).level, &t.levels[2]);
  EXPECT_EQ(texture_read(t, 16, 0).level, &t.levels[0]);  // degenerate on screen: level 0, never a crash
  TextureSampler flat;
  flat.mipmaps = false;
  flat.min = TextureFilter::kNearest;
  const Texture no_mips = make_texture(quadrants(2), flat);
  EXPECT_EQ(no_mips.levels.size(), 1u);
  EXPECT_EQ(texture_read(no_mips, 16, 1).filter, TextureFilter::kNearest);
}

TEST(Texture, TintingIsInLinearSpace) {
  EXPECT_EQ(tint_srgb({200, 100, 50, 255}, glm::vec3(1.0f)), (Rgba{200, 100, 50, 255}));
  // Half the linear light of sRGB 255 is sRGB 188.
  EXPECT_EQ(tint_srgb({255, 255, 255, 255}, {0.5f, 0.0f, 1.0f}), (Rgba{188, 0, 255, 255}));
  for (int v = 0; v < 256; ++v) EXPECT_EQ(srgb_byte(linear_of_srgb(static_cast<std::uint8_t>(v))), v);
}

TEST(ImageDecode, PngOfEveryKindBecomesRgba) {
  Image image = quadrants(3);
  image.set(0, 0, {10, 20, 30, 40});
  const auto rgba = encode_png(image, PngAlpha::kKeep).value();
  auto back = decode_image(rgba, texture_bounds());
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->rgba, image.rgba);
  image.set(0, 0, kRed);
  auto opaque = decode_image(encode_png(image).value(), texture_bounds());  // RGB: alpha 255
  ASSERT_TRUE(opaque);
  EXPECT_EQ(opaque->rgba, image.rgba);
}

TEST(ImageDecode, JpegDecodesNearItsColours) {
  const Image image = quadrants(8);  // 16x16: one 8x8 block per colour
  auto back = decode_image(test::encode_jpeg(image), texture_bounds());
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->width, 16);
  for (const auto& [x, y] : {std::pair{2, 2}, std::pair{13, 2}, std::pair{2, 13}, std::pair{13, 13}}) {
    const Rgba want = image.at(x, y), got = back->at(x, y);
    EXPECT_NEAR(got.r, want.r, 6);
    EXPECT_NEAR(got.g, want.g, 6);
    EXPECT_NEAR(got.b, want.b, 6);
    EXPECT_EQ(got.a, 255);
  }
}

// The PNG with its IHDR width and height replaced (and the CRC made right again).
std::vector<std::uint8_t> png_claiming(std::vector<std::uint8_t> png, std::uint32_t width, std::uint32_t height) {
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<std::uint8_t>(width >> (24 - 8 * i));
    png[20 + i] = static_cast<std::uint8_t>(height >> (24 - 8 * i));
  }
  const uLong crc = crc32(0, png.data() + 12, 17);  // "IHDR" and its 13 bytes
  for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
  return png;
}

TEST(ImageDecode, ASizePastTheBoundsIsRefusedFromTheHeader) {
  const auto png = encode_png(quadrants(8)).value();
  // 16000 x 16000 is 256 Mi pixels: refused before anything of that size is allocated.
  auto huge = decode_image(png_claiming(png, 16000, 16000), texture_bounds());
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(huge.error().message.find("16000x16000"), std::string::npos) << huge.error().message;
  EXPECT_EQ(decode_image(png, {8, 1024}).error().code, ErrorCode::kUnsupported);  // a side past 8
  EXPECT_EQ(decode_image(png, {64, 100}).error().code, ErrorCode::kUnsupported);  // 256 pixels past 100
  const auto jpeg = test::encode_jpeg(quadrants(8));
  EXPECT_EQ(decode_image(jpeg, {8, 1024}).error().code, ErrorCode::kUnsupported);
  EXPECT_TRUE(decode_image(jpeg, {16, 256}));
}

TEST(ImageDecode, DamagedAndTruncatedFilesAreBadInputNotACrash) {
  const auto png = encode_png(quadrants(8)).value();
  const auto jpeg = test::encode_jpeg(quadrants(8));
  for (const auto* bytes : {&png, &jpeg}) {
    for (const std::size_t keep : {bytes->size() / 2, bytes->size() - 12, std::size_t{20}}) {
      const std::vector<std::uint8_t> cut(bytes->begin(), bytes->begin() + static_cast<std::ptrdiff_t>(keep));
      auto r = decode_image(cut, texture_bounds());
      ASSERT_FALSE(r) << keep << " of " << bytes->size();
      EXPECT_EQ(r.error().code, ErrorCode::kBadInput) << r.error().message;
    }
    std::vector<std::uint8_t> flipped = *bytes;
    for (std::size_t i = flipped.size() / 3; i < flipped.size() * 2 / 3; ++i) flipped[i] ^= 0x5A;
    EXPECT_FALSE(decode_image(flipped, texture_bounds()));
  }
  EXPECT_EQ(decode_image(std::vector<std::uint8_t>{'R', 'I', 'F', 'F'}, texture_bounds()).error().code,
            ErrorCode::kUnsupported);
}

}  // namespace
}  // namespace anim::render
