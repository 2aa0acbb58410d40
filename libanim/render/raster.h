// A small software rasteriser for previews: depth-tested flat triangles, thick lines, discs and the
// onion-skin blend of one layer over another. Pixel centres sit at (x + 0.5, y + 0.5); a triangle
// covers the pixels whose centres lie inside it (top-left rule on shared edges, so a mesh has no
// gaps and no double-drawn seams).
#pragma once

#include <glm/glm.hpp>

#include "libanim/render/image.h"
#include "libanim/render/texture.h"

namespace anim::render {

// Fills triangle (a, b, c) (x, y in pixels of `image`, z depth: larger is nearer) in `color`, where it
// is nearer than `depth` holds, clipped to `clip` and to the pixels `depth` covers; either winding.
// Returns the pixels written.
std::size_t fill_triangle(Image& image, DepthBuffer& depth, const Rect& clip, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                          Rgba color);

// A vertex of a textured triangle: x, y in pixels, z depth (as fill_triangle's), its texture
// coordinates and the reciprocal of its clip-space w (1 under an orthographic camera, as the
// preview's), so that uv is interpolated perspective-correctly (uv/w and 1/w are linear on screen).
struct TexturedVertex {
  glm::vec3 position{0};
  glm::vec2 uv{0};
  float inv_w = 1;
};

// How a textured triangle is coloured: each pixel the texel at its uv (read as `read` says), times the
// linear `tint` (tint_srgb), times the flat shade factor `shade` (shade_factor).
struct TexturedPaint {
  TextureRead read;
  glm::vec3 tint{1.0f};
  float shade = 1;
};

// fill_triangle's pixels (the same coverage and depth test), each in its texel's colour.
std::size_t fill_textured_triangle(Image& image, DepthBuffer& depth, const Rect& clip, const TexturedVertex& a,
                                   const TexturedVertex& b, const TexturedVertex& c, const TexturedPaint& paint);

// A line from a to b, width_px wide with round ends, clipped to `clip` (no depth test: drawn over).
void draw_line(Image& image, const Rect& clip, glm::vec2 a, glm::vec2 b, float width_px, Rgba color);

// A filled disc of radius_px around `center`, clipped to `clip`.
void draw_disc(Image& image, const Rect& clip, glm::vec2 center, float radius_px, Rgba color);

// A filled axis-aligned square of half-size half_px around `center`, clipped to `clip`.
void draw_square(Image& image, const Rect& clip, glm::vec2 center, float half_px, Rgba color);

// The shade of a flat face with unit normal `normal` (camera space: z towards the viewer) under the
// preview's fixed light (from the upper left, behind the viewer), both sides lit: base * (ambient +
// diffuse).
Rgba flat_shade(Rgba base, glm::vec3 normal);
// The factor flat_shade multiplies by, and the multiplication (each channel rounded, at most 255).
float shade_factor(glm::vec3 normal);
Rgba shade(Rgba base, float k);

// Onion skin: `layer` over `dst` (the same size) where the layer's alpha is non-zero, at `opacity`
// (0: unchanged, 1: the layer's colour). dst keeps its alpha.
void blend_over(Image& dst, const Image& layer, float opacity);

}  // namespace anim::render
