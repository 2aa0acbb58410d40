// Tests of the preview op: what it draws is where libanim's own FK, skinning (through a skin bake)
// and the camera maths put it; a sheet's cell is the single-instant preview; every rejection.
#include "libanim/ops/preview.h"

#include <cstring>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/uri.h"
#include "libanim/ops/bake_skin.h"
#include "libanim/render/image_decode.h"
#include "libanim/render/png.h"
#include "libanim/render/raster.h"
#include "libanim/sample/pose.h"
#include "tests/support/assets.h"
#include "tests/support/jpeg_encode.h"
#include "tests/support/preview_scenes.h"

namespace anim {
namespace {

using render::Image;
using render::Rgba;

constexpr Rgba kBackground{244, 244, 240, 255};  // the op's background
constexpr Rgba kBone{235, 120, 30, 255};         // the op's bone colour

Document parse_json_doc(const nlohmann::ordered_json& j) {
  const std::string text = j.dump();
  auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                            [](const std::string&) -> Result<Bytes> { return io_error("no files"); });
  EXPECT_TRUE(doc) << (doc ? "" : doc.error().message);
  return doc ? std::move(*doc) : Document{};
}

std::string data_uri_of(const std::vector<float>& floats) {
  std::vector<std::uint8_t> bytes(floats.size() * 4);
  std::memcpy(bytes.data(), floats.data(), bytes.size());
  return make_data_uri("application/octet-stream", bytes);
}

// Root (at the origin) with one child Tip one unit up; "Swing" turns Root 90 degrees about +Z over
// one second (or `end_s`), so the bone points up at 0 s and along -X at 1 s.
Document one_bone_rig(float end_s = 1) {
  const float s = 0.70710678f;
  const std::vector<float> data{0, end_s, 0, 0, 0, 1, 0, 0, s, s};  // times 0, end; rotations (x, y, z, w)
  return parse_json_doc(
      {{"asset", {{"version", "2.0"}}},
       {"scene", 0},
       {"scenes", {{{"nodes", {0}}}}},
       {"nodes", {{{"name", "Root"}, {"children", {1}}}, {{"name", "Tip"}, {"translation", {0, 1, 0}}}}},
       {"buffers", {{{"byteLength", 40}, {"uri", data_uri_of(data)}}}},
       {"bufferViews",
        {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 8}},
         {{"buffer", 0}, {"byteOffset", 8}, {"byteLength", 32}}}},
       {"accessors",
        {{{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {end_s}}},
         {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}}}},
       {"animations",
        {{{"name", "Swing"},
          {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}}},
          {"samplers", {{{"input", 0}, {"output", 1}}}}}}}});
}

// Nodes that draw nothing: a light and a camera far from the triangle (as exporters write them, plain
// nodes), and an empty node.
enum class FarNodes { kNone, kLightAndCamera };

// One triangle mesh, no skin, no animation.
Document static_triangle(FarNodes far = FarNodes::kNone) {
  const std::vector<float> positions{0, 0, 0, 1, 0, 0, 0, 1, 0};
  nlohmann::ordered_json nodes = {{{"mesh", 0}, {"translation", {5, 0, 0}}}};
  nlohmann::ordered_json roots = {0};
  if (far == FarNodes::kLightAndCamera) {
    nodes.push_back({{"name", "Light"}, {"translation", {0, 6, 9}}});
    nodes.push_back({{"name", "Camera"}, {"translation", {0, 5, 29}}});
    nodes.push_back({{"name", "Empty"}, {"translation", {-20, 0, 0}}});
    roots = {0, 1, 2, 3};
  }
  return parse_json_doc({{"asset", {{"version", "2.0"}}},
                         {"scene", 0},
                         {"scenes", {{{"nodes", roots}}}},
                         {"nodes", nodes},
                         {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
                         {"buffers", {{{"byteLength", 36}, {"uri", data_uri_of(positions)}}}},
                         {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}}},
                         {"accessors",
                          {{{"bufferView", 0},
                            {"componentType", 5126},
                            {"count", 3},
                            {"type", "VEC3"},
                            {"min", {0, 0, 0}},
                            {"max", {1, 1, 0}}}}}});
}

Image crop(const Image& image, const render::Rect& r) {
  Image out(r.width, r.height, Rgba{});
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) out.set(x, y, image.at(r.x + x, r.y + y));
  return out;
}

PreviewReport must_preview(const Document& doc, const PreviewOptions& o) {
  auto r = preview(doc, o);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? std::move(*r) : PreviewReport{};
}

TEST(Preview, AOneBoneRigTurnedNinetyDegreesDrawsItsBoneAlongTheImageXAxis) {
  const Document doc = one_bone_rig();
  PreviewOptions o;
  o.frames = 2;
  o.view = render::ViewKind::kFront;
  o.draw = PreviewDraw::kSkeleton;
  const PreviewReport r = must_preview(doc, o);
  ASSERT_EQ(r.times_s, (std::vector<double>{0, 1}));
  ASSERT_EQ(r.joints, (std::vector<int>{0, 1}));
  ASSERT_EQ(r.columns, 2);
  EXPECT_EQ(r.image.width, 512);
  EXPECT_EQ(r.image.height, 256);
  // 0 s, cell 0: the tip straight above the root.
  const glm::vec2 root0 = r.joint_pixels[0][0], tip0 = r.joint_pixels[0][1];
  EXPECT_NEAR(tip0.x, root0.x, 1e-3f);
  EXPECT_LT(tip0.y, root0.y - 50);
  // 1 s, cell 1 (x from 256): the tip to the left of the root at its height (+Z turns +Y to -X).
  const glm::vec2 root1 = r.joint_pixels[1][0], tip1 = r.joint_pixels[1][1];
  EXPECT_GE(tip1.x, 256);
  EXPECT_NEAR(tip1.y, root1.y, 1e-3f);
  EXPECT_LT(tip1.x, root1.x - 50);
  EXPECT_NEAR(root1.x - tip1.x, root0.y - tip0.y, 1e-3f);  // one scale for every pose
  // The bone's pixels: halfway along it, the bone colour; where the upright bone was, not.
  const glm::vec2 mid1 = 0.5f * (root1 + tip1), mid0 = 0.5f * (root0 + tip0);
  EXPECT_EQ(r.image.at(static_cast<int>(mid1.x), static_cast<int>(mid1.y)), kBone);
  EXPECT_EQ(r.image.at(static_cast<int>(mid0.x), static_cast<int>(mid0.y)), kBone);
  EXPECT_NE(r.image.at(static_cast<int>(mid0.x) + 256, static_cast<int>(mid0.y)), kBone);
  EXPECT_NE(r.image.at(static_cast<int>(mid1.x) - 256, static_cast<int>(mid1.y)), kBone);
}

