// PNG encoding and decoding in memory through libpng (setjmp error handling stays inside this file).
#include "libanim/render/png.h"

#include <png.h>

#include <csetjmp>
#include <cstring>

namespace anim::render {
namespace {

// A fixed zlib level (so a newer libpng default cannot change the bytes; 3 encodes a sheet in a third
// of level 6's time for 13% more bytes, docs/preview.md) and one filter for every row: the bytes
// depend only on the pixels and the zlib version.
constexpr int kZlibLevel = 3;

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void no_flush(png_structp) {}

struct ReadCursor {
  const std::vector<std::uint8_t>* bytes;
  std::size_t at;
};

void read_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* cursor = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (cursor->at + length > cursor->bytes->size()) png_error(png, "truncated PNG");
  std::memcpy(data, cursor->bytes->data() + cursor->at, length);
  cursor->at += length;
}

// libpng's messages are not the caller's business: an error becomes the Result (through the
// longjmp to the setjmp of write_png_rows / read_png_rows), a warning (none for what encode_png
// writes) is dropped.
void quiet_warning(png_structp, png_const_charp) {}
[[noreturn]] void quiet_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }

// The libpng calls, alone in a function of pointers and values set before setjmp, so that a longjmp
// back here clobbers nothing (-Wclobbered) and skips no destructor. False when libpng failed.
bool write_png_rows(png_structp png, png_infop info, png_bytepp rows, std::vector<std::uint8_t>* out, png_uint_32 width,
                    png_uint_32 height, int color_type, int transforms) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, append_bytes, no_flush);
  png_set_compression_level(png, kZlibLevel);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, width, height, 8, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_set_rows(png, info, rows);
  png_write_png(png, info, transforms, nullptr);
  return true;
}

bool read_png_rows(png_structp png, png_infop info, ReadCursor* cursor) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, cursor, read_bytes);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  return true;
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_png(const Image& image, PngAlpha alpha) {
  if (image.width <= 0 || image.height <= 0) return internal_error("a PNG needs a non-empty image");
  const bool keep = alpha == PngAlpha::kKeep;
  // Rows straight from the RGBA pixels; for RGB, libpng drops the 4th byte as it writes.
  std::vector<png_bytep> row_pointers(image.height);
  for (int y = 0; y < image.height; ++y)
    row_pointers[y] = const_cast<png_bytep>(&image.rgba[static_cast<std::size_t>(y) * image.width * 4]);
  std::vector<std::uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, quiet_error, quiet_warning);
  if (!png) return internal_error("libpng could not start a PNG");
  png_infop info = png_create_info_struct(png);
  const bool ok = info && write_png_rows(png, info, row_pointers.data(), &out, static_cast<png_uint_32>(image.width),
                                         static_cast<png_uint_32>(image.height),
                                         keep ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
                                         keep ? PNG_TRANSFORM_IDENTITY : PNG_TRANSFORM_STRIP_FILLER_AFTER);
  png_destroy_write_struct(&png, &info);
  if (!ok) return internal_error("libpng failed to encode the preview");
  return out;
}

Result<Image> decode_png(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) return bad_input_error("not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, quiet_error, quiet_warning);
  if (!png) return internal_error("libpng could not start reading a PNG");
  png_infop info = png_create_info_struct(png);
  ReadCursor cursor{&bytes, 0};
  if (!info || !read_png_rows(png, info, &cursor)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return bad_input_error("a damaged PNG file");
  }
  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const int type = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (depth != 8 || (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGB_ALPHA) || width > 1u << 16 ||
      height > 1u << 16) {
    png_destroy_read_struct(&png, &info, nullptr);
    return bad_input_error("not an 8-bit RGB or RGBA PNG");
  }
  const std::size_t channels = type == PNG_COLOR_TYPE_RGB ? 3 : 4;
  Image image(static_cast<int>(width), static_cast<int>(height), Rgba{});
  png_bytepp rows = png_get_rows(png, info);
  for (png_uint_32 y = 0; y < height; ++y)
    for (png_uint_32 x = 0; x < width; ++x) {
      const png_bytep p = rows[y] + x * channels;
      image.set(static_cast<int>(x), static_cast<int>(y), {p[0], p[1], p[2], channels == 4 ? p[3] : std::uint8_t{255}});
    }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace anim::render
