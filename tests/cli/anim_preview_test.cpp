// anim-preview through the built tool: PNG sheets and strips of the sizes asked for, the same bytes
// every run and through a pipe, a static file previewed, batches, and every refusal with no output.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libanim/ops/preview.h"
#include "libanim/render/png.h"
#include "support/assets.h"
#include "support/preview_scenes.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kFox = ANIM_ASSETS_DIR "/Fox/glTF-Binary/Fox.glb";
const std::string kCesiumMan = ANIM_ASSETS_DIR "/CesiumMan/glTF-Binary/CesiumMan.glb";

render::Image decoded(const fs::path& path) {
  const std::string bytes = read_file_text(path);
  auto image = render::decode_png(std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
  EXPECT_TRUE(image) << path << (image ? "" : ": " + image.error().message);
  return image ? std::move(*image) : render::Image{};
}

TEST(AnimPreviewTool, WritesASheetOfTheAskedSizeWithTheSameBytesEveryRunAndThroughAPipe) {
  TempDir dir;
  const RunResult r = run("anim-preview --anim Walk " + kFox + " -o walk.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(r.err.empty()) << r.err;
  const render::Image sheet = decoded(dir / "walk.png");
  EXPECT_EQ(sheet.width, 4 * 256);  // 8 poses, 4 to a row
  EXPECT_EQ(sheet.height, 2 * 256);
  ASSERT_EQ(run("anim-preview --anim Walk " + kFox + " -o again.png", dir.path()).exit_code, 0);
  ASSERT_EQ(run("cat " + kFox + " | anim-preview --anim Walk > piped.png", dir.path()).exit_code, 0);
  const std::string bytes = read_file_text(dir / "walk.png");
  EXPECT_EQ(read_file_text(dir / "again.png"), bytes);
  EXPECT_EQ(read_file_text(dir / "piped.png"), bytes);
}

TEST(AnimPreviewTool, FramesTimesColumnsSizeViewsAndStrip) {
  TempDir dir;
  ASSERT_EQ(run("anim-preview --frames 16 " + kCesiumMan + " -o sheet.png", dir.path()).exit_code, 0);
  EXPECT_EQ(decoded(dir / "sheet.png").width, 1024);
  EXPECT_EQ(decoded(dir / "sheet.png").height, 1024);
  const RunResult r = run("anim-preview --times 0.1,0.5,1.5 --columns 2 --size 64x48 --view side --skeleton " +
                              kCesiumMan + " -o small.png",
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(decoded(dir / "small.png").width, 128);
  EXPECT_EQ(decoded(dir / "small.png").height, 96);
  ASSERT_EQ(run("anim-preview --strip --mesh " + kCesiumMan + " -o strip.png", dir.path()).exit_code, 0);
  EXPECT_EQ(decoded(dir / "strip.png").width, 1024);
  EXPECT_EQ(decoded(dir / "strip.png").height, 256);
  ASSERT_EQ(run("anim-preview --view 1,2,3 --frames 2 " + kCesiumMan + " -o custom.png", dir.path()).exit_code, 0);
  ASSERT_EQ(run("anim-preview --apng --fps 10 " + kCesiumMan + " -o walk.apng", dir.path()).exit_code, 0);
  EXPECT_EQ(decoded(dir / "walk.apng").width, 256);  // its first frame, as viewers without APNG show
  EXPECT_NE(read_file_text(dir / "walk.apng").find("acTL"), std::string::npos);
  // Another view draws other pixels.
  ASSERT_EQ(run("anim-preview --view front --frames 2 " + kCesiumMan + " -o front.png", dir.path()).exit_code, 0);
  EXPECT_NE(read_file_text(dir / "custom.png"), read_file_text(dir / "front.png"));
}

TEST(AnimPreviewTool, AFileWithNoSkinAndNoAnimationPreviewsItsStaticMeshes) {
  TempDir dir;
  ASSERT_EQ(run("anim-prune --drop-skins --drop-anim \"*\" " + kCesiumMan + " -o static.glb", dir.path()).exit_code, 0);
  const RunResult r = run("anim-preview --mesh static.glb -o static.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image image = decoded(dir / "static.png");
  EXPECT_EQ(image.width, 256);  // one pose: the rest pose
  std::size_t drawn = 0;
  for (int y = 20; y < image.height - 1; ++y)
    for (int x = 0; x < image.width - 1; ++x) drawn += !(image.at(x, y) == render::Rgba{244, 244, 240, 255});
  EXPECT_GT(drawn, 3000u);
}

TEST(AnimPreviewTool, ABatchWritesOnePngPerInput) {
  TempDir dir;
  fs::create_directory(dir / "out");
  const RunResult r = run("anim-preview --frames 2 " + kCesiumMan +
                              " " ANIM_ASSETS_DIR "/RiggedSimple/glTF-Binary/RiggedSimple.glb -o out/",
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(decoded(dir / "out" / "CesiumMan.glb.png").width, 512);
  EXPECT_EQ(decoded(dir / "out" / "RiggedSimple.glb.png").width, 512);
}

TEST(AnimPreviewTool, RefusalsAreOneLineWithTheirExitCodeAndNoOutput) {
  TempDir dir;
  struct Case {
    std::string args;
    int code;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"--anim Fly " + kFox, 2, {"no animation 'Fly'", "Walk"}},
      {kFox, 2, {"--anim is needed", "3 animations"}},
      {"--size 5000x256 " + kCesiumMan, 2, {"--size must be WxH", "16..4096"}},
      {"--size 4096x4096 --frames 16 " + kCesiumMan, 2, {"more than 33554432", "--frames", "--size"}},
      {"--size 256 " + kCesiumMan, 2, {"--size takes WxH"}},
      {"--frames 0 " + kCesiumMan, 2, {"--frames must be in 1..1024"}},
      {"--frames 2 --times 1 " + kCesiumMan, 2, {"--frames and --times cannot be combined"}},
      {"--times 1,x " + kCesiumMan, 2, {"--times"}},
      {"--view up " + kCesiumMan, 2, {"--view must be front, side, top, three-quarter or X,Y,Z, not 'up'"}},
      {"--view 0,0,0 " + kCesiumMan, 2, {"--view must be a non-zero direction"}},
      {"--columns 0 " + kCesiumMan, 2, {"--columns must be in"}},
      {"--skeleton --mesh " + kCesiumMan, 2, {"--skeleton excludes --mesh"}},
      {"--apng --strip " + kCesiumMan, 2, {"--strip excludes --apng"}},
      {"--apng --fps 200 " + kCesiumMan, 2, {"--fps must be in 0.1..100"}},
      {"--fps 10 " + kCesiumMan, 2, {"--fps needs --apng"}},
      {"--strip --fps 10 " + kCesiumMan, 2, {"--fps needs --apng"}},
  };
  ASSERT_EQ(run("anim-preview --anim Walk " + kFox + " -o ok.png", dir.path()).exit_code, 0);  // the baseline
  for (const Case& c : cases) {
    const RunResult r = run("anim-preview " + c.args + " -o out.png", dir.path());
    EXPECT_EQ(r.exit_code, c.code) << c.args << ": " << r.err;
    EXPECT_TRUE(is_error_line(r.err, "anim-preview", c.parts)) << c.args;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << c.args;
  }
}

TEST(AnimPreviewTool, ASkyBoxIsLeftOutSaidWithVerboseAndHideAndOnlyChooseNodes) {
  TempDir dir;
  write_file_text(dir / "sky.gltf", sky_box_scene().dump());
  const RunResult r = run("anim-preview -v sky.gltf -o sky.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("anim-preview: left out 'Sky': its mesh encloses the rest of the scene"), std::string::npos)
      << r.err;
  ASSERT_EQ(run("anim-preview --hide Sky sky.gltf -o hidden.png", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "hidden.png"), read_file_text(dir / "sky.png"));
  const RunResult only = run("anim-preview -v --only Sky sky.gltf -o only.png", dir.path());
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_EQ(only.err.find("left out"), std::string::npos) << only.err;
  EXPECT_NE(read_file_text(dir / "only.png"), read_file_text(dir / "sky.png"));
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"--hide Nope", "--hide: no node matches 'Nope'"},
      {"--only 'Cloud*'", "--only: no node matches 'Cloud*'"},
      {"--hide Sky --hide Triangle", "--hide and --only leave nothing to draw"}};
  for (const auto& [args, message] : refused) {
    const RunResult e = run("anim-preview " + args + " sky.gltf -o out.png", dir.path());
    EXPECT_EQ(e.exit_code, 2) << args;
    EXPECT_TRUE(is_error_line(e.err, "anim-preview", {message})) << e.err;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << args;
  }
}

TEST(AnimPreviewTool, ATextureBesideTheFileIsDrawnAndADamagedOneIsAWarning) {
  // Fox's .gltf and .bin in a folder of their own, with its Texture.png as it is, cut short, or a
  // KTX2 file under that name.
  const fs::path fox = ANIM_ASSETS_DIR "/Fox/glTF";
  TempDir dir;
  fs::copy_file(fox / "Fox.gltf", dir / "Fox.gltf");
  fs::copy_file(fox / "Fox.bin", dir / "Fox.bin");
  fs::copy_file(fox / "Texture.png", dir / "Texture.png");
  const std::string args = "anim-preview --anim Walk --frames 2 --size 96x96 Fox.gltf -o ";
  const RunResult drawn = run(args + "drawn.png", dir.path());
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  EXPECT_TRUE(drawn.err.empty()) << drawn.err;
  const std::string png = read_file_text(dir / "Texture.png");
  write_file_text(dir / "Texture.png", png.substr(0, png.size() / 2));
  const RunResult cut = run(args + "cut.png", dir.path());
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  EXPECT_EQ(cut.err,
            "anim-preview: warning: Fox.gltf: /images/0: the texture image is not drawn (a damaged or truncated PNG "
            "file): its primitives take their factor colour\n");
  EXPECT_NE(read_file_text(dir / "cut.png"), read_file_text(dir / "drawn.png"));
  write_file_text(dir / "Texture.png", std::string("\xABKTX 20\xBB\r\n\x1A\n", 12));
  const RunResult ktx = run("anim-preview -v --anim Walk --frames 2 --size 96x96 Fox.gltf -o ktx.png", dir.path());
  ASSERT_EQ(ktx.exit_code, 0) << ktx.err;
  EXPECT_NE(ktx.err.find("anim-preview: /images/0 is image/ktx2, not decoded: its primitives are drawn in their factor "
                         "colour\n"),
            std::string::npos)
      << ktx.err;
  EXPECT_EQ(read_file_text(dir / "ktx.png"), read_file_text(dir / "cut.png"));  // both the default colour
}

// The repo's scene sample (samples/vehicle.gltf, the picture in docs/preview.md): the sky is left
// out, and a wheel drawn alone shows its checker texture (dark and light texels), turned 36 degrees
// (0.25 m of drive on a 0.4 m wheel) between 0 s and 0.125 s.
TEST(AnimPreviewTool, TheVehicleSampleLeavesOutItsSkyAndItsWheelTextureTurns) {
  TempDir dir;
  const std::string vehicle = ANIM_SOURCE_DIR "/samples/vehicle.gltf";
  const RunResult r = run("anim-preview -v --mesh --frames 4 " + vehicle + " -o sheet.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("left out 'Sky'"), std::string::npos) << r.err;
  for (const char* at : {"0", "0.125"})
    ASSERT_EQ(run("anim-preview --mesh --only Wheel_FL --view side --times " + std::string(at) + " " + vehicle +
                      " -o wheel" + at + ".png",
                  dir.path())
                  .exit_code,
              0);
  const render::Image still = decoded(dir / "wheel0.png"), turned = decoded(dir / "wheel0.125.png");
  ASSERT_EQ(still.rgba.size(), turned.rgba.size());
  EXPECT_NE(still.rgba, turned.rgba);
  int dark = 0, light = 0;
  for (int y = 0; y < still.height; ++y)
    for (int x = 0; x < still.width; ++x) {
      const render::Rgba c = still.at(x, y);
      dark += c.r < 90 && c.g < 90 && c.b < 90;
      light += c.r > 200 && c.r == c.g && c.g == c.b;
    }
  EXPECT_GT(dark, 200);
  EXPECT_GT(light, 200);
}

TEST(AnimPreviewTool, AnOutputNameOfAnotherFormatIsRefusedBeforeAnyWork) {
  TempDir dir;
  // --anim Fly would be refused by the work: the name is refused first.
  for (const std::string name : {"x.jpg", "x.glb", "x.PNG.gltf"}) {
    const RunResult r = run("anim-preview --anim Fly " + kFox + " -o " + name, dir.path());
    EXPECT_EQ(r.exit_code, 2) << name;
    EXPECT_TRUE(
        is_error_line(r.err, "anim-preview", {"the output is a PNG image, and '" + name + "' names another format"}))
        << r.err;
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  }
  // .png and .apng in any case, and a name without an extension, are written.
  for (const std::string name : {"x.png", "X.PNG", "x.apng", "x"}) {
    const RunResult r = run("anim-preview --frames 1 " + kCesiumMan + " -o " + name, dir.path());
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_EQ(read_file_text(dir / name).substr(1, 3), "PNG") << name;
  }
}

TEST(AnimPreviewTool, ALongApngIsRefusedSayingWhatWasAskedAndWhatLowersIt) {
  TempDir dir;
  // CesiumMan's 2 s walk stretched to 35 s: 526 frames at 15 fps.
  ASSERT_EQ(run("anim-retime --duration 35 " + kCesiumMan + " -o long.glb", dir.path()).exit_code, 0);
  const RunResult r = run("anim-preview --apng long.glb -o long.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(
      is_error_line(r.err, "anim-preview", {"526 frames of 256x256 at 15 fps", "lower --fps", "--from/--to", "--size"}))
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "long.png"));
  const RunResult shorter = run("anim-preview --apng --from 10 --to 20 --size 64x64 long.glb -o long.png", dir.path());
  ASSERT_EQ(shorter.exit_code, 0) << shorter.err;
  EXPECT_NE(read_file_text(dir / "long.png").find("acTL"), std::string::npos);
}

TEST(AnimPreviewTool, AStripOfFoxRunsLeftToRightHeadFirstSaidWithVerbose) {
  TempDir dir;
  const RunResult r = run("anim-preview -v --strip --anim Walk " + kFox + " -o strip.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the strip is seen from the other side of --view"), std::string::npos) << r.err;
  // Seen from the other side, named: the same picture, and nothing to turn.
  const RunResult named =
      run("anim-preview -v --strip --view -1,0.6,-1 --anim Walk " + kFox + " -o named.png", dir.path());
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(named.err.find("other side"), std::string::npos) << named.err;
  EXPECT_EQ(read_file_text(dir / "named.png"), read_file_text(dir / "strip.png"));
}

TEST(AnimPreviewTool, HelpStatesTheBoundsAndTheDefaults) {
  TempDir dir;
  const RunResult r = run("anim-preview --help", dir.path());
  ASSERT_EQ(r.exit_code, 0);
  for (const char* part : {"16..4096", "33554432", "--strip", "--frames", "(default 8)", "three-quarter", "exit"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part;
}

// The reference: three.js plays CesiumMan's animation (tests/reference/threejs_preview.mjs) and its
// joints' world positions, projected with the camera the preview framed, land where the preview drew
// its joints, and inside their cells' margins.
TEST(AnimPreviewTool, JointsAreWhereThreeJsPutsThemProjectedWithTheSameCamera) {
  TempDir dir;
  const Document doc = load_asset(kCesiumMan);
  PreviewOptions o;
  for (int k = 0; k <= 19; ++k) o.times_s.push_back(k / 10.0);  // three's samples k / 10 s
  o.columns = 5;
  auto report = preview(doc, o);
  ASSERT_TRUE(report) << report.error().message;
  const render::OrthoCamera& c = report->framing.camera;
  const nlohmann::json camera = {{"right", {c.basis.right.x, c.basis.right.y, c.basis.right.z}},
                                 {"up", {c.basis.up.x, c.basis.up.y, c.basis.up.z}},
                                 {"back", {c.basis.back.x, c.basis.back.y, c.basis.back.z}},
                                 {"center_uv", {c.center_uv.x, c.center_uv.y}},
                                 {"pixels_per_unit", c.pixels_per_unit},
                                 {"width", c.width},
                                 {"height", c.height}};
  write_file_text(dir / "camera.json", camera.dump());
  const RunResult ref =
      run("node " ANIM_SOURCE_DIR "/tests/reference/threejs_preview.mjs " + kCesiumMan + " 0 10 1.9 camera.json",
          dir.path());
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const auto three = nlohmann::json::parse(ref.out);
  ASSERT_EQ(three["times"].size(), o.times_s.size());
  const float margin = 0.06f * 256;
  std::size_t compared = 0;
  double worst_px = 0;
  for (std::size_t j = 0; j < report->joints.size(); ++j) {
    const std::string name = doc.json["nodes"][report->joints[j]].value("name", "");
    ASSERT_TRUE(three["pixels"].contains(name)) << name;  // CesiumMan's joint names are unique
    for (std::size_t f = 0; f < o.times_s.size(); ++f) {
      const render::Rect cell = preview_cell(o, report->columns, f);
      const glm::vec2 drawn = report->joint_pixels[f][j] - glm::vec2(cell.x, cell.y);
      const auto& p = three["pixels"][name][f];
      const double dx = p[0].get<double>() - drawn.x, dy = p[1].get<double>() - drawn.y;
      worst_px = std::max(worst_px, std::hypot(dx, dy));
      EXPECT_GE(p[0].get<double>(), margin - 0.05);
      EXPECT_LE(p[0].get<double>(), 256 - margin + 0.05);
      EXPECT_GE(p[1].get<double>(), margin - 0.05);
      EXPECT_LE(p[1].get<double>(), 256 - margin + 0.05);
      ++compared;
    }
  }
  EXPECT_EQ(compared, report->joints.size() * 20);
  // float (libanim) against double (three.js) over a 256-pixel cell: far below a pixel.
  EXPECT_LT(worst_px, 0.05) << "worst joint " << worst_px << " px from three.js's";
}

}  // namespace
}  // namespace anim::test
