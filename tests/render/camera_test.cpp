// Tests of the preview camera: view bases, framing and projection.
#include "libanim/render/camera.h"

#include <random>

#include <gtest/gtest.h>

namespace anim::render {
namespace {

void expect_orthonormal(const ViewBasis& b) {
  EXPECT_NEAR(glm::length(b.right), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(b.up), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(b.right, b.up), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(b.up, b.back), 0.0f, 1e-6f);
  const glm::vec3 c = glm::cross(b.right, b.up);
  EXPECT_NEAR(glm::length(c - b.back), 0.0f, 1e-5f);  // right-handed
}

TEST(Camera, NamedViewsLookAlongTheirAxesWithYUp) {
  const ViewBasis front = view_basis(view_direction(ViewKind::kFront));
  EXPECT_EQ(front.right, glm::vec3(1, 0, 0));
  EXPECT_EQ(front.up, glm::vec3(0, 1, 0));
  const ViewBasis side = view_basis(view_direction(ViewKind::kSide));
  EXPECT_NEAR(glm::length(side.right - glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(side.up - glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
  // Straight down there is no +Y up: the far side (-Z) is at the top of the image.
  const ViewBasis top = view_basis(view_direction(ViewKind::kTop));
  EXPECT_NEAR(glm::length(top.up - glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(top.right - glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
  for (const ViewKind k : {ViewKind::kFront, ViewKind::kSide, ViewKind::kTop, ViewKind::kThreeQuarter})
    expect_orthonormal(view_basis(view_direction(k)));
  expect_orthonormal(view_basis({0, -3, 0}));
  expect_orthonormal(view_basis({0.2f, -1, 5}));
}

TEST(Camera, ProjectionPutsUpAtTheTopAndRightAtTheRight) {
  ScreenBounds b;
  const ViewBasis front = view_basis({0, 0, 1});
  b.add(front, {-1, -1, 0});
  b.add(front, {1, 1, 0});
  const OrthoCamera cam = frame_bounds(front, b, 100, 50, 5);
  const glm::vec3 centre = cam.project({0, 0, 0});
  EXPECT_FLOAT_EQ(centre.x, 50);
  EXPECT_FLOAT_EQ(centre.y, 25);
  EXPECT_LT(cam.project({0, 1, 0}).y, centre.y);  // +Y up: smaller row
  EXPECT_GT(cam.project({1, 0, 0}).x, centre.x);  // +X right in the front view
  EXPECT_GT(cam.project({0, 0, 1}).z, centre.z);  // nearer the camera: larger depth
  EXPECT_FLOAT_EQ(cam.pixels_per_unit, 20);       // the 2-unit square in the 40 rows left by the margin
}

// Property: framing on random points keeps every one of them inside the cell, margin kept.
TEST(Camera, FramingContainsEveryPointWithItsMargin) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> coord(-50, 50), size(16, 600);
  for (int trial = 0; trial < 200; ++trial) {
    const ViewBasis basis = view_basis({coord(rng), coord(rng), coord(rng) + 0.01f});
    std::vector<glm::vec3> points(1 + trial % 20);
    ScreenBounds b;
    for (glm::vec3& p : points) {
      p = {coord(rng), coord(rng), coord(rng)};
      b.add(basis, p);
    }
    const int w = static_cast<int>(size(rng)), h = static_cast<int>(size(rng));
    const float margin = 0.06f * static_cast<float>(std::min(w, h));
    const OrthoCamera cam = frame_bounds(basis, b, w, h, margin);
    for (const glm::vec3& p : points) {
      const glm::vec3 q = cam.project(p);
      EXPECT_GE(q.x, margin - 1e-2f);
      EXPECT_LE(q.x, static_cast<float>(w) - margin + 1e-2f);
      EXPECT_GE(q.y, margin - 1e-2f);
      EXPECT_LE(q.y, static_cast<float>(h) - margin + 1e-2f);
    }
  }
}

TEST(Camera, APointIsFramedInAUnitSquare) {
  ScreenBounds b;
  const ViewBasis front = view_basis({0, 0, 1});
  b.add(front, {3, 4, 5});
  const OrthoCamera cam = frame_bounds(front, b, 64, 64, 0);
  EXPECT_FLOAT_EQ(cam.pixels_per_unit, 64);
  EXPECT_FLOAT_EQ(cam.project({3, 4, 5}).x, 32);
}

}  // namespace
}  // namespace anim::render
