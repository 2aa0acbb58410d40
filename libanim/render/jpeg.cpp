// JPEG decoding through libjpeg, with an error manager that longjmps back to a setjmp in small
// C-style functions (no destructor is skipped, nothing is clobbered).
#include "libanim/render/jpeg.h"

// jpeglib.h needs size_t and FILE declared first.
#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <vector>

#include <jpeglib.h>

namespace anim::render {
namespace {

// More scans than any real progressive JPEG has (libjpeg-turbo's own tools stop at 500): a file of
// thousands of tiny scans would cost minutes.
constexpr int kMaxJpegScans = 1000;

struct JpegErrors {
  jpeg_error_mgr manager;  // first, so that libjpeg's err pointer is this struct's address
  std::jmp_buf jump;
};

[[noreturn]] void jump_back(j_common_ptr info) { std::longjmp(reinterpret_cast<JpegErrors*>(info->err)->jump, 1); }
// Messages are not the caller's business; warnings are still counted (num_warnings) by libjpeg's own
// emit_message, which calls this.
void no_output(j_common_ptr) {}
void count_scans(j_common_ptr info) {
  auto* d = reinterpret_cast<j_decompress_ptr>(info);
  if (d->input_scan_number > kMaxJpegScans) jump_back(info);
}

// Creates the decompressor and reads the header. False when libjpeg failed.
bool read_jpeg_header(jpeg_decompress_struct* d, JpegErrors* errors, jpeg_progress_mgr* progress,
                      const std::uint8_t* data, std::size_t size) {
  if (setjmp(errors->jump)) return false;
  jpeg_create_decompress(d);
  d->progress = progress;
  jpeg_mem_src(d, data, static_cast<unsigned long>(size));
  return jpeg_read_header(d, TRUE) == JPEG_HEADER_OK;
}

// Decodes every row as RGB into `rgb` (width * 3 bytes a row). False when libjpeg failed.
bool read_jpeg_rows(jpeg_decompress_struct* d, JpegErrors* errors, std::uint8_t* rgb) {
  if (setjmp(errors->jump)) return false;
  d->out_color_space = JCS_RGB;
  d->dct_method = JDCT_ISLOW;
  jpeg_start_decompress(d);
  if (d->output_components != 3) return false;
  const std::size_t stride = static_cast<std::size_t>(d->output_width) * 3;
  while (d->output_scanline < d->output_height) {
    JSAMPROW row = rgb + d->output_scanline * stride;
    if (jpeg_read_scanlines(d, &row, 1) != 1) return false;
  }
  jpeg_finish_decompress(d);
  return true;
}

}  // namespace

Result<Image> decode_jpeg_image(std::span<const std::uint8_t> bytes, const ImageBounds& bounds) {
  if (bytes.size() < 3 || bytes[0] != 0xFF || bytes[1] != 0xD8 || bytes[2] != 0xFF)
    return bad_input_error("not a JPEG file");
  jpeg_decompress_struct d;
  std::memset(&d, 0, sizeof d);
  JpegErrors errors;
  std::memset(&errors, 0, sizeof errors);
  d.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jump_back;
  errors.manager.output_message = no_output;
  jpeg_progress_mgr progress;
  std::memset(&progress, 0, sizeof progress);
  progress.progress_monitor = count_scans;
  if (!read_jpeg_header(&d, &errors, &progress, bytes.data(), bytes.size())) {
    jpeg_destroy_decompress(&d);
    return bad_input_error("a damaged or truncated JPEG file");
  }
  const std::size_t width = d.image_width, height = d.image_height;
  if (d.jpeg_color_space == JCS_CMYK || d.jpeg_color_space == JCS_YCCK) {
    jpeg_destroy_decompress(&d);
    return unsupported_error("a CMYK JPEG image");
  }
  if (auto size = check_image_bounds(width, height, bounds, "JPEG"); !size) {
    jpeg_destroy_decompress(&d);
    return size.error();
  }
  std::vector<std::uint8_t> rgb(width * height * 3);
  const bool ok = read_jpeg_rows(&d, &errors, rgb.data()) && errors.manager.num_warnings == 0;
  jpeg_destroy_decompress(&d);
  if (!ok) return bad_input_error("a damaged or truncated JPEG file");
  Image image(static_cast<int>(width), static_cast<int>(height), Rgba{});
  for (std::size_t i = 0, o = 0; i < rgb.size(); i += 3, o += 4) {
    image.rgba[o] = rgb[i];
    image.rgba[o + 1] = rgb[i + 1];
    image.rgba[o + 2] = rgb[i + 2];
    image.rgba[o + 3] = 255;
  }
  return image;
}

}  // namespace anim::render