TEST(Preview, JointsAreWhereLibanimsFkPutsThemAndInsideTheirCells) {
  const Document doc = test::load_asset(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  PreviewOptions o;
  o.frames = 6;
  o.columns = 3;
  const PreviewReport r = must_preview(doc, o);
  ASSERT_EQ(r.joint_world.size(), 6u);
  auto tree = read_node_tree(doc);
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(tree && clip);
  const float margin = 0.06f * 256;
  for (std::size_t f = 0; f < 6; ++f) {
    Pose pose = rest_pose(*tree);
    apply_clip(*clip, static_cast<float>(r.times_s[f]), pose);
    std::vector<glm::mat4> world;
    local_to_world(tree->parents, pose.local, world);
    const render::Rect cell = preview_cell(o, r.columns, f);
    for (std::size_t j = 0; j < r.joints.size(); ++j) {
      const glm::vec3 expected(world[r.joints[j]][3]);
      EXPECT_LT(glm::length(r.joint_world[f][j] - expected), 1e-4f) << f << " " << j;
      const glm::vec3 q = r.framing.camera.project(expected);
      const glm::vec2 px(q.x + static_cast<float>(cell.x), q.y + static_cast<float>(cell.y));
      EXPECT_LT(glm::length(r.joint_pixels[f][j] - px), 1e-2f);
      EXPECT_GE(px.x, static_cast<float>(cell.x) + margin - 0.01f);
      EXPECT_LE(px.x, static_cast<float>(cell.x + cell.width) - margin + 0.01f);
      EXPECT_GE(px.y, static_cast<float>(cell.y) + margin - 0.01f);
      EXPECT_LE(px.y, static_cast<float>(cell.y + cell.height) - margin + 0.01f);
    }
  }
}

TEST(Preview, ACellOfASheetIsTheSingleInstantPreviewAtItsTime) {
  const Document doc = test::load_asset(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  PreviewOptions o;
  o.frames = 5;
  o.columns = 3;
  o.width = 96;
  o.height = 128;
  const PreviewReport sheet = must_preview(doc, o);
  for (const std::size_t k : {std::size_t{0}, std::size_t{3}}) {
    PreviewOptions one = o;
    one.frames.reset();
    one.times_s = {sheet.times_s[k]};
    one.framing = sheet.framing;
    const PreviewReport single = must_preview(doc, one);
    ASSERT_EQ(single.image.width, 96);
    EXPECT_EQ(single.image.rgba, crop(sheet.image, preview_cell(o, sheet.columns, k)).rgba) << k;
  }
  // Framed on its own pose alone, the single instant is drawn larger: the framing is the union.
  PreviewOptions alone = o;
  alone.frames.reset();
  alone.times_s = {sheet.times_s[3]};
  EXPECT_GE(must_preview(doc, alone).framing.camera.pixels_per_unit, sheet.framing.camera.pixels_per_unit);
}

TEST(Preview, AMeshCellCoversTheProjectedSilhouetteOfTheSkinnedVertices) {
  const Document doc = test::load_asset(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  const double t = 0.7;
  PreviewOptions o;
  o.times_s = {t};
  o.draw = PreviewDraw::kMesh;
  const PreviewReport r = must_preview(doc, o);
  // The skinned vertices by another path: bake-skin at the instant, then its meshes in world space.
  Document baked = doc;
  BakeSkinOptions bake;
  bake.animation = "0";
  bake.time_s = t;
  ASSERT_TRUE(bake_skin(baked, bake));
  auto tree = read_node_tree(baked);
  ASSERT_TRUE(tree);
  const std::vector<glm::mat4> world = world_matrices(*tree);
  std::size_t checked = 0;
  float lo_x = 1e9f, hi_x = -1e9f, lo_y = 1e9f, hi_y = -1e9f;
  for (std::size_t n = 0; n < baked.json["nodes"].size(); ++n) {
    if (!baked.json["nodes"][n].contains("mesh")) continue;
    const int mesh = baked.json["nodes"][n]["mesh"].get<int>();
    for (const auto& prim : baked.json["meshes"][mesh]["primitives"]) {
      auto positions = read_accessor_floats(baked, prim["attributes"]["POSITION"].get<int>());
      ASSERT_TRUE(positions);
      for (std::size_t v = 0; v + 2 < positions->size(); v += 3) {
        const glm::vec3 p(world[n] * glm::vec4((*positions)[v], (*positions)[v + 1], (*positions)[v + 2], 1));
        const glm::vec3 q = r.framing.camera.project(p);
        lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x), lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
        // A vertex on the silhouette may fall just outside every triangle's pixel centres: one
        // pixel of tolerance.
        bool covered = false;
        for (int dy = -1; dy <= 1 && !covered; ++dy)
          for (int dx = -1; dx <= 1 && !covered; ++dx) {
            const int x = static_cast<int>(std::floor(q.x)) + dx, y = static_cast<int>(std::floor(q.y)) + dy;
            covered = x >= 0 && y >= 0 && x < 256 && y < 256 && !(r.image.at(x, y) == kBackground);
          }
        EXPECT_TRUE(covered) << "vertex " << v / 3 << " at " << q.x << "," << q.y;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 3000u);
  // And nothing drawn outside the vertices' projected box (but the time label and the cell border).
  for (int y = 20; y < 255; ++y)
    for (int x = 0; x < 255; ++x)
      if (!(r.image.at(x, y) == kBackground)) {
        EXPECT_TRUE(x >= lo_x - 1 && x <= hi_x + 1 && y >= lo_y - 1 && y <= hi_y + 1) << x << "," << y;
      }
}

TEST(Preview, AFileWithNoSkinAndNoAnimationPreviewsItsStaticMesh) {
  const Document doc = static_triangle();
  PreviewOptions o;
  const PreviewReport r = must_preview(doc, o);
  EXPECT_TRUE(r.times_s.empty());
  EXPECT_EQ(r.animation, -1);
  EXPECT_EQ(r.image.width, 256);
  EXPECT_EQ(r.triangles, 1u);
  std::size_t mesh_pixels = 0;
  for (int y = 20; y < 255; ++y)
    for (int x = 0; x < 255; ++x) mesh_pixels += !(r.image.at(x, y) == kBackground);
  EXPECT_GT(mesh_pixels, 5000u);  // the triangle fills about half the framed square
  // The static file cannot take instants.
  o.times_s = {0.5};
  const auto refused = preview(doc, o);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("needs an animation"), std::string::npos);
}

// The box around every pixel that is not the background (the label's rows left out).
render::Rect drawn_box(const Image& image, const render::Rect& cell) {
  int x0 = cell.x + cell.width, y0 = cell.y + cell.height, x1 = cell.x - 1, y1 = cell.y - 1;
  for (int y = cell.y + 20; y < cell.y + cell.height - 1; ++y)
    for (int x = cell.x; x < cell.x + cell.width - 1; ++x)
      if (!(image.at(x, y) == kBackground))
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

TEST(Preview, NodesThatDrawNothingTakeNoPartInTheFraming) {
  // A light, a camera and an empty node far away change no pixel: the triangle is framed alone,
  // in every mode.
  for (const PreviewDraw draw : {PreviewDraw::kBoth, PreviewDraw::kMesh, PreviewDraw::kSkeleton}) {
    PreviewOptions o;
    o.draw = draw;
    const PreviewReport alone = must_preview(static_triangle(), o);
    const PreviewReport with_far = must_preview(static_triangle(FarNodes::kLightAndCamera), o);
    EXPECT_EQ(with_far.framing.camera.pixels_per_unit, alone.framing.camera.pixels_per_unit);
    EXPECT_EQ(with_far.image.rgba, alone.image.rgba) << static_cast<int>(draw);
    EXPECT_EQ(with_far.joints, (std::vector<int>{0}));  // the mesh node; no light, camera or empty node
  }
  // InterpolationTest's cubes fill the cell, although its Light and Camera nodes are 10 and 29 units
  // away (they left the cubes in a corner, a fifth of the cell tall).
  const Document doc = test::load_asset(test::asset("InterpolationTest/glTF-Binary/InterpolationTest.glb"));
  PreviewOptions o;
  o.animation = "0";
  o.frames = 1;
  o.draw = PreviewDraw::kMesh;
  const PreviewReport mesh = must_preview(doc, o);
  const render::Rect box = drawn_box(mesh.image, {0, 0, 256, 256});
  EXPECT_GT(std::max(box.width, box.height), 256 * 3 / 4) << box.width << "x" << box.height;
  EXPECT_LT(std::abs((box.x + box.width / 2) - 128), 16) << box.x << " " << box.width;  // centred
  EXPECT_LT(std::abs((box.y + box.height / 2) - 138), 16) << box.y << " " << box.height;
  // With the skeleton the joints are the cubes' nodes, inside the cubes: the same scale, near enough.
  o.draw = PreviewDraw::kBoth;
  EXPECT_GT(must_preview(doc, o).framing.camera.pixels_per_unit, 0.95f * mesh.framing.camera.pixels_per_unit);
}

TEST(Preview, AMeshThatEnclosesTheRestIsLeftOutAndHideAndOnlyChooseTheRest) {
  const Document doc = parse_json_doc(test::sky_box_scene());
  const PreviewReport triangle = must_preview(static_triangle(), PreviewOptions{});
  // The sky box is left out: the triangle alone, framed alone, pixel for pixel.
  const PreviewReport r = must_preview(doc, PreviewOptions{});
  EXPECT_EQ(r.left_out, (std::vector<int>{1}));
  EXPECT_EQ(r.joints, (std::vector<int>{0}));
  EXPECT_EQ(r.image.rgba, triangle.image.rgba);
  // Named by `only`, it is drawn: the outside of a box.
  PreviewOptions o;
  o.only = {"Sky"};
  const PreviewReport sky = must_preview(doc, o);
  EXPECT_TRUE(sky.left_out.empty());
  EXPECT_EQ(sky.joints, (std::vector<int>{1}));
  EXPECT_NE(sky.image.rgba, triangle.image.rgba);
  // Hidden by a glob, or the triangle hidden by its index (a lone mesh encloses nothing).
  o = PreviewOptions{};
  o.hide = {"Sk?"};
  const PreviewReport hidden = must_preview(doc, o);
  EXPECT_TRUE(hidden.left_out.empty());
  EXPECT_EQ(hidden.image.rgba, triangle.image.rgba);
  o.hide = {"0"};
  const PreviewReport no_triangle = must_preview(doc, o);
  EXPECT_TRUE(no_triangle.left_out.empty());
  EXPECT_EQ(no_triangle.image.rgba, sky.image.rgba);
  // A lone skinned character is no sky, although its mesh encloses its joints.
  PreviewOptions walk;
  walk.animation = "Walk";
  walk.draw = PreviewDraw::kMesh;
  EXPECT_TRUE(must_preview(test::load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf"), walk).left_out.empty());
  // A skeleton-only preview leaves no mesh out.
  o = PreviewOptions{};
  o.draw = PreviewDraw::kSkeleton;
  EXPECT_TRUE(must_preview(doc, o).left_out.empty());
  // Patterns that match nothing, or leave nothing.
  const std::pair<std::vector<std::string>, std::vector<std::string>> refused[] = {
      {{"Nope"}, {}}, {{}, {"7"}}, {{"*"}, {}}};
  const char* messages[] = {"`hide`: no node matches 'Nope'", "`only`: no node matches '7' (and 7 is not a node index",
                            "`hide` and `only` leave nothing to draw"};
  for (std::size_t i = 0; i < 3; ++i) {
    PreviewOptions bad;
    bad.hide = refused[i].first;
    bad.only = refused[i].second;
    const auto e = preview(doc, bad);
    ASSERT_FALSE(e) << i;
    EXPECT_EQ(e.error().code, ErrorCode::kUsage);
    EXPECT_NE(e.error().message.find(messages[i]), std::string::npos) << e.error().message;
  }
}

TEST(Preview, ARootMarkerIsItsSquareAloneUnlessTheSkeletonIsDrawnAlone) {
  // Root on the ground, Hips one unit up with two legs: Root -> Hips is a root marker's bone.
  const Document doc = parse_json_doc({{"asset", {{"version", "2.0"}}},
                                       {"scene", 0},
                                       {"scenes", {{{"nodes", {0}}}}},
                                       {"nodes",
                                        {{{"name", "Root"}, {"children", {1}}},
                                         {{"name", "Hips"}, {"translation", {0, 1, 0}}, {"children", {2, 3}}},
                                         {{"name", "Leg_L"}, {"translation", {0.4, -0.8, 0}}},
                                         {{"name", "Leg_R"}, {"translation", {-0.4, -0.8, 0}}}}}});
  constexpr Rgba kRoot{30, 140, 50, 255};
  for (const PreviewDraw draw : {PreviewDraw::kBoth, PreviewDraw::kSkeleton}) {
    PreviewOptions o;
    o.view = render::ViewKind::kFront;
    o.draw = draw;
    const PreviewReport r = must_preview(doc, o);
    ASSERT_EQ(r.joints, (std::vector<int>{0, 1, 2, 3}));
    const auto& at = r.joint_pixels[0];
    auto pixel = [&](const glm::vec2& p) { return r.image.at(static_cast<int>(p.x), static_cast<int>(p.y)); };
    EXPECT_EQ(pixel(at[0]), kRoot);                          // the root's square, always
    EXPECT_EQ(pixel(0.5f * (at[1] + at[2])), kBone);         // a leg, always
    const Rgba marker_bone = pixel(0.5f * (at[0] + at[1]));  // halfway from the hips to the root
    if (draw == PreviewDraw::kSkeleton)
      EXPECT_EQ(marker_bone, kBone);
    else
      EXPECT_EQ(marker_bone, kBackground);
  }
  // A plain chain (the one-bone rig: Root -> Tip, no branch) keeps its bone over the meshes too.
  PreviewOptions o;
  o.frames = 1;
  o.view = render::ViewKind::kFront;
  const PreviewReport chain = must_preview(one_bone_rig(), o);
  const glm::vec2 mid = 0.5f * (chain.joint_pixels[0][0] + chain.joint_pixels[0][1]);
  EXPECT_EQ(chain.image.at(static_cast<int>(mid.x), static_cast<int>(mid.y)), kBone);
}

TEST(Preview, StripPutsEveryPoseInOneImageFadingToTheLast) {
  const Document doc = one_bone_rig();
  PreviewOptions o;
  o.frames = 3;
  o.layout = PreviewLayout::kStrip;
  o.view = render::ViewKind::kFront;
  o.draw = PreviewDraw::kSkeleton;
  o.width = 600;
  o.height = 200;
  const PreviewReport r = must_preview(doc, o);
  EXPECT_EQ(r.image.width, 600);
  EXPECT_EQ(r.image.height, 200);
  // Poses side by side, left to right: the swinging tip moves the pose's middle towards -X, so the
  // strip is seen from behind (from -Z), where -X is to the right; each root further right.
  EXPECT_TRUE(r.turned);
  EXPECT_LT(r.joint_pixels[0][0].x + 10, r.joint_pixels[1][0].x);
  EXPECT_LT(r.joint_pixels[1][0].x + 10, r.joint_pixels[2][0].x);
  EXPECT_GT(r.joint_pixels[2][1].x, r.joint_pixels[2][0].x + 50);  // the tip swung to -X, drawn to the right
  // The first pose's time under it: label ink below its lowest joint, nearer it than the next pose.
  constexpr Rgba kLabel{40, 40, 40, 255};
  const glm::vec2 root0 = r.joint_pixels[0][0];
  const float below = std::max(root0.y, r.joint_pixels[0][1].y);
  std::size_t ink = 0, ink_above = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 600; ++x)
      if (r.image.at(x, y) == kLabel) {
        const bool near_first = std::fabs(static_cast<float>(x) - root0.x) < 30;
        ink += near_first && static_cast<float>(y) > below;
        ink_above += static_cast<float>(y) < below;
      }
  EXPECT_GT(ink, 20u);
  EXPECT_EQ(ink_above, 0u);  // no label at the top any more
  // The last pose in full colour, the first faded towards the background.
  const glm::vec2 mid_last = 0.5f * (r.joint_pixels[2][0] + r.joint_pixels[2][1]);
  const glm::vec2 mid_first = 0.5f * (r.joint_pixels[0][0] + r.joint_pixels[0][1]);
  EXPECT_EQ(r.image.at(static_cast<int>(mid_last.x), static_cast<int>(mid_last.y)), kBone);
  const Rgba faded = r.image.at(static_cast<int>(mid_first.x), static_cast<int>(mid_first.y));
  EXPECT_GT(faded.b, kBone.b + 100);  // a quarter of the bone over the light background
  EXPECT_LT(faded.b, kBackground.b);
}

TEST(Preview, AStripOfPosesInPlaceRunsTheWayTheSubjectFaces) {
  // The walker's clip keeps its place and it faces +Z (glTF's front): from the three-quarter view +Z
  // points left, so the strip is turned; from the opposite view it is not.
  const Document doc = test::load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf");
  PreviewOptions o;
  o.animation = "Walk";
  o.frames = 3;
  o.layout = PreviewLayout::kStrip;
  o.width = 512;
  o.height = 128;
  const PreviewReport r = must_preview(doc, o);
  EXPECT_TRUE(r.turned);
  EXPECT_LT(r.joint_pixels[0][0].x, r.joint_pixels[2][0].x);
  o.view_direction = glm::vec3(-1, 0.6f, -1);
  const PreviewReport back = must_preview(doc, o);
  EXPECT_FALSE(back.turned);
  EXPECT_EQ(back.image.rgba, r.image.rgba);  // the same picture: the turned view is this one
  // A sheet is never turned.
  o.layout = PreviewLayout::kSheet;
  o.view_direction.reset();
  EXPECT_FALSE(must_preview(doc, o).turned);
}

// The static triangle with a material and, when given, one COLOR_0 (linear RGB) on every vertex.
Document coloured_triangle(const nlohmann::ordered_json& material, const std::vector<float>& vertex_rgb = {}) {
  std::vector<float> data{0, 0, 0, 1, 0, 0, 0, 1, 0};
  nlohmann::ordered_json attributes = {{"POSITION", 0}};
  nlohmann::ordered_json accessors = {{{"bufferView", 0},
                                       {"componentType", 5126},
                                       {"count", 3},
                                       {"type", "VEC3"},
                                       {"min", {0, 0, 0}},
                                       {"max", {1, 1, 0}}}};
  nlohmann::ordered_json views = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}};
  if (!vertex_rgb.empty()) {
    for (int v = 0; v < 3; ++v) data.insert(data.end(), vertex_rgb.begin(), vertex_rgb.end());
    attributes["COLOR_0"] = 1;
    accessors.push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
    views.push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 36}});
  }
  nlohmann::ordered_json prim = {{"attributes", attributes}};
  if (!material.is_null()) prim["material"] = 0;
  nlohmann::ordered_json j = {{"asset", {{"version", "2.0"}}},
                              {"scene", 0},
                              {"scenes", {{{"nodes", {0}}}}},
                              {"nodes", {{{"mesh", 0}}}},
                              {"meshes", {{{"primitives", {prim}}}}},
                              {"buffers", {{{"byteLength", data.size() * 4}, {"uri", data_uri_of(data)}}}},
                              {"bufferViews", views},
                              {"accessors", accessors}};
  if (!material.is_null()) j["materials"] = nlohmann::ordered_json::array({material});
  if (material.contains("pbrMetallicRoughness") && material["pbrMetallicRoughness"].contains("baseColorTexture")) {
    const std::vector<std::uint8_t> png = render::encode_png(Image(1, 1, Rgba{0, 0, 255, 255})).value();
    j["images"] = {{{"uri", make_data_uri("image/png", png)}}};
    j["textures"] = {{{"source", 0}}};
  }
  return parse_json_doc(j);
}

