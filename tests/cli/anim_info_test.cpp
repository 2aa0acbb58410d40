// anim-info through the built tool: the JSON keeps every older key and adds the new sections, --text
// shows them, several inputs make one document (a JSON array, JSON Lines, tables headed by input),
// untrusted image headers and play info give an answer or one error line, never a crash.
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

const std::string kFox = ANIM_ASSETS_DIR "/Fox/glTF-Binary/Fox.glb";
const std::string kCesium = ANIM_ASSETS_DIR "/CesiumMan/glTF-Embedded/CesiumMan.gltf";

// Several inputs are one JSON document: an array of the reports in input order, each naming its
// input, equal to the single reports; one input prints its report alone, naming it too.
TEST(AnimInfoTool, SeveralInputsAreOneJsonArrayOfReportsNamingTheirInputs) {
  TempDir dir;
  const RunResult both = run("anim-info '" + kFox + "' '" + kCesium + "'", dir.path());
  ASSERT_EQ(both.exit_code, 0) << both.err;
  const Json reports = Json::parse(both.out);  // one JSON value, not two back to back
  ASSERT_TRUE(reports.is_array());
  ASSERT_EQ(reports.size(), 2u);
  const Json fox = Json::parse(run("anim-info '" + kFox + "'", dir.path()).out);
  const Json cesium = Json::parse(run("anim-info '" + kCesium + "'", dir.path()).out);
  EXPECT_EQ(fox["input"], kFox);
  EXPECT_EQ(cesium["input"], kCesium);
  EXPECT_EQ(reports[0], fox);
  EXPECT_EQ(reports[1], cesium);
  EXPECT_EQ(both.out, Json::array({fox, cesium}).dump(2) + "\n");  // laid out as one pretty document
  // -j does not change the order or the bytes; stdin is named as error lines name it.
  EXPECT_EQ(run("anim-info -j 1 '" + kFox + "' '" + kCesium + "'", dir.path()).out, both.out);
  EXPECT_EQ(Json::parse(run("anim-info < '" + kFox + "'", dir.path()).out)["input"], "<stdin>");
}

TEST(AnimInfoTool, JsonLinesIsOneCompactReportALine) {
  TempDir dir;
  const RunResult r = run("anim-info --json-lines '" + kFox + "' '" + kCesium + "'", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(line_count(r.out), 2) << r.out;
  const std::string first = r.out.substr(0, r.out.find('\n'));
  const std::string second = r.out.substr(first.size() + 1, r.out.size() - first.size() - 2);
  EXPECT_EQ(Json::parse(first)["input"], kFox);
  EXPECT_EQ(Json::parse(second)["input"], kCesium);
  EXPECT_EQ(Json::parse(first), Json::parse(run("anim-info '" + kFox + "'", dir.path()).out));
  const RunResult one = run("anim-info --json-lines '" + kFox + "'", dir.path());
  EXPECT_EQ(one.out, first + "\n");
}

TEST(AnimInfoTool, TextHeadsEachOfSeveralReportsWithItsInput) {
  TempDir dir;
  const RunResult one = run("anim-info --text '" + kFox + "'", dir.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out.rfind("glTF 2.0, generator ", 0), 0u) << "one report, no heading:\n" << one.out;
  const RunResult cesium = run("anim-info --text '" + kCesium + "'", dir.path());
  const RunResult both = run("anim-info --text '" + kFox + "' '" + kCesium + "'", dir.path());
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_EQ(both.out, "==> " + kFox + " <==\n" + one.out + "\n==> " + kCesium + " <==\n" + cesium.out);
  // Per animation, the bytes of its keyframe data, as in the JSON.
  const Json fox = Json::parse(run("anim-info '" + kFox + "'", dir.path()).out);
  EXPECT_NE(one.out.find("animation Survey: "), std::string::npos);
  EXPECT_NE(one.out.find(" tracks, " + std::to_string(fox["animations"][0]["bytes"].get<std::size_t>()) + " bytes\n"),
            std::string::npos)
      << one.out;
}

// A failing input prints its error line and no report; the array holds the others.
TEST(AnimInfoTool, AFailingInputLeavesTheArrayOfTheOthers) {
  TempDir dir;
  write_file_text(dir / "bad.gltf", "{");
  const RunResult r = run("anim-info '" + kFox + "' bad.gltf '" + kCesium + "'", dir.path());
  EXPECT_EQ(r.exit_code, 1);
  const Json reports = Json::parse(r.out);
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[0]["input"], kFox);
  EXPECT_EQ(reports[1]["input"], kCesium);
  EXPECT_NE(r.err.find("anim-info: error: bad.gltf: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("anim-info: 1 of 3 inputs failed"), std::string::npos) << r.err;
  // All failing: nothing on stdout, not an empty array.
  const RunResult none = run("anim-info bad.gltf bad.gltf", dir.path());
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_EQ(none.out, "");
}

TEST(AnimInfoTool, TextAndJsonLinesCannotBeCombined) {
  TempDir dir;
  const RunResult r = run("anim-info --text --json-lines '" + kFox + "' -o out.txt", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("anim-info: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--text"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir / "out.txt"));
}

TEST(AnimInfoTool, HelpPointsAtTheSchemaInDocs) {
  TempDir dir;
  const RunResult help = run("anim-info --help", dir.path());
  EXPECT_NE(help.out.find("docs/info.md"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("info.h"), std::string::npos) << help.out;
  EXPECT_TRUE(fs::exists(ANIM_SOURCE_DIR "/docs/info.md"));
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
