// Triangle, line and disc rasterisation with clipping, flat shading and the onion-skin blend.
#include "libanim/render/raster.h"

#include <algorithm>
#include <cmath>

namespace anim::render {
namespace {

float edge(glm::vec2 a, glm::vec2 b, glm::vec2 p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); }

// With area(a, b, c) > 0 (y down), the edge a->b owns the pixel centres on it when it is a left edge
// or a top edge: the two triangles sharing an edge then cover each centre on it exactly once.
bool top_left(glm::vec2 a, glm::vec2 b) {
  const float dx = b.x - a.x, dy = b.y - a.y;
  return dy < 0 || (dy == 0 && dx > 0);
}

bool inside(float w, bool owns) { return w > 0 || (w == 0 && owns); }

// Pixel range [begin, end) of the centres within [lo, hi], clipped to [clip_begin, clip_end).
void pixel_span(float lo, float hi, int clip_begin, int clip_end, int& begin, int& end) {
  const float b = std::ceil(lo - 0.5f), e = std::floor(hi - 0.5f) + 1;
  begin = static_cast<int>(std::clamp(b, static_cast<float>(clip_begin), static_cast<float>(clip_end)));
  end = static_cast<int>(std::clamp(e, static_cast<float>(clip_begin), static_cast<float>(clip_end)));
}

Rect clipped(const Rect& clip, int width, int height) {
  const int x0 = std::max(clip.x, 0), y0 = std::max(clip.y, 0);
  const int x1 = std::min(clip.x + clip.width, width), y1 = std::min(clip.y + clip.height, height);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

bool finite(glm::vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The x interval of row centre `py` inside the capsule of radius r around segment a-b (the union of
// the two end discs and the swept rectangle: one interval, the capsule being convex); false when the
// row misses it.
bool capsule_row(glm::vec2 a, glm::vec2 b, float r, float py, float& lo, float& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const glm::vec2 c : {a, b}) {
    const float dy = py - c.y;
    if (std::fabs(dy) > r) continue;
    const float dx = std::sqrt(r * r - dy * dy);
    lo = std::min(lo, c.x - dx);
    hi = std::max(hi, c.x + dx);
  }
  const glm::vec2 ab = b - a;
  const float length = glm::length(ab);
  if (length > 0) {
    const glm::vec2 n = glm::vec2(-ab.y, ab.x) * (r / length);
    const glm::vec2 corners[4] = {a + n, b + n, b - n, a - n};
    for (int i = 0; i < 4; ++i) {
      const glm::vec2 p = corners[i], q = corners[(i + 1) % 4];
      if ((p.y - py) * (q.y - py) > 0 || p.y == q.y) continue;
      const float x = p.x + (q.x - p.x) * (py - p.y) / (q.y - p.y);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  return lo <= hi;
}

}  // namespace

namespace {

// The pixels of triangle (a, b, c) nearer than `depth` holds, clipped to `clip` and to the pixels
// `depth` covers; `paint(x, y, la, lb, lc)` colours each (la, lb, lc: the pixel centre's barycentric
// weights in screen space). Returns the pixels written.
template <typename Paint>
std::size_t rasterise(Image& image, DepthBuffer& depth, const Rect& clip, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                      Paint&& paint) {
  glm::vec2 pa(a), pb(b), pc(c);
  if (!finite(pa) || !finite(pb) || !finite(pc)) return 0;
  float area = edge(pa, pb, pc);
  if (!(area != 0)) return 0;
  const bool swapped = area < 0;
  if (swapped) {
    std::swap(b, c);
    std::swap(pb, pc);
    area = -area;
  }
  // Clipped to the depth buffer's pixels too.
  const Rect r = clipped(clipped(clip, image.width, image.height), depth.x0 + depth.width, depth.y0 + depth.height);
  const Rect in_depth = clipped({r.x - depth.x0, r.y - depth.y0, r.width, r.height}, depth.width, depth.height);
  int x0, x1, y0, y1;
  const int rx = in_depth.x + depth.x0, ry = in_depth.y + depth.y0;
  pixel_span(std::min({pa.x, pb.x, pc.x}), std::max({pa.x, pb.x, pc.x}), rx, rx + in_depth.width, x0, x1);
  pixel_span(std::min({pa.y, pb.y, pc.y}), std::max({pa.y, pb.y, pc.y}), ry, ry + in_depth.height, y0, y1);
  const bool own_a = top_left(pb, pc), own_b = top_left(pc, pa), own_c = top_left(pa, pb);
  const float inv_area = 1.0f / area;
  std::size_t written = 0;
  for (int y = y0; y < y1; ++y) {
    const float py = static_cast<float>(y) + 0.5f;
    for (int x = x0; x < x1; ++x) {
      const glm::vec2 p(static_cast<float>(x) + 0.5f, py);
      const float wa = edge(pb, pc, p), wb = edge(pc, pa, p), wc = edge(pa, pb, p);
      if (!inside(wa, own_a) || !inside(wb, own_b) || !inside(wc, own_c)) continue;
      const float z = (wa * a.z + wb * b.z + wc * c.z) * inv_area;
      float& d = depth.at(x, y);
      if (!(z > d)) continue;
      d = z;
      // The weights of the caller's vertices (b and c swapped back).
      const float la = wa * inv_area, lb = wb * inv_area, lc = wc * inv_area;
      if (swapped)
        paint(x, y, la, lc, lb);
      else
        paint(x, y, la, lb, lc);
      ++written;
    }
  }
  return written;
}

}  // namespace

std::size_t fill_triangle(Image& image, DepthBuffer& depth, const Rect& clip, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                          Rgba color) {
  return rasterise(image, depth, clip, a, b, c, [&](int x, int y, float, float, float) { image.set(x, y, color); });
}

std::size_t fill_textured_triangle(Image& image, DepthBuffer& depth, const Rect& clip, const TexturedVertex& a,
                                   const TexturedVertex& b, const TexturedVertex& c, const TexturedPaint& paint) {
  // uv / w and 1 / w are linear in screen space; their ratio is the perspective-correct uv. With one
  // w (an orthographic camera) that is the affine uv, taken without a division per pixel.
  const glm::vec2 qa = a.uv * a.inv_w, qb = b.uv * b.inv_w, qc = c.uv * c.inv_w;
  const bool one_w = a.inv_w == b.inv_w && b.inv_w == c.inv_w;
  return rasterise(
      image, depth, clip, a.position, b.position, c.position, [&](int x, int y, float la, float lb, float lc) {
        const glm::vec2 uv = one_w ? la * a.uv + lb * b.uv + lc * c.uv
                                   : (la * qa + lb * qb + lc * qc) / (la * a.inv_w + lb * b.inv_w + lc * c.inv_w);
        image.set(x, y, shade(tint_srgb(sample_texture(paint.read, uv), paint.tint), paint.shade));
      });
}

void draw_line(Image& image, const Rect& clip, glm::vec2 a, glm::vec2 b, float width_px, Rgba color) {
  if (!finite(a) || !finite(b)) return;
  const float radius = 0.5f * width_px;
  const Rect r = clipped(clip, image.width, image.height);
  int y0, y1;
  pixel_span(std::min(a.y, b.y) - radius, std::max(a.y, b.y) + radius, r.y, r.y + r.height, y0, y1);
  for (int y = y0; y < y1; ++y) {
    float lo, hi;
    if (!capsule_row(a, b, radius, static_cast<float>(y) + 0.5f, lo, hi)) continue;
    int x0, x1;
    pixel_span(lo, hi, r.x, r.x + r.width, x0, x1);
    for (int x = x0; x < x1; ++x) image.set(x, y, color);
  }
}

void draw_disc(Image& image, const Rect& clip, glm::vec2 center, float radius_px, Rgba color) {
  draw_line(image, clip, center, center, 2 * radius_px, color);
}

void draw_square(Image& image, const Rect& clip, glm::vec2 center, float half_px, Rgba color) {
  if (!finite(center)) return;
  const Rect r = clipped(clip, image.width, image.height);
  int x0, x1, y0, y1;
  pixel_span(center.x - half_px, center.x + half_px, r.x, r.x + r.width, x0, x1);
  pixel_span(center.y - half_px, center.y + half_px, r.y, r.y + r.height, y0, y1);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) image.set(x, y, color);
}

float shade_factor(glm::vec3 normal) {
  static const glm::vec3 kLight = glm::normalize(glm::vec3(-0.4f, 0.6f, 0.7f));
  constexpr float kAmbient = 0.3f, kDiffuse = 0.7f;
  return kAmbient + kDiffuse * std::min(1.0f, std::fabs(glm::dot(normal, kLight)));
}

Rgba shade(Rgba base, float k) {
  auto channel = [k](std::uint8_t v) { return round_to_byte(std::min(255.0f, v * k)); };
  return {channel(base.r), channel(base.g), channel(base.b), base.a};
}

Rgba flat_shade(Rgba base, glm::vec3 normal) { return shade(base, shade_factor(normal)); }

void blend_over(Image& dst, const Image& layer, float opacity) {
  const float o = std::clamp(opacity, 0.0f, 1.0f);
  for (std::size_t i = 0; i + 3 < dst.rgba.size() && i + 3 < layer.rgba.size(); i += 4) {
    const std::uint8_t alpha = layer.rgba[i + 3];
    if (alpha == 0) continue;
    const float t = o * static_cast<float>(alpha) / 255.0f;
    for (int k = 0; k < 3; ++k) {
      const float v =
          static_cast<float>(dst.rgba[i + k]) + (static_cast<float>(layer.rgba[i + k]) - dst.rgba[i + k]) * t;
      dst.rgba[i + k] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
    }
  }
}

}  // namespace anim::render