// The colours drawn in the cell, but the background, the label rows and the border.
std::set<std::tuple<int, int, int>> colours_drawn(const Image& image) {
  std::set<std::tuple<int, int, int>> out;
  for (int y = 20; y < image.height - 1; ++y)
    for (int x = 0; x < image.width - 1; ++x)
      if (const Rgba c = image.at(x, y); !(c == kBackground)) out.insert({c.r, c.g, c.b});
  return out;
}

TEST(Preview, EachPrimitiveIsDrawnInItsBaseColourAndVertexColours) {
  PreviewOptions o;
  o.draw = PreviewDraw::kMesh;
  o.view = render::ViewKind::kFront;  // the triangle faces the camera: one shade
  auto red = nlohmann::ordered_json{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}}}};
  const auto factor = colours_drawn(must_preview(coloured_triangle(red), o).image);
  ASSERT_EQ(factor.size(), 1u);
  const auto [r, g, b] = *factor.begin();
  EXPECT_GT(r, 150);
  EXPECT_EQ(g, 0);
  EXPECT_EQ(b, 0);
  // COLOR_0 times the factor: (1, 1, 0) x (0, 1, 1) is green; linear 0.2 is sRGB 124 before shading.
  auto yellow = nlohmann::ordered_json{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 0, 1}}}}};
  const auto mixed = colours_drawn(must_preview(coloured_triangle(yellow, {0, 1, 1}), o).image);
  ASSERT_EQ(mixed.size(), 1u);
  EXPECT_EQ(std::get<0>(*mixed.begin()), 0);
  EXPECT_EQ(std::get<1>(*mixed.begin()), r);  // the same shade of a full channel
  EXPECT_EQ(std::get<2>(*mixed.begin()), 0);
  const auto dim = colours_drawn(must_preview(coloured_triangle(nullptr, {0.2f, 0.2f, 0.2f}), o).image);
  ASSERT_EQ(dim.size(), 1u);
  EXPECT_NEAR(std::get<0>(*dim.begin()), std::lround(124.0 * r / 255.0), 1);
  // No material: the default colour. A factor beside a base-colour texture that the primitive has no
  // TEXCOORD_0 for: the factor, with a warning.
  const auto plain = colours_drawn(must_preview(coloured_triangle(nullptr), o).image);
  auto textured = nlohmann::ordered_json{
      {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}, {"baseColorTexture", {{"index", 0}}}}}};
  const PreviewReport no_uv = must_preview(coloured_triangle(textured), o);
  EXPECT_EQ(colours_drawn(no_uv.image), factor);
  ASSERT_EQ(no_uv.warnings.size(), 1u);
  EXPECT_NE(no_uv.warnings[0].message.find("TEXCOORD_0"), std::string::npos) << no_uv.warnings[0].message;
  EXPECT_NE(plain, factor);
  // Deterministic bytes.
  EXPECT_EQ(must_preview(coloured_triangle(yellow, {0, 1, 1}), o).png,
            must_preview(coloured_triangle(yellow, {0, 1, 1}), o).png);
}

