// Tests of the PNG encoder: exact round trip, the same bytes every time, no time or text chunks.
#include "libanim/render/png.h"

#include <string>

#include <zlib.h>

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

struct Chunk {
  std::string type;
  std::vector<std::uint8_t> data;
};

std::vector<Chunk> chunks_of(const std::vector<std::uint8_t>& png) {
  std::vector<Chunk> out;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t n = (std::uint32_t{png[at]} << 24) | (std::uint32_t{png[at + 1]} << 16) |
                            (std::uint32_t{png[at + 2]} << 8) | png[at + 3];
    out.push_back({std::string(png.begin() + at + 4, png.begin() + at + 8),
                   std::vector<std::uint8_t>(png.begin() + at + 8, png.begin() + at + 8 + n)});
    at += 12 + n;
  }
  return out;
}

// A still PNG of one APNG frame: the IHDR and the frame's image data as IDAT.
std::vector<std::uint8_t> still_of(const std::vector<Chunk>& chunks, const std::vector<std::uint8_t>& data) {
  auto first = encode_png(pattern(1, 1));  // a template for the signature and chunk layout
  std::vector<std::uint8_t> out(first->begin(), first->begin() + 8);
  auto put = [&out](const std::string& type, const std::vector<std::uint8_t>& body) {
    for (const int shift : {24, 16, 8, 0}) out.push_back(static_cast<std::uint8_t>(body.size() >> shift));
    const std::size_t from = out.size();
    out.insert(out.end(), type.begin(), type.end());
    out.insert(out.end(), body.begin(), body.end());
    const uLong crc = crc32(0, out.data() + from, static_cast<uInt>(out.size() - from));
    for (const int shift : {24, 16, 8, 0}) out.push_back(static_cast<std::uint8_t>(crc >> shift));
  };
  put("IHDR", chunks[0].data);
  put("IDAT", data);
  put("IEND", {});
  return out;
}

TEST(Apng, EveryFrameDecodesToItsImageInOrderWithItsDelay) {
  const std::vector<Image> frames = {pattern(9, 5), Image(9, 5, Rgba{1, 2, 3, 255}), Image(9, 5, Rgba{7, 8, 9, 255})};
  auto apng = encode_apng(frames, 40);
  ASSERT_TRUE(apng);
  EXPECT_EQ(*apng, *encode_apng(frames, 40));  // deterministic
  const std::vector<Chunk> chunks = chunks_of(*apng);
  std::vector<std::string> types;
  for (const Chunk& c : chunks) types.push_back(c.type);
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "acTL", "fcTL", "IDAT", "fcTL", "fdAT", "fcTL", "fdAT", "IEND"}));
  EXPECT_EQ(chunks[1].data, (std::vector<std::uint8_t>{0, 0, 0, 3, 0, 0, 0, 0}));  // 3 frames, loop forever
  // fcTL: sequence numbers 0, 1, 3 (fdAT take 2 and 4), delay 40/1000 s.
  EXPECT_EQ(chunks[4].data[3], 1);
  EXPECT_EQ(chunks[5].data[3], 2);
  EXPECT_EQ(chunks[2].data[20], 0);
  EXPECT_EQ(chunks[2].data[21], 40);
  EXPECT_EQ((chunks[2].data[22] << 8) | chunks[2].data[23], 1000);
  // Viewers without APNG show the first frame: the file is that PNG.
  auto still = decode_png(*apng);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->rgba, frames[0].rgba);
  for (const std::size_t k : {std::size_t{1}, std::size_t{2}}) {
    const std::vector<std::uint8_t>& fdat = chunks[3 + 2 * k].data;
    auto frame = decode_png(still_of(chunks, std::vector<std::uint8_t>(fdat.begin() + 4, fdat.end())));
    ASSERT_TRUE(frame) << k;
    EXPECT_EQ(frame->rgba, frames[k].rgba) << k;
  }
}

TEST(Apng, RefusesMixedSizesAndBadDelays) {
  EXPECT_FALSE(encode_apng({pattern(4, 4), pattern(5, 4)}, 40));
  EXPECT_FALSE(encode_apng({pattern(4, 4)}, 0));
  EXPECT_FALSE(encode_apng({}, 40));
  EXPECT_TRUE(encode_apng({pattern(4, 4)}, 65535));
}

}  // namespace
}  // namespace anim::render
