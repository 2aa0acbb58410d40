// Test fixtures: a JPEG of an image, written with libjpeg (4:4:4, so that blocks of one colour
// aligned to 8 pixels decode near their colour). Tests that include it link JPEG::JPEG.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <vector>

#include <jpeglib.h>

#include "libanim/render/image.h"

namespace anim::test {

inline std::vector<std::uint8_t> encode_jpeg(const render::Image& image, int quality = 100) {
  jpeg_compress_struct c;
  jpeg_error_mgr errors;
  c.err = jpeg_std_error(&errors);  // a fixture cannot fail but by a bug: libjpeg's exit is fine here
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = static_cast<JDIMENSION>(image.width);
  c.image_height = static_cast<JDIMENSION>(image.height);
  c.input_components = 3;
  c.in_color_space = JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  for (int i = 0; i < c.num_components; ++i) c.comp_info[i].h_samp_factor = c.comp_info[i].v_samp_factor = 1;
  jpeg_start_compress(&c, TRUE);
  std::vector<unsigned char> row(static_cast<std::size_t>(image.width) * 3);
  while (c.next_scanline < c.image_height) {
    for (int x = 0; x < image.width; ++x) {
      const render::Rgba p = image.at(x, static_cast<int>(c.next_scanline));
      row[3 * x] = p.r, row[3 * x + 1] = p.g, row[3 * x + 2] = p.b;
    }
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::vector<std::uint8_t> bytes(out, out + size);
  std::free(out);
  return bytes;
}

}  // namespace anim::test