// Where a textured quad's image comes from.
enum class ImageIn { kBufferView, kDataUri };

// A unit quad facing +Z (x right, y up) with texture coordinates (0, 0) at its top-left corner to
// (`uv_extent`, `uv_extent`) at its bottom-right, its material's base colour texture `image` with
// `sampler` (a glTF sampler object; null: none), times `factor`.
Document textured_quad(const std::vector<std::uint8_t>& image, ImageIn in, const nlohmann::ordered_json& sampler,
                       float uv_extent = 1, const std::vector<float>& factor = {1, 1, 1, 1},
                       const nlohmann::ordered_json& texture_info = {{"index", 0}}) {
  const float e = uv_extent;
  const std::vector<float> floats{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  // positions
                                  0, e, e, e, e, 0, 0, 0};             // texture coordinates
  const std::vector<std::uint16_t> indices{0, 1, 2, 0, 2, 3};
  std::vector<std::uint8_t> bytes(floats.size() * 4 + indices.size() * 2);
  std::memcpy(bytes.data(), floats.data(), floats.size() * 4);
  std::memcpy(bytes.data() + floats.size() * 4, indices.data(), indices.size() * 2);
  nlohmann::ordered_json views = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                                  {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 32}},
                                  {{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 12}}};
  nlohmann::ordered_json images;
  const std::string mime = image.size() > 1 && image[0] == 0xFF ? "image/jpeg" : "image/png";
  if (in == ImageIn::kBufferView) {
    while (bytes.size() % 4 != 0) bytes.push_back(0);
    views.push_back({{"buffer", 0}, {"byteOffset", bytes.size()}, {"byteLength", image.size()}});
    bytes.insert(bytes.end(), image.begin(), image.end());
    images = {{{"bufferView", 3}, {"mimeType", mime}}};
  } else {
    images = {{{"uri", make_data_uri(mime, image)}}};
  }
  nlohmann::ordered_json texture = {{"source", 0}};
  nlohmann::ordered_json j = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes",
       {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}}},
      {"materials",
       nlohmann::ordered_json::array(
           {{{"pbrMetallicRoughness", {{"baseColorFactor", factor}, {"baseColorTexture", texture_info}}}}})},
      {"images", images},
      {"buffers", {{{"byteLength", bytes.size()}, {"uri", make_data_uri("application/octet-stream", bytes)}}}},
      {"bufferViews", views},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 4},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}}};
  if (!sampler.is_null()) {
    j["samplers"] = nlohmann::ordered_json::array({sampler});
    texture["sampler"] = 0;
  }
  j["textures"] = nlohmann::ordered_json::array({texture});
  return parse_json_doc(j);
}

