// anim-info's summary: skins, bone lengths, animations, tracks, Draco flags; scenes, nodes, meshes,
// materials, images, extensions, play info and byte sizes, each checked against values the test
// derives itself from the asset's JSON and files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "libanim/gltf/play_info.h"
#include "libanim/ops/info.h"
#include "support/assets.h"
#include "support/morph_mesh.h"

namespace anim::test {
namespace {

TEST(Info, SummarisesRiggedSimple) {
  const Document doc = load_asset(asset("RiggedSimple/glTF-Binary/RiggedSimple.glb"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  const Json& skin = (*s)["skins"][0];
  ASSERT_EQ(skin["joints"].size(), 2u);
  EXPECT_EQ(skin["joints"][0]["name"], "Bone");
  EXPECT_EQ(skin["joints"][1]["name"], "Bone.001");
  EXPECT_EQ(skin["joints"][1]["parent"], 0);
  EXPECT_EQ(skin["joints"][0]["length"], 0.0);
  EXPECT_NEAR(skin["joints"][1]["length"].get<double>(), 4.1871705, 1e-5);  // |translation of Bone.001|
  const Json& anim = (*s)["animations"][0];
  EXPECT_NEAR(anim["start_s"].get<double>(), 0.0416667, 1e-6);
  EXPECT_NEAR(anim["duration_s"].get<double>(), 2.0833333 - 0.0416667, 1e-5);
  ASSERT_EQ(anim["tracks"].size(), 3u);
  EXPECT_EQ(anim["tracks"][0]["node_name"], "Bone.001");
  EXPECT_EQ(anim["tracks"][0]["path"], "translation");
  EXPECT_EQ(anim["tracks"][0]["keys"], 50);
  EXPECT_EQ(anim["tracks"][1]["interpolation"], "LINEAR");
  EXPECT_FALSE((*s)["draco"].get<bool>());
}

TEST(Info, FlagsDracoMeshes) {
  const Document doc = load_asset(asset("CesiumMan/glTF-Draco/CesiumMan.gltf"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE((*s)["draco"].get<bool>());
  EXPECT_TRUE((*s)["meshes"][0]["draco"].get<bool>());
}

TEST(Info, ListsEveryInterpolation) {
  const Document doc = load_asset(asset("InterpolationTest/glTF/InterpolationTest.gltf"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  std::set<std::string> seen;
  for (const auto& a : (*s)["animations"]) seen.insert(a["tracks"][0]["interpolation"].get<std::string>());
  EXPECT_EQ(seen, (std::set<std::string>{"STEP", "LINEAR", "CUBICSPLINE"}));
}

TEST(Info, TextTableNamesJointsAndAnimations) {
  const Document doc = load_asset(asset("Fox/glTF-Binary/Fox.glb"));
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  const std::string text = summary_text(*s);
  EXPECT_NE(text.find("animation Survey"), std::string::npos);
  EXPECT_NE(text.find("animation Walk"), std::string::npos);
  EXPECT_NE(text.find("b_Tail01"), std::string::npos);
  EXPECT_NE(text.find("24 joints"), std::string::npos);
}

// The asset's own JSON, read by the test (the .gltf file, or a GLB's JSON chunk).
Json asset_json(const std::filesystem::path& path) {
  const Bytes bytes = read_bytes(path);
  if (path.extension() == ".glb") {
    const std::uint32_t length = std::uint32_t{bytes[12]} | std::uint32_t{bytes[13]} << 8 |
                                 std::uint32_t{bytes[14]} << 16 | std::uint32_t{bytes[15]} << 24;
    return Json::parse(bytes.begin() + 20, bytes.begin() + 20 + length);
  }
  return Json::parse(bytes.begin(), bytes.end());
}

// Nodes on the longest path from a scene root, by recursion over "children" (the op walks parents).
std::size_t depth_from_children(const Json& json) {
  std::function<std::size_t(std::size_t)> depth = [&](std::size_t n) {
    std::size_t deepest = 0;
    for (const auto& c : json["nodes"][n].value("children", Json::array()))
      deepest = std::max(deepest, depth(c.get<std::size_t>()));
    return deepest + 1;
  };
  std::size_t deepest = 0;
  for (const auto& root : json["scenes"][0]["nodes"]) deepest = std::max(deepest, depth(root.get<std::size_t>()));
  return deepest;
}

std::uint32_t png_header_u32(const Bytes& png, std::size_t at) {
  return std::uint32_t{png[at]} << 24 | std::uint32_t{png[at + 1]} << 16 | std::uint32_t{png[at + 2]} << 8 |
         std::uint32_t{png[at + 3]};
}

TEST(Info, FoxMeshImageNodesAndSizesMatchTheFile) {
  const auto path = asset("Fox/glTF/Fox.gltf");
  const Json json = asset_json(path);
  auto s = summarize(load_asset(path));
  ASSERT_TRUE(s.has_value());
  const Json& mesh = (*s)["meshes"][0];
  EXPECT_EQ(mesh["vertices"],
            json["accessors"][json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()]["count"]);
  EXPECT_EQ(mesh["indices"], 0) << "Fox's primitive is not indexed";
  EXPECT_EQ(mesh["morph_targets"], 0);
  EXPECT_EQ((*s)["node_count"], json["nodes"].size());
  EXPECT_EQ((*s)["hierarchy_depth"], depth_from_children(json));
  EXPECT_EQ((*s)["scenes"][0]["nodes"], json["scenes"][0]["nodes"]);
  EXPECT_EQ((*s)["scene"], 0);
  EXPECT_EQ((*s)["materials"][0]["name"], json["materials"][0]["name"]);
  EXPECT_EQ((*s)["texture_count"], json["textures"].size());
  // The image: its bytes are Texture.png's, its size the PNG's IHDR read here.
  const Bytes png = read_bytes(path.parent_path() / "Texture.png");
  const Json& image = (*s)["images"][0];
  EXPECT_EQ(image["mimeType"], "image/png");
  EXPECT_EQ(image["bytes"], png.size());
  EXPECT_EQ(image["width"], png_header_u32(png, 16));
  EXPECT_EQ(image["height"], png_header_u32(png, 20));
  const Json& sizes = (*s)["sizes"];
  EXPECT_EQ(sizes["buffers"][0]["bytes"], std::filesystem::file_size(path.parent_path() / "Fox.bin"));
  EXPECT_EQ(sizes["buffers_total"], sizes["buffers"][0]["bytes"]);
  EXPECT_EQ(sizes["images_total"], png.size());
  EXPECT_EQ(sizes["json"], json.dump().size());
  EXPECT_LE(sizes["json"].get<std::size_t>(), std::filesystem::file_size(path)) << "the file has whitespace";
  EXPECT_TRUE((*s)["extensionsUsed"].empty());
  for (const auto& a : (*s)["animations"]) {
    EXPECT_TRUE(a["mode"].is_null()) << "Fox stores no play info";
    EXPECT_TRUE(a["weight"].is_null());
  }
}

TEST(Info, FoxBinaryImageInABufferView) {
  const auto path = asset("Fox/glTF-Binary/Fox.glb");
  const Json json = asset_json(path);
  auto s = summarize(load_asset(path));
  ASSERT_TRUE(s.has_value());
  const Json& image = (*s)["images"][0];
  const Json& view = json["bufferViews"][json["images"][0]["bufferView"].get<int>()];
  EXPECT_EQ(image["bytes"], view["byteLength"]);
  const Bytes png = read_bytes(asset("Fox/glTF/Texture.png"));
  EXPECT_EQ(image["width"], png_header_u32(png, 16));
  EXPECT_EQ((*s)["sizes"]["buffers"][0]["bytes"], json["buffers"][0]["byteLength"]);
  EXPECT_EQ((*s)["sizes"]["json"], json.dump().size());
}

TEST(Info, CesiumManDracoCountsVerticesAndNamesTheRequiredExtension) {
  const auto path = asset("CesiumMan/glTF-Draco/CesiumMan.gltf");
  const Json json = asset_json(path);
  auto s = summarize(load_asset(path));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ((*s)["extensionsUsed"], json["extensionsUsed"]);
  EXPECT_EQ((*s)["extensionsRequired"], Json::array({"KHR_draco_mesh_compression"}));
  const Json& mesh = (*s)["meshes"][0];
  std::size_t vertices = 0, indices = 0;
  for (const auto& p : json["meshes"][0]["primitives"]) {
    vertices += json["accessors"][p["attributes"]["POSITION"].get<int>()]["count"].get<std::size_t>();
    indices += json["accessors"][p["indices"].get<int>()]["count"].get<std::size_t>();
  }
  EXPECT_EQ(mesh["vertices"], vertices);
  EXPECT_EQ(mesh["indices"], indices);
  EXPECT_TRUE(mesh["draco"].get<bool>());
  const Json& image = (*s)["images"][0];
  EXPECT_EQ(image["name"], "CesiumMan_img0");
  EXPECT_EQ(image["mimeType"], "image/jpeg") << "no mimeType in the file: sniffed from the bytes";
  EXPECT_EQ(image["bytes"], std::filesystem::file_size(path.parent_path() / "CesiumMan_img0.jpg"));
  // file(1) says "baseline, precision 8, 1024x1024"; the SOF comes after an Exif (APP1) segment.
  EXPECT_EQ(image["width"], 1024);
  EXPECT_EQ(image["height"], 1024);
}

TEST(Info, CesiumManEmbeddedImageFromItsDataUri) {
  const auto path = asset("CesiumMan/glTF-Embedded/CesiumMan.gltf");
  const Json json = asset_json(path);
  auto s = summarize(load_asset(path));
  ASSERT_TRUE(s.has_value());
  const Json& image = (*s)["images"][0];
  EXPECT_EQ(image["bytes"], std::filesystem::file_size(asset("CesiumMan/glTF/CesiumMan_img0.jpg")));
  EXPECT_EQ(image["width"], 1024);
  EXPECT_EQ((*s)["sizes"]["images_total"], image["bytes"]);
  EXPECT_EQ((*s)["sizes"]["buffers"][0]["bytes"], json["buffers"][0]["byteLength"]);
  // Re-serialised JSON of an embedded file holds its base64 data URIs: more than 4/3 of the payloads.
  EXPECT_GT((*s)["sizes"]["json"].get<std::size_t>(),
            (json["buffers"][0]["byteLength"].get<std::size_t>() + image["bytes"].get<std::size_t>()) * 4 / 3);
}

TEST(Info, BoxAnimatedScenesNodesAndMaterials) {
  const auto path = asset("BoxAnimated/glTF-Binary/BoxAnimated.glb");
  const Json json = asset_json(path);
  auto s = summarize(load_asset(path));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ((*s)["node_count"], json["nodes"].size());
  EXPECT_EQ((*s)["scenes"].size(), json["scenes"].size());
  EXPECT_EQ((*s)["scenes"][0]["nodes"], json["scenes"][0]["nodes"]);
  EXPECT_EQ((*s)["hierarchy_depth"], depth_from_children(json));
  ASSERT_EQ((*s)["materials"].size(), json["materials"].size());
  for (std::size_t m = 0; m < json["materials"].size(); ++m)
    EXPECT_EQ((*s)["materials"][m]["name"], json["materials"][m]["name"]);
  EXPECT_TRUE((*s)["images"].empty());
  EXPECT_EQ((*s)["sizes"]["images_total"], 0);
  std::size_t vertices = 0;
  for (std::size_t m = 0; m < json["meshes"].size(); ++m) vertices += (*s)["meshes"][m]["vertices"].get<std::size_t>();
  std::size_t expected = 0;
  for (const auto& mesh : json["meshes"])
    for (const auto& p : mesh["primitives"])
      expected += json["accessors"][p["attributes"]["POSITION"].get<int>()]["count"].get<std::size_t>();
  EXPECT_EQ(vertices, expected);
}

TEST(Info, MorphTargetsCounted) {
  auto s = summarize(MorphMesh{}.document());
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ((*s)["meshes"][0]["morph_targets"], 2);
  EXPECT_EQ((*s)["meshes"][0]["vertices"], 6);
  EXPECT_EQ((*s)["hierarchy_depth"], 1);
}

TEST(Info, PlayInfoModeAndWeightFromExtras) {
  Document doc = load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf");
  write_play_info(doc, 0, {PlayMode::kCycle, 2.5});
  auto s = summarize(doc);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ((*s)["animations"][0]["mode"], "cycle");
  EXPECT_EQ((*s)["animations"][0]["weight"], 2.5);
  EXPECT_TRUE((*s)["animations"][1]["mode"].is_null()) << "Wave has no play info";
  const std::string bytes = std::to_string((*s)["animations"][0]["bytes"].get<std::size_t>());
  EXPECT_NE(
      summary_text(*s).find("animation Walk: 0 s to 1 s (1 s), 13 tracks, " + bytes + " bytes, cycle weight 2.5\n"),
      std::string::npos)
      << summary_text(*s);
}

TEST(Info, MalformedPlayInfoIsRefusedWithItsPointer) {
  Document doc = load_asset(ANIM_SOURCE_DIR "/samples/walker.gltf");
  ASSERT_TRUE(summarize(doc).has_value());
  doc.json["animations"][1]["extras"] = {{"anim_tools", {{"mode", "loop"}}}};
  auto s = summarize(doc);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().pointer, "/animations/1/extras/anim_tools/mode");
}

TEST(Info, TextTableHasTheNewSections) {
  auto s = summarize(load_asset(asset("CesiumMan/glTF-Draco/CesiumMan.gltf")));
  ASSERT_TRUE(s.has_value());
  const std::string text = summary_text(*s);
  for (const char* part :
       {"extensions used: KHR_draco_mesh_compression; required: KHR_draco_mesh_compression\n",
        "scene #0 (default): root nodes ", "nodes: ", ", Draco-compressed, 3572 vertices", "\nmaterial ",
        "\ntextures: 1\n", "image CesiumMan_img0: image/jpeg, 1024x1024, ", "\nbytes: JSON "})
    EXPECT_NE(text.find(part), std::string::npos) << part << " in\n" << text;
}

// The input's name first (as the tool passes it; "" when none is given).
TEST(Info, TheReportNamesItsInputFirst) {
  const Document doc = load_asset(asset("RiggedSimple/glTF-Binary/RiggedSimple.glb"));
  auto named = summarize(doc, "rigs/RiggedSimple.glb");
  ASSERT_TRUE(named.has_value());
  EXPECT_EQ(named->begin().key(), "input");
  EXPECT_EQ((*named)["input"], "rigs/RiggedSimple.glb");
  EXPECT_EQ((*summarize(doc))["input"], "");
}

// Both columns of a joint are node indices: `parent_node` is the parent joint's node (`parent`, the
// index into the joint list, keeps its meaning), and the table prints it beside the joint's node.
TEST(Info, JointParentsAreGivenAsNodesToo) {
  const auto path = asset("Fox/glTF/Fox.gltf");
  const Json json = asset_json(path);
  auto s = summarize(load_asset(path));
  ASSERT_TRUE(s.has_value());
  const Json& joints = (*s)["skins"][0]["joints"];
  std::size_t roots = 0;
  for (const Json& j : joints) {
    const int parent = j["parent"].get<int>();
    if (parent < 0) {
      ++roots;
      EXPECT_EQ(j["parent_node"], -1);
      continue;
    }
    const int parent_node = j["parent_node"].get<int>();
    EXPECT_EQ(parent_node, joints[static_cast<std::size_t>(parent)]["node"].get<int>());
    // The file's own hierarchy: the joint is a child of that node.
    const Json children = json["nodes"][static_cast<std::size_t>(parent_node)].value("children", Json::array());
    EXPECT_NE(std::find(children.begin(), children.end(), j["node"]), children.end()) << j["name"];
  }
  EXPECT_EQ(roots, 1u);
  // b_Spine01_02 (node 5) is the child of b_Hip_01 (node 4), which is joint 2 of the list: the table
  // says node 4. The root joint has no parent joint: "-".
  const std::string text = summary_text(*s);
  const Json& spine = joints[3];
  ASSERT_EQ(spine["name"], "b_Spine01_02");
  EXPECT_EQ(spine["parent"], 2);
  EXPECT_EQ(spine["parent_node"], 4);
  char line[160];
  std::snprintf(line, sizeof line, "  %-24s node %-4d parent %-4d ", "b_Spine01_02", 5, 4);
  EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
  std::snprintf(line, sizeof line, "  %-24s node %-4d parent %-4s ", "_rootJoint", 2, "-");
  EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
}

// Bytes of each animation's keyframe data, derived here from the file's JSON: the distinct accessors
// of its samplers' inputs and outputs, count x components x component size (gltf-transform inspect's
// "size"); a shared input is counted once.
TEST(Info, AnimationBytesAreTheirSamplersDistinctAccessors) {
  const std::map<std::string, std::size_t> components = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}};
  const std::map<int, std::size_t> component_bytes = {{5120, 1}, {5121, 1}, {5122, 2}, {5123, 2}, {5125, 4}, {5126, 4}};
  for (const char* name :
       {"Fox/glTF/Fox.gltf", "CesiumMan/glTF/CesiumMan.gltf", "InterpolationTest/glTF/InterpolationTest.gltf"}) {
    const auto path = asset(name);
    const Json json = asset_json(path);
    auto s = summarize(load_asset(path));
    ASSERT_TRUE(s.has_value()) << name;
    ASSERT_EQ((*s)["animations"].size(), json["animations"].size());
    for (std::size_t a = 0; a < json["animations"].size(); ++a) {
      std::set<std::size_t> used;
      std::size_t uses = 0;
      for (const Json& sampler : json["animations"][a]["samplers"]) {
        used.insert(sampler["input"].get<std::size_t>());
        used.insert(sampler["output"].get<std::size_t>());
        uses += 2;
      }
      std::size_t bytes = 0;
      for (const std::size_t i : used) {
        const Json& accessor = json["accessors"][i];
        bytes += accessor["count"].get<std::size_t>() * components.at(accessor["type"].get<std::string>()) *
                 component_bytes.at(accessor["componentType"].get<int>());
      }
      EXPECT_EQ((*s)["animations"][a]["bytes"], bytes) << name << " animation " << a;
      if (std::string(name).rfind("Fox", 0) == 0) {
        EXPECT_LT(used.size(), uses) << "Fox's samplers share inputs";
      }
      EXPECT_NE(summary_text(*s).find(", " + std::to_string(bytes) + " bytes"), std::string::npos) << name;
    }
  }
}

// ---- image_size on untrusted bytes ----

Bytes png_header(std::uint32_t width, std::uint32_t height) {
  Bytes b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (const std::uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) b.push_back(static_cast<std::uint8_t>(v >> shift));
  return b;
}

// SOI, an APP0 segment, then SOF2 (progressive) with the given size.
Bytes jpeg_header(std::uint16_t width, std::uint16_t height) {
  return {0xFF,
          0xD8,
          0xFF,
          0xE0,
          0x00,
          0x04,
          'J',
          'F',
          0xFF,
          0xC2,
          0x00,
          0x0B,
          8,
          static_cast<std::uint8_t>(height >> 8),
          static_cast<std::uint8_t>(height),
          static_cast<std::uint8_t>(width >> 8),
          static_cast<std::uint8_t>(width),
          3,
          1,
          0x11,
          0};
}

TEST(InfoImageSize, PngAndJpegHeaders) {
  const auto png = image_size(png_header(640, 480));
  ASSERT_TRUE(png.has_value());
  EXPECT_EQ(png->width, 640u);
  EXPECT_EQ(png->height, 480u);
  const auto jpeg = image_size(jpeg_header(300, 200));
  ASSERT_TRUE(jpeg.has_value());
  EXPECT_EQ(jpeg->width, 300u);
  EXPECT_EQ(jpeg->height, 200u);
  EXPECT_EQ(sniff_image_mime(png_header(1, 1)), "image/png");
  EXPECT_EQ(sniff_image_mime(jpeg_header(1, 1)), "image/jpeg");
  EXPECT_EQ(sniff_image_mime(Bytes{'R', 'I', 'F', 'F'}), "");
}

TEST(InfoImageSize, EveryTruncationIsUnknownNotACrash) {
  for (const Bytes& whole : {png_header(640, 480), jpeg_header(300, 200)})
    for (std::size_t n = 0; n < whole.size() - (whole[0] == 0x89 ? 0 : 4); ++n)
      EXPECT_FALSE(image_size(std::span(whole).first(n)).has_value()) << n << " bytes";
}

TEST(InfoImageSize, HostileHeadersAreUnknown) {
  EXPECT_FALSE(image_size(png_header(0, 10)).has_value());
  EXPECT_FALSE(image_size(png_header(0x80000000u, 10)).has_value()) << "PNG sizes stop at 2^31 - 1";
  Bytes not_ihdr = png_header(8, 8);
  not_ihdr[12] = 'X';
  EXPECT_FALSE(image_size(not_ihdr).has_value());
  Bytes long_segment = jpeg_header(300, 200);
  long_segment[5] = 0xFF;  // APP0 claims 255 bytes
  EXPECT_FALSE(image_size(long_segment).has_value());
  Bytes short_segment = jpeg_header(300, 200);
  short_segment[5] = 1;  // a length below 2 would not move forward
  EXPECT_FALSE(image_size(short_segment).has_value());
  const Bytes scan_first = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x02, 0xFF, 0xC0, 0, 11, 8, 0, 1, 0, 1, 1, 1, 0x11, 0};
  EXPECT_FALSE(image_size(scan_first).has_value()) << "scan data before any frame";
  EXPECT_FALSE(image_size(jpeg_header(300, 0)).has_value()) << "height 0: given later by DNL";
  const Bytes fill(4096, 0xFF);
  EXPECT_FALSE(image_size(fill).has_value());
  Bytes garbage = {0xFF, 0xD8};
  for (int i = 0; i < 4096; ++i) garbage.push_back(static_cast<std::uint8_t>(i * 37 + 11));
  image_size(garbage);  // any answer, but within the bytes (ASan runs this test too)
}

}  // namespace
}  // namespace anim::test
