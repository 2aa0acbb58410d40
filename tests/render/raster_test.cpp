// Tests of the preview rasteriser: coverage rules, depth test, lines, clipping and the onion blend.
#include "libanim/render/raster.h"

#include <gtest/gtest.h>

#include "libanim/render/font.h"

namespace anim::render {
namespace {

constexpr Rgba kWhite{255, 255, 255, 255};
constexpr Rgba kRed{255, 0, 0, 255};
constexpr Rgba kBlue{0, 0, 255, 255};

std::size_t count_of(const Image& image, Rgba c) {
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += image.at(x, y) == c;
  return n;
}

TEST(Raster, TwoTrianglesSharingAnEdgeCoverASquareOnce) {
  Image image(20, 20, kWhite);
  DepthBuffer depth(20, 20);
  const Rect all{0, 0, 20, 20};
  // The square [2, 12] x [3, 13] split along its diagonal (whose cells' centres lie on it); the
  // second triangle is nearer, so a centre both covered would be written twice and counted twice.
  const std::size_t a = fill_triangle(image, depth, all, {2, 3, 0}, {12, 3, 0}, {12, 13, 0}, kRed);
  const std::size_t b = fill_triangle(image, depth, all, {2, 3, 1}, {2, 13, 1}, {12, 13, 1}, kBlue);
  EXPECT_EQ(a + b, 100u);
  EXPECT_EQ(count_of(image, kRed) + count_of(image, kBlue), 100u);
  EXPECT_EQ(image.at(1, 5), kWhite);
  EXPECT_EQ(image.at(12, 5), kWhite);  // the centre 12.5 lies outside
  EXPECT_EQ(image.at(11, 5), kRed);
  EXPECT_EQ(image.at(3, 11), kBlue);
}

TEST(Raster, TheNearerTriangleWinsInEitherOrder) {
  for (const bool near_first : {true, false}) {
    Image image(10, 10, kWhite);
    DepthBuffer depth(10, 10);
    const Rect all{0, 0, 10, 10};
    auto near = [&] { fill_triangle(image, depth, all, {0, 0, 2}, {10, 0, 2}, {0, 10, 2}, kRed); };
    auto far = [&] { fill_triangle(image, depth, all, {0, 0, 1}, {10, 0, 1}, {0, 10, 1}, kBlue); };
    if (near_first) {
      near();
      far();
    } else {
      far();
      near();
    }
    EXPECT_EQ(image.at(2, 2), kRed);
    EXPECT_EQ(count_of(image, kBlue), 0u);
  }
}

TEST(Raster, DrawingStaysInsideTheClipRectangle) {
  Image image(30, 30, kWhite);
  DepthBuffer depth(30, 30);
  const Rect cell{10, 10, 10, 10};
  fill_triangle(image, depth, cell, {-100, -100, 0}, {200, -100, 0}, {-100, 200, 0}, kRed);
  EXPECT_EQ(count_of(image, kRed), 100u);
  draw_line(image, {0, 0, 5, 30}, {-10, 15}, {40, 15}, 3, kBlue);
  EXPECT_EQ(image.at(2, 15), kBlue);
  EXPECT_EQ(image.at(6, 15), kWhite);
  draw_text(image, {0, 0, 4, 4}, 0, 0, "888", 2, kBlue);
  EXPECT_EQ(image.at(5, 0), kWhite);
}

TEST(Raster, AThickLineCoversItsWidthAlongItsLength) {
  Image image(40, 20, kWhite);
  draw_line(image, {0, 0, 40, 20}, {5.5f, 10.5f}, {35.5f, 10.5f}, 3, kRed);
  for (int x = 5; x <= 35; ++x) {
    EXPECT_EQ(image.at(x, 10), kRed) << x;
    EXPECT_EQ(image.at(x, 9), kRed) << x;
    EXPECT_EQ(image.at(x, 11), kRed) << x;
    EXPECT_EQ(image.at(x, 13), kWhite) << x;
  }
  EXPECT_EQ(image.at(2, 10), kWhite);
}

TEST(Raster, OnionBlendGoesFromUnchangedToTheLayer) {
  Image layer(2, 1, Rgba{0, 0, 0, 0});
  layer.set(0, 0, Rgba{200, 100, 0, 255});
  for (const auto& [opacity, expected] : std::vector<std::pair<float, Rgba>>{
           {0.0f, {100, 100, 100, 255}}, {0.5f, {150, 100, 50, 255}}, {1.0f, {200, 100, 0, 255}}}) {
    Image dst(2, 1, Rgba{100, 100, 100, 255});
    blend_over(dst, layer, opacity);
    EXPECT_EQ(dst.at(0, 0), expected) << opacity;
    EXPECT_EQ(dst.at(1, 0), (Rgba{100, 100, 100, 255}));  // transparent in the layer
  }
}

TEST(Raster, FlatShadingIsBrighterFacingTheLight) {
  const Rgba base{200, 200, 200, 255};
  const Rgba lit = flat_shade(base, glm::normalize(glm::vec3(-0.4f, 0.6f, 0.7f)));
  const Rgba grazing = flat_shade(base, glm::normalize(glm::cross(glm::vec3(-0.4f, 0.6f, 0.7f), glm::vec3(0, 0, 1))));
  EXPECT_EQ(lit, base);
  EXPECT_LT(grazing.r, lit.r);
  EXPECT_EQ(grazing.r, 60);  // ambient only
}

TEST(Font, GlyphsDrawAndUnknownBytesAreBoxes) {
  EXPECT_EQ(text_width("t=1.5s", 1), 6 * 6 - 1);
  EXPECT_EQ(text_width("", 3), 0);
  Image image(12, 7, kWhite);
  draw_text(image, {0, 0, 12, 7}, 0, 0, "1\x01", 1, kRed);
  EXPECT_EQ(image.at(2, 0), kRed);  // the top of '1'
  EXPECT_EQ(image.at(0, 0), kWhite);
  for (int y = 0; y < 7; ++y) EXPECT_EQ(image.at(6, y), kRed) << y;  // the box's left side
  EXPECT_EQ(image.at(8, 3), kWhite);                                 // hollow
}

// A textured square whose right side is three times as far (1/w = 1/3) as its left: u is
// interpolated perspective-correctly, u = s / (3 - 2s) at the fraction s of the way across, so the
// texture's middle (u = 0.5) is drawn at s = 0.75, not halfway as affine interpolation would put it.
TEST(Raster, TexturedTrianglesInterpolateUvPerspectiveCorrectly) {
  Image texture(2, 1, Rgba{});
  texture.set(0, 0, kRed);
  texture.set(1, 0, kBlue);
  const TexturedPaint paint{
      {&texture, TextureWrap::kClampToEdge, TextureWrap::kClampToEdge, TextureFilter::kNearest}, glm::vec3(1.0f), 1.0f};
  Image image(64, 8, kWhite);
  DepthBuffer depth(64, 8);
  const Rect all{0, 0, 64, 8};
  const TexturedVertex tl{{0, 0, 0}, {0, 0}, 1}, tr{{64, 0, 0}, {1, 0}, 1.0f / 3}, br{{64, 8, 0}, {1, 1}, 1.0f / 3},
      bl{{0, 8, 0}, {0, 1}, 1};
  EXPECT_EQ(fill_textured_triangle(image, depth, all, tl, tr, br, paint) +
                fill_textured_triangle(image, depth, all, tl, br, bl, paint),
            64u * 8u);
  for (int y = 0; y < 8; ++y) {
    EXPECT_EQ(image.at(40, y), kRed) << y;  // s = 0.63: u = 0.36 (affine: 0.63, blue)
    EXPECT_EQ(image.at(50, y), kBlue) << y;
  }
  int first_blue = 0;
  while (first_blue < 64 && image.at(first_blue, 4) == kRed) ++first_blue;
  EXPECT_EQ(first_blue, 48);
  // With w = 1 everywhere it is affine: the middle at the middle.
  Image flat(64, 8, kWhite);
  DepthBuffer flat_depth(64, 8);
  const TexturedVertex ftr{{64, 0, 0}, {1, 0}, 1}, fbr{{64, 8, 0}, {1, 1}, 1};
  fill_textured_triangle(flat, flat_depth, all, tl, ftr, fbr, paint);
  fill_textured_triangle(flat, flat_depth, all, tl, fbr, bl, paint);
  EXPECT_EQ(flat.at(31, 4), kRed);
  EXPECT_EQ(flat.at(32, 4), kBlue);
}

// The textured fill covers exactly the pixels the flat fill does, and shades as flat_shade.
TEST(Raster, TexturedAndFlatTrianglesCoverTheSamePixels) {
  const Image texture(1, 1, Rgba{200, 100, 50, 255});
  const TexturedPaint paint{{&texture, TextureWrap::kRepeat, TextureWrap::kRepeat, TextureFilter::kLinear},
                            glm::vec3(1.0f),
                            shade_factor({0, 0, 1})};
  Image a(20, 20, kWhite), b(20, 20, kWhite);
  DepthBuffer da(20, 20), db(20, 20);
  const Rect all{0, 0, 20, 20};
  const Rgba shaded = flat_shade({200, 100, 50, 255}, {0, 0, 1});
  fill_triangle(a, da, all, {1.3f, 2.2f, 0}, {17.8f, 5.1f, 0}, {6.4f, 18.9f, 0}, shaded);
  fill_textured_triangle(b, db, all, {{1.3f, 2.2f, 0}, {0, 0}}, {{17.8f, 5.1f, 0}, {1, 0}}, {{6.4f, 18.9f, 0}, {0, 1}},
                         paint);
  EXPECT_EQ(a.rgba, b.rgba);
}

}  // namespace
}  // namespace anim::render