constexpr Rgba kRed{255, 0, 0, 255}, kGreen{0, 255, 0, 255}, kBlue{0, 0, 255, 255}, kYellow{255, 255, 0, 255};

// Red, green over blue, yellow: `block` texels each.
Image quadrant_image(int block) {
  Image image(2 * block, 2 * block, Rgba{});
  for (int y = 0; y < 2 * block; ++y)
    for (int x = 0; x < 2 * block; ++x)
      image.set(x, y, y < block ? (x < block ? kRed : kGreen) : (x < block ? kBlue : kYellow));
  return image;
}

const nlohmann::ordered_json kNearest = {{"magFilter", 9728}, {"minFilter", 9728}};

// The quad drawn from the front, alone, in a 128x128 cell; `at(fx, fy)` is the pixel at the fraction
// (fx, fy) of the way from the quad's top-left corner to its bottom-right, projected with the
// report's camera.
struct DrawnQuad {
  PreviewReport report;
  Rgba at(float fx, float fy) const {
    const glm::vec3 p = report.framing.camera.project({fx, 1 - fy, 0});
    return report.image.at(static_cast<int>(p.x), static_cast<int>(p.y));
  }
  float width_px() const { return report.framing.camera.pixels_per_unit; }
};

DrawnQuad draw_quad(const Document& doc) {
  PreviewOptions o;
  o.draw = PreviewDraw::kMesh;
  o.view = render::ViewKind::kFront;
  o.width = o.height = 128;
  return {must_preview(doc, o)};
}

