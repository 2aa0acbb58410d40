// PNG encoding and decoding in memory through libpng (setjmp error handling stays inside this file).
#include "libanim/render/png.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstring>
#include <string>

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

// Texture decoding: the bytes as a span, and the header read before the pixels, so that the size is
// judged before anything is allocated for it.
struct SpanCursor {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t at;
};

void read_span(png_structp png, png_bytep data, png_size_t length) {
  auto* cursor = static_cast<SpanCursor*>(png_get_io_ptr(png));
  if (length > cursor->size - cursor->at) png_error(png, "truncated PNG");
  std::memcpy(data, cursor->data + cursor->at, length);
  cursor->at += length;
}

// The header. False when libpng failed (a damaged file, or a side past libpng's own limit of 10^6).
bool read_png_header(png_structp png, png_infop info, SpanCursor* cursor, png_uint_32* width, png_uint_32* height) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, cursor, read_span);
  png_set_chunk_malloc_max(png, png_alloc_size_t{1} << 24);  // text and profile chunks: 16 MiB at most
  png_read_info(png, info);
  *width = png_get_image_width(png, info);
  *height = png_get_image_height(png, info);
  return true;
}

// The transforms that make any PNG 8-bit RGBA (called once the size is judged: libpng allocates its
// row buffers here). False when libpng failed.
bool start_png_rgba(png_structp png, png_infop info, png_uint_32 width) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_expand(png);  // palette to RGB, grey under 8 bits to 8, tRNS to alpha
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xFF, PNG_FILLER_AFTER);  // only where there is no alpha
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return png_get_rowbytes(png, info) == static_cast<png_size_t>(width) * 4;
}

bool read_png_pixels(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

Result<Image> decode_png_image(std::span<const std::uint8_t> bytes, const ImageBounds& bounds) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) return bad_input_error("not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, quiet_error, quiet_warning);
  if (!png) return internal_error("libpng could not start reading a PNG");
  png_infop info = png_create_info_struct(png);
  SpanCursor cursor{bytes.data(), bytes.size(), 0};
  png_uint_32 width = 0, height = 0;
  if (!info || !read_png_header(png, info, &cursor, &width, &height)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return bad_input_error("a damaged or truncated PNG file");
  }
  if (auto size = check_image_bounds(width, height, bounds, "PNG"); !size) {
    png_destroy_read_struct(&png, &info, nullptr);
    return size.error();
  }
  if (!start_png_rgba(png, info, width)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return bad_input_error("a damaged or truncated PNG file");
  }
  Image image(static_cast<int>(width), static_cast<int>(height), Rgba{});
  std::vector<png_bytep> rows(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = &image.rgba[static_cast<std::size_t>(y) * width * 4];
  const bool ok = read_png_pixels(png, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) return bad_input_error("a damaged or truncated PNG file");
  return image;
}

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
    return bad_input_error("a damaged or truncated PNG file");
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

namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (const int shift : {24, 16, 8, 0}) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

std::uint32_t get_u32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// A chunk: length, type, data, CRC of type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t crc_from = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0, out.data() + crc_from, static_cast<uInt>(out.size() - crc_from));
  put_u32(out, static_cast<std::uint32_t>(crc));
}

// The chunks of a PNG encode_png wrote: the IHDR data and the concatenated IDAT data (one zlib stream).
bool split_png(const std::vector<std::uint8_t>& png, std::vector<std::uint8_t>& ihdr, std::vector<std::uint8_t>& idat) {
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t length = get_u32(&png[at]);
    if (at + 12 + length > png.size()) return false;
    const std::string type(png.begin() + static_cast<std::ptrdiff_t>(at + 4),
                           png.begin() + static_cast<std::ptrdiff_t>(at + 8));
    const auto data = png.begin() + static_cast<std::ptrdiff_t>(at + 8);
    if (type == "IHDR") ihdr.assign(data, data + length);
    if (type == "IDAT") idat.insert(idat.end(), data, data + length);
    at += 12 + length;
  }
  return !ihdr.empty() && !idat.empty();
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_apng(const std::vector<Image>& frames, int delay_ms) {
  if (frames.empty()) return internal_error("an animated PNG needs a frame");
  if (delay_ms < 1 || delay_ms > 65535) return internal_error("an APNG frame delay must be 1..65535 ms");
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::uint32_t sequence = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].width != frames[0].width || frames[f].height != frames[0].height)
      return internal_error("the frames of an animated PNG must have one size");
    ANIM_TRY_ASSIGN(const std::vector<std::uint8_t> png, encode_png(frames[f]));
    std::vector<std::uint8_t> ihdr, idat;
    if (!split_png(png, ihdr, idat)) return internal_error("libpng wrote a PNG without IHDR or IDAT");
    if (f == 0) {
      put_chunk(out, "IHDR", ihdr);
      std::vector<std::uint8_t> actl;
      put_u32(actl, static_cast<std::uint32_t>(frames.size()));
      put_u32(actl, 0);  // loop forever
      put_chunk(out, "acTL", actl);
    }
    std::vector<std::uint8_t> fctl;
    put_u32(fctl, sequence++);
    put_u32(fctl, static_cast<std::uint32_t>(frames[f].width));
    put_u32(fctl, static_cast<std::uint32_t>(frames[f].height));
    put_u32(fctl, 0);  // x offset
    put_u32(fctl, 0);  // y offset
    put_u16(fctl, static_cast<std::uint16_t>(delay_ms));
    put_u16(fctl, 1000);
    fctl.push_back(0);  // dispose: none (every frame covers the whole image)
    fctl.push_back(0);  // blend: source
    put_chunk(out, "fcTL", fctl);
    if (f == 0) {
      put_chunk(out, "IDAT", idat);
    } else {
      std::vector<std::uint8_t> fdat;
      put_u32(fdat, sequence++);
      fdat.insert(fdat.end(), idat.begin(), idat.end());
      put_chunk(out, "fdAT", fdat);
    }
  }
  put_chunk(out, "IEND", {});
  return out;
}

}  // namespace anim::render
