// anim-info through the built tool: the JSON keeps every older key and adds the new sections, --text
// shows them, untrusted image headers and play info give an answer or one error line, never a crash.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/fixtures.h"
#include "support/run.h"

namespace anim::test {
namespace {

using Json = nlohmann::ordered_json;

TEST(AnimInfoTool, JsonKeepsTheOlderKeysAndAddsTheNewOnes) {
  TempDir dir;
  const RunResult r = run("anim-info " ANIM_ASSETS_DIR "/Fox/glTF-Binary/Fox.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  for (const char* key :
       {"skins", "animations", "meshes", "draco", "asset", "extensionsUsed", "extensionsRequired", "scene", "scenes",
        "node_count", "hierarchy_depth", "materials", "texture_count", "images", "sizes"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"index", "name", "start_s", "end_s", "duration_s", "tracks", "mode", "weight"})
    EXPECT_TRUE(j["animations"][0].contains(key)) << key;
  for (const char* key : {"index", "name", "primitives", "draco", "vertices", "indices", "morph_targets"})
    EXPECT_TRUE(j["meshes"][0].contains(key)) << key;
  EXPECT_EQ(j["images"][0]["width"], 1024);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(AnimInfoTool, TextShowsTheNewSections) {
  TempDir dir;
  const RunResult r = run("anim-info --text " ANIM_ASSETS_DIR "/Fox/glTF-Binary/Fox.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* part :
       {"extensions used: none; required: none\n", "scene #0 (default): root nodes 0 1\n",
        "nodes: 26, hierarchy depth ", "mesh fox1: 1 primitives, 1728 vertices", "material fox_material\n",
        "textures: 1\n", "image #0: image/png, 1024x1024, 26764 bytes\n", "bytes: JSON ", "  buffer #0: "})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " in\n" << r.out;
}

// The fixture with one image whose bytes are `image` (a data URI, so the tool reads them).
std::string with_image(const std::vector<std::uint8_t>& image, const char* mime) {
  Json j = fixture_json();
  j["images"] = {{{"name", "Hostile"}, {"uri", make_data_uri(mime, image)}}};
  return j.dump();
}

TEST(AnimInfoTool, TruncatedOrLyingImageHeadersGiveUnknownSizes) {
  TempDir dir;
  const std::vector<std::uint8_t> png_signature_only = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13};
  // A JPEG whose APP0 segment claims more bytes than the file has.
  const std::vector<std::uint8_t> jpeg_lying = {0xFF, 0xD8, 0xFF, 0xE0, 0xFF, 0xF0, 'J', 'F', 'I', 'F'};
  for (const auto& [bytes, mime] : {std::pair{png_signature_only, "image/png"}, std::pair{jpeg_lying, "image/jpeg"}}) {
    write_file_text(dir / "in.gltf", with_image(bytes, mime));
    const RunResult r = run("anim-info in.gltf", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json image = Json::parse(r.out)["images"][0];
    EXPECT_EQ(image["bytes"], bytes.size());
    EXPECT_TRUE(image["width"].is_null()) << mime;
    EXPECT_TRUE(image["height"].is_null()) << mime;
    EXPECT_EQ(image["mimeType"], mime);
    EXPECT_NE(run("anim-info --text in.gltf", dir.path())
                  .out.find("image Hostile: " + std::string(mime) + ", size unknown, "),
              std::string::npos);
  }
}

TEST(AnimInfoTool, MalformedPlayInfoIsOneErrorLine) {
  TempDir dir;
  Json j = fixture_json();
  j["animations"][0]["extras"] = {{"anim_tools", {{"mode", "cycle"}, {"weight", -1}}}};
  write_file_text(dir / "bad.gltf", j.dump());
  const RunResult bad = run("anim-info bad.gltf -o out.json", dir.path());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_TRUE(
      is_error_line(bad.err, "anim-info",
                    {"bad.gltf: /animations/0/extras/anim_tools/weight: ", "weight must be a positive number"}));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  j["animations"][0]["extras"]["anim_tools"]["weight"] = 3;
  write_file_text(dir / "good.gltf", j.dump());
  const RunResult good = run("anim-info good.gltf", dir.path());
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_EQ(Json::parse(good.out)["animations"][0]["mode"], "cycle");
  EXPECT_EQ(Json::parse(good.out)["animations"][0]["weight"], 3);
}

}  // namespace
}  // namespace anim::test