Rgba front_shade(Rgba c) { return render::flat_shade(c, {0, 0, 1}); }

TEST(Preview, ATexturedQuadShowsItsTexturesColoursWhereTheyBelong) {
  // A 4x4 PNG (2x2 texels a quadrant) in a bufferView, and a 16x16 JPEG as a data URI, both nearest.
  const auto png = render::encode_png(quadrant_image(2)).value();
  const auto jpeg = test::encode_jpeg(quadrant_image(8));
  for (const auto& [bytes, in, tolerance] :
       {std::tuple{png, ImageIn::kBufferView, 0}, std::tuple{jpeg, ImageIn::kDataUri, 6}}) {
    const DrawnQuad q = draw_quad(textured_quad(bytes, in, kNearest));
    EXPECT_TRUE(q.report.warnings.empty());
    EXPECT_GT(q.width_px(), 90);
    const std::pair<std::pair<float, float>, Rgba> expected[] = {
        {{0.25f, 0.25f}, kRed}, {{0.75f, 0.25f}, kGreen}, {{0.25f, 0.75f}, kBlue}, {{0.75f, 0.75f}, kYellow}};
    for (const auto& [where, colour] : expected) {
      const Rgba want = front_shade(colour), got = q.at(where.first, where.second);
      EXPECT_NEAR(got.r, want.r, tolerance) << where.first << "," << where.second;
      EXPECT_NEAR(got.g, want.g, tolerance) << where.first << "," << where.second;
      EXPECT_NEAR(got.b, want.b, tolerance) << where.first << "," << where.second;
    }
  }
  // The factor multiplies the texture (in linear light): a green factor leaves green and yellow's green.
  const DrawnQuad tinted = draw_quad(textured_quad(png, ImageIn::kBufferView, kNearest, 1, {0, 1, 0, 1}));
  EXPECT_EQ(tinted.at(0.25f, 0.25f), front_shade({0, 0, 0, 255}));
  EXPECT_EQ(tinted.at(0.75f, 0.75f), front_shade(kGreen));
  // Bilinear (no sampler: glTF's default is the renderer's choice; linear) blends at the middle.
  const DrawnQuad smooth = draw_quad(textured_quad(png, ImageIn::kBufferView, nullptr));
  const Rgba middle = smooth.at(0.5f, 0.5f);
  EXPECT_GT(middle.r, 40);
  EXPECT_GT(middle.g, 40);
  EXPECT_EQ(smooth.at(0.2f, 0.2f), front_shade(kRed));
}

TEST(Preview, TheSamplersWrapModesRepeatClampAndMirrorTheTexture) {
  const auto png = render::encode_png(quadrant_image(2)).value();
  // Texture coordinates 0..2 across the quad: the top row (red | green) at fractions 1/8, 3/8, 5/8, 7/8.
  const std::pair<int, std::vector<Rgba>> cases[] = {{10497, {kRed, kGreen, kRed, kGreen}},
                                                     {33071, {kRed, kGreen, kGreen, kGreen}},
                                                     {33648, {kRed, kGreen, kGreen, kRed}}};
  for (const auto& [wrap, row] : cases) {
    auto sampler = kNearest;
    sampler["wrapS"] = wrap;
    sampler["wrapT"] = 33071;
    const DrawnQuad q = draw_quad(textured_quad(png, ImageIn::kBufferView, sampler, 2));
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(q.at((2.0f * i + 1) / 8.0f, 0.1f), front_shade(row[i])) << "wrapS " << wrap << ", column " << i;
    // wrapT clamps: below v = 0.5 (the top eighth of the quad) it is the bottom row.
    EXPECT_EQ(q.at(0.05f, 0.9f), front_shade(kBlue));
  }
}

TEST(Preview, KhrTextureTransformIsApplied) {
  const auto png = render::encode_png(quadrant_image(2)).value();
  // Offset by half the texture to the right: green on the left, red on the right of the top half.
  const nlohmann::ordered_json info = {{"index", 0},
                                       {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}}}}}};
  const DrawnQuad q = draw_quad(textured_quad(png, ImageIn::kBufferView, kNearest, 1, {1, 1, 1, 1}, info));
  EXPECT_EQ(q.at(0.25f, 0.25f), front_shade(kGreen));
  EXPECT_EQ(q.at(0.75f, 0.25f), front_shade(kRed));
}

