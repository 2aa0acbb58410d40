// The preview camera: an orthographic view along a direction, glTF's +Y up, framed on the screen-space
// bounds of a set of points (every pose of an animation, so that cells of a sheet are comparable).
// Invariants: a ViewBasis is right-handed and orthonormal (right x up = back); `back` points from the
// subject towards the camera. Projected x grows to the right, y downwards (image rows), depth towards
// the camera.
#pragma once

#include <glm/glm.hpp>

namespace anim::render {

enum class ViewKind {
  kFront,         // from +Z (glTF's front), looking down -Z
  kSide,          // from +X
  kTop,           // from +Y, image up is -Z
  kThreeQuarter,  // from (1, 0.6, 1): front, right side and a little from above
};

struct ViewBasis {
  glm::vec3 right{1, 0, 0};
  glm::vec3 up{0, 1, 0};
  glm::vec3 back{0, 0, 1};
};

// The direction from the subject to the camera of a named view.
glm::vec3 view_direction(ViewKind kind);

// The basis looking back along `toward_camera` (any non-zero length) with world +Y up; a direction
// within about 0.06 degrees of +Y or -Y uses -Z (resp. +Z) as image up instead.
ViewBasis view_basis(glm::vec3 toward_camera);

// Screen-space extents (along right and up) of what the camera must show.
struct ScreenBounds {
  float min_u = 0, max_u = 0, min_v = 0, max_v = 0;
  bool empty = true;
  void add(float u, float v);
  void add(const ViewBasis& basis, const glm::vec3& p) { add(glm::dot(p, basis.right), glm::dot(p, basis.up)); }
  void add(const ScreenBounds& other);
};

struct OrthoCamera {
  ViewBasis basis;
  glm::vec2 center_uv{0, 0};  // screen-space point drawn at the middle of the cell
  float pixels_per_unit = 1;
  int width = 1, height = 1;  // the cell, in pixels

  // (x, y, depth): pixel coordinates in the cell (pixel centres at +0.5) and depth (larger: nearer).
  glm::vec3 project(const glm::vec3& p) const {
    const float u = glm::dot(p, basis.right), v = glm::dot(p, basis.up);
    return {0.5f * static_cast<float>(width) + (u - center_uv.x) * pixels_per_unit,
            0.5f * static_cast<float>(height) - (v - center_uv.y) * pixels_per_unit, glm::dot(p, basis.back)};
  }
};

// The camera that shows `bounds` whole in a width x height cell, `margin_px` from every edge (at
// least one pixel of drawing room is kept), the same scale on both axes. Empty or point bounds frame
// a unit square around their centre.
OrthoCamera frame_bounds(const ViewBasis& basis, const ScreenBounds& bounds, int width, int height, float margin_px);

}  // namespace anim::render
