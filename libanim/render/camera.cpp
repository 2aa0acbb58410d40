// View directions, view bases and framing for the preview's orthographic camera.
#include "libanim/render/camera.h"

#include <algorithm>
#include <cmath>

namespace anim::render {

glm::vec3 view_direction(ViewKind kind) {
  switch (kind) {
    case ViewKind::kFront:
      return {0, 0, 1};
    case ViewKind::kSide:
      return {1, 0, 0};
    case ViewKind::kTop:
      return {0, 1, 0};
    case ViewKind::kThreeQuarter:
      return {1, 0.6f, 1};
  }
  return {0, 0, 1};
}

ViewBasis view_basis(glm::vec3 toward_camera) {
  ViewBasis b;
  b.back = glm::normalize(toward_camera);
  // Looking straight down (or up) there is no "up" from +Y: the far side (-Z) goes to the top.
  glm::vec3 world_up(0, 1, 0);
  if (std::fabs(b.back.y) > 0.999999f) world_up = b.back.y > 0 ? glm::vec3(0, 0, -1) : glm::vec3(0, 0, 1);
  b.right = glm::normalize(glm::cross(world_up, b.back));
  b.up = glm::cross(b.back, b.right);
  return b;
}

void ScreenBounds::add(float u, float v) {
  if (empty) {
    min_u = max_u = u;
    min_v = max_v = v;
    empty = false;
    return;
  }
  min_u = std::min(min_u, u);
  max_u = std::max(max_u, u);
  min_v = std::min(min_v, v);
  max_v = std::max(max_v, v);
}

void ScreenBounds::add(const ScreenBounds& other) {
  if (other.empty) return;
  add(other.min_u, other.min_v);
  add(other.max_u, other.max_v);
}

OrthoCamera frame_bounds(const ViewBasis& basis, const ScreenBounds& bounds, int width, int height, float margin_px) {
  OrthoCamera camera;
  camera.basis = basis;
  camera.width = width;
  camera.height = height;
  float extent_u = 1, extent_v = 1;
  if (!bounds.empty) {
    camera.center_uv = {0.5f * (bounds.min_u + bounds.max_u), 0.5f * (bounds.min_v + bounds.max_v)};
    extent_u = bounds.max_u - bounds.min_u;
    extent_v = bounds.max_v - bounds.min_v;
    // A flat or point subject: frame its larger extent, or a unit square around a point.
    const float largest = std::max(extent_u, extent_v);
    if (!(largest > 0)) extent_u = extent_v = 1;
  }
  const float room_u = std::max(1.0f, static_cast<float>(width) - 2 * margin_px);
  const float room_v = std::max(1.0f, static_cast<float>(height) - 2 * margin_px);
  const float su = extent_u > 0 ? room_u / extent_u : INFINITY;
  const float sv = extent_v > 0 ? room_v / extent_v : INFINITY;
  camera.pixels_per_unit = std::min(su, sv);
  return camera;
}

}  // namespace anim::render