TEST(Preview, ADamagedImageFallsBackToTheFactorColourWithAWarning) {
  const auto png = render::encode_png(quadrant_image(2)).value();
  const auto jpeg = test::encode_jpeg(quadrant_image(8));
  for (const auto* bytes : {&png, &jpeg}) {
    const std::vector<std::uint8_t> cut(bytes->begin(),
                                        bytes->begin() + static_cast<std::ptrdiff_t>(bytes->size() / 2));
    const DrawnQuad q = draw_quad(textured_quad(cut, ImageIn::kBufferView, kNearest, 1, {0, 0, 1, 1}));
    ASSERT_EQ(q.report.warnings.size(), 1u);
    EXPECT_EQ(q.report.warnings[0].pointer, "/images/0");
    EXPECT_NE(q.report.warnings[0].message.find("truncated"), std::string::npos) << q.report.warnings[0].message;
    EXPECT_EQ(colours_drawn(q.report.image), (std::set<std::tuple<int, int, int>>{{0, 0, front_shade(kBlue).b}}));
  }
  // KTX2 (or WebP) bytes are not decoded: the factor colour, and a note for -v instead of a warning.
  const std::vector<std::uint8_t> ktx2{0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
  const DrawnQuad k = draw_quad(textured_quad(ktx2, ImageIn::kBufferView, kNearest, 1, {0, 0, 1, 1}));
  EXPECT_TRUE(k.report.warnings.empty());
  ASSERT_EQ(k.report.notes.size(), 1u);
  EXPECT_NE(k.report.notes[0].find("image/ktx2"), std::string::npos) << k.report.notes[0];
  EXPECT_EQ(colours_drawn(k.report.image), (std::set<std::tuple<int, int, int>>{{0, 0, front_shade(kBlue).b}}));
}

// The mean colour of the pixels a mesh-only sheet draws (neither background, grid nor label rows).
glm::vec3 mean_drawn(const Image& image) {
  glm::dvec3 sum(0);
  std::size_t n = 0;
  for (int y = 20; y < image.height - 1; ++y)
    for (int x = 0; x < image.width - 1; ++x)
      if (const Rgba c = image.at(x, y); !(c == kBackground)) sum += glm::dvec3(c.r, c.g, c.b), ++n;
  return n ? glm::vec3(sum / static_cast<double>(n)) : glm::vec3(0);
}

// Proportions of a colour: r, g, b over their sum (what shading leaves alone).
glm::vec3 proportions(glm::vec3 c) { return c / (c.r + c.g + c.b); }

TEST(Preview, SharedTexturedAssetsAreDrawnInTheirTexturesColours) {
  // Fox's texture is a PNG beside the .gltf, CesiumMan's a JPEG. The mean of the drawn pixels is the
  // texture's mean where the mesh reads it (the texels at its vertices' TEXCOORD_0; an atlas has
  // unused parts), shaded: its proportions near that mean's, far from the default blue-grey's.
  for (const auto& [asset, texture, animation] :
       {std::tuple{"Fox/glTF/Fox.gltf", "Fox/glTF/Texture.png", "Walk"},
        std::tuple{"CesiumMan/glTF/CesiumMan.gltf", "CesiumMan/glTF/CesiumMan_img0.jpg", ""}}) {
    const Document doc = test::load_asset(test::asset(asset));
    PreviewOptions o;
    o.animation = animation;
    o.frames = 1;
    o.draw = PreviewDraw::kMesh;
    const PreviewReport r = must_preview(doc, o);
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_TRUE(r.notes.empty());
    const auto image = render::decode_image(test::read_bytes(test::asset(texture)), render::texture_bounds());
    ASSERT_TRUE(image) << image.error().message;
    const int uv_accessor = doc.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"].get<int>();
    const std::vector<float> uv = read_accessor_floats(doc, uv_accessor).value();
    glm::dvec3 sum(0);
    for (std::size_t i = 0; i + 1 < uv.size(); i += 2) {
      const float u = uv[i] - std::floor(uv[i]), v = uv[i + 1] - std::floor(uv[i + 1]);
      const Rgba t = image->at(std::min(image->width - 1, static_cast<int>(u * static_cast<float>(image->width))),
                               std::min(image->height - 1, static_cast<int>(v * static_cast<float>(image->height))));
      sum += glm::dvec3(t.r, t.g, t.b);
    }
    const glm::vec3 drawn = proportions(mean_drawn(r.image)), want = proportions(glm::vec3(sum));
    const glm::vec3 plain = proportions(glm::vec3(150, 172, 204));  // the default colour
    // Fox's white underside is seen less than its texels' share: 0.07 off; CesiumMan 0.004. The
    // default colour's proportions are 0.34 and 0.07 away.
    EXPECT_LT(glm::length(drawn - want), 0.08f) << asset;
    EXPECT_LT(glm::length(drawn - want), 0.5f * glm::length(drawn - plain)) << asset;
  }
  // CesiumMan's Draco variant (float TEXCOORD_0 in its Draco data) is drawn in the same colours.
  PreviewOptions o;
  o.frames = 1;
  o.draw = PreviewDraw::kMesh;
  const PreviewReport plain = must_preview(test::load_asset(test::asset("CesiumMan/glTF/CesiumMan.gltf")), o);
  const PreviewReport draco = must_preview(test::load_asset(test::asset("CesiumMan/glTF-Draco/CesiumMan.gltf")), o);
  EXPECT_TRUE(draco.notes.empty());
  EXPECT_LT(glm::length(proportions(mean_drawn(draco.image)) - proportions(mean_drawn(plain.image))), 0.01f);
}

TEST(Preview, SameInputSameBytes) {
  const Document doc = test::load_asset(test::asset("Fox/glTF-Binary/Fox.glb"));
  PreviewOptions o;
  o.animation = "Walk";
  o.frames = 3;
  const PreviewReport a = must_preview(doc, o), b = must_preview(doc, o);
  EXPECT_EQ(a.png, b.png);
  EXPECT_FALSE(a.png.empty());
}

TEST(Preview, AnAnimatedPreviewHasOneFrameAtEveryFpsStepAndItsFirstIsThatPose) {
  const Document doc = one_bone_rig();
  PreviewOptions o;
  o.layout = PreviewLayout::kAnimated;
  o.fps = 4;
  o.width = 64;
  o.height = 48;
  const PreviewReport r = must_preview(doc, o);
  EXPECT_EQ(r.times_s, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(r.image.width, 64);
  auto still = render::decode_png(r.png);  // the APNG's default image: the first frame
  ASSERT_TRUE(still);
  EXPECT_EQ(still->rgba, r.image.rgba);
  // The same first frame as the still preview of that instant, framed alike (a sheet cell would add
  // its border).
  PreviewOptions one = o;
  one.layout = PreviewLayout::kAnimated;
  one.times_s = {0};
  one.framing = r.framing;
  EXPECT_EQ(must_preview(doc, one).image.rgba, r.image.rgba);
  o.fps = 0.05;
  const auto slow = preview(doc, o);
  ASSERT_FALSE(slow);
  EXPECT_NE(slow.error().message.find("`fps` must be in 0.1..100"), std::string::npos);
}

TEST(Preview, ALongAnimatedPreviewIsRefusedSayingWhatWasAskedAndFromToShortensIt) {
  const Document doc = one_bone_rig(35);
  PreviewOptions o;
  o.layout = PreviewLayout::kAnimated;  // 35 s at 15 fps: 526 frames of 256x256
  const auto refused = preview(doc, o);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kUsage);
  for (const char* part : {"an animated PNG of 526 frames of 256x256 at 15 fps would hold 34471936 pixels",
                           "more than 33554432", "lower `fps`", "`from_s`/`to_s`", "`size`"})
    EXPECT_NE(refused.error().message.find(part), std::string::npos) << part << " in " << refused.error().message;
  o.frames = 600;
  const auto frames = preview(doc, o);
  ASSERT_FALSE(frames);
  EXPECT_NE(frames.error().message.find("600 frames of 256x256 would hold"), std::string::npos);
  EXPECT_NE(frames.error().message.find("fewer `frames`"), std::string::npos);
  // A shorter span: the frames of [5, 10] s at 15 fps.
  o.frames.reset();
  o.from_s = 5;
  o.to_s = 10;
  o.width = o.height = 32;
  const PreviewReport r = must_preview(doc, o);
  ASSERT_EQ(r.times_s.size(), 76u);
  EXPECT_EQ(r.times_s.front(), 5);
  EXPECT_EQ(r.times_s.back(), 10);
  // A sheet's frames over the span too.
  PreviewOptions sheet;
  sheet.frames = 3;
  sheet.from_s = 1;
  EXPECT_EQ(must_preview(doc, sheet).times_s, (std::vector<double>{1, 18, 35}));
}

struct Refusal {
  const char* name;
  void (*set)(PreviewOptions&);
  ErrorCode code;
  const char* fragment;
};

TEST(Preview, RefusesBadOptionsNamingTheField) {
  const Document doc = test::load_asset(test::asset("Fox/glTF-Binary/Fox.glb"));
  PreviewOptions base;
  base.animation = "Walk";
  base.frames = 2;
  ASSERT_TRUE(preview(doc, base));  // the baseline succeeds
  const Refusal refusals[] = {
      {"unknown animation", [](PreviewOptions& o) { o.animation = "Fly"; }, ErrorCode::kUsage, "no animation 'Fly'"},
      {"several, none named", [](PreviewOptions& o) { o.animation.clear(); }, ErrorCode::kUsage,
       "`animation` is needed"},
      {"cell too wide", [](PreviewOptions& o) { o.width = 4097; }, ErrorCode::kUsage, "`size` must be WxH"},
      {"cell too small", [](PreviewOptions& o) { o.height = 15; }, ErrorCode::kUsage, "`size` must be WxH"},
      {"sheet too large",
       [](PreviewOptions& o) {
         o.frames = 9;
         o.width = o.height = 4096;
       },
       ErrorCode::kUsage, "more than 33554432"},
      {"no frames", [](PreviewOptions& o) { o.frames = 0; }, ErrorCode::kUsage, "`frames` must be in 1..1024"},
      {"frames and times", [](PreviewOptions& o) { o.times_s = {0.1}; }, ErrorCode::kUsage,
       "`frames` and `times_s` cannot be combined"},
      {"non-finite time",
       [](PreviewOptions& o) {
         o.frames.reset();
         o.times_s = {NAN};
       },
       ErrorCode::kUsage, "`times_s` must be finite"},
      {"no columns", [](PreviewOptions& o) { o.columns = 0; }, ErrorCode::kUsage, "`columns` must be in"},
      {"from after to",
       [](PreviewOptions& o) {
         o.from_s = 0.5;
         o.to_s = 0.25;
       },
       ErrorCode::kUsage, "`from_s` (0.5 s) must be before `to_s` (0.25 s)"},
      {"to outside", [](PreviewOptions& o) { o.to_s = 99; }, ErrorCode::kUsage, "`to_s` 99 s is outside the animation"},
      {"from with times",
       [](PreviewOptions& o) {
         o.frames.reset();
         o.times_s = {0.1};
         o.from_s = 0;
       },
       ErrorCode::kUsage, "`from_s` and `times_s` cannot be combined"},
      {"zero view", [](PreviewOptions& o) { o.view_direction = glm::vec3(0); }, ErrorCode::kUsage,
       "`view_direction` must be a non-zero"},
      {"framing of another size",
       [](PreviewOptions& o) {
         o.framing = PreviewFraming{};
         o.framing->camera.width = 10;
       },
       ErrorCode::kUsage, "`framing` was made for cells of 10x1"},
  };
  for (const Refusal& c : refusals) {
    PreviewOptions o = base;
    c.set(o);
    const auto r = preview(doc, o);
    ASSERT_FALSE(r) << c.name;
    EXPECT_EQ(r.error().code, c.code) << c.name;
    EXPECT_NE(r.error().message.find(c.fragment), std::string::npos) << c.name << ": " << r.error().message;
  }
}

TEST(Preview, InstantsOutsideTheAnimationAreClampedWithAWarning) {
  const Document doc = one_bone_rig();
  PreviewOptions o;
  o.times_s = {-1, 0.5, 7};
  const PreviewReport r = must_preview(doc, o);
  EXPECT_EQ(r.times_s, (std::vector<double>{0, 0.5, 1}));
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].message.find("outside the animation"), std::string::npos);
}

}  // namespace
}  // namespace anim
