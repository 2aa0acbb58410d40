// Every shared asset passes through retime --scale 1 and offset --by 0, written in every format and
// read back, as the same document: same JSON objects, same accessor data, same images, same sampled
// animation, Draco data still compressed and decoding to the same vertices.
#include <gtest/gtest.h>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/draco_mesh.h"
#include "libanim/ops/offset.h"
#include "libanim/ops/retime.h"
#include "support/assets.h"

namespace anim::test {
namespace {

constexpr float kSampleTolerance = 1e-6f;

// Writes and reads back through the in-memory files write_document produced.
Document write_and_reparse(Document doc, FileFormat format) {
  WriteOptions options;
  options.format = format;
  options.bin_name = "roundtrip.bin";
  auto files = write_document(std::move(doc), options);
  EXPECT_TRUE(files.has_value());
  if (!files) return {};
  const std::vector<OutputFile> side(files->begin() + 1, files->end());
  const UriReader reader = [side](const std::string& relative) -> Result<Bytes> {
    for (const auto& f : side)
      if (f.relative_path == relative) return f.bytes;
    return make_error(ErrorCode::kIo, "not written: " + relative);
  };
  auto back = parse_document((*files)[0].bytes, reader);
  EXPECT_TRUE(back.has_value()) << (back ? "" : back.error().pointer + ": " + back.error().message);
  return back ? std::move(*back) : Document{};
}

Bytes image_copy(const Document& doc, std::size_t i) {
  const std::span<const std::uint8_t> bytes = image_data(doc, i);
  return Bytes(bytes.begin(), bytes.end());
}

void expect_same_document(const Document& a, const Document& b, const std::string& label) {
  // Everything but the byte containers must be identical JSON.
  for (const auto& [key, value] : a.json.items()) {
    if (key == "buffers" || key == "bufferViews" || key == "accessors" || key == "images") continue;
    ASSERT_TRUE(b.json.contains(key)) << label << ": lost " << key;
    EXPECT_EQ(value, b.json[key]) << label << ": " << key << " differs";
  }
  for (const auto& [key, value] : b.json.items())
    EXPECT_TRUE(a.json.contains(key) || key == "buffers" || key == "bufferViews") << label << ": gained " << key;

  ASSERT_EQ(count_of(a.json, "accessors"), count_of(b.json, "accessors")) << label;
  for (std::size_t i = 0; i < count_of(a.json, "accessors"); ++i) {
    Json ja = a.json["accessors"][i], jb = b.json["accessors"][i];
    for (Json* j : {&ja, &jb}) {
      j->erase("bufferView");
      j->erase("byteOffset");
      j->erase("sparse");
    }
    EXPECT_EQ(ja, jb) << label << ": accessor " << i;
    if (!a.json["accessors"][i].contains("bufferView") && !a.json["accessors"][i].contains("sparse")) continue;
    auto fa = read_accessor_floats(a, static_cast<int>(i));
    auto fb = read_accessor_floats(b, static_cast<int>(i));
    ASSERT_TRUE(fa && fb) << label << ": accessor " << i;
    EXPECT_EQ(*fa, *fb) << label << ": data of accessor " << i;
  }

  ASSERT_EQ(count_of(a.json, "images"), count_of(b.json, "images")) << label;
  for (std::size_t i = 0; i < count_of(a.json, "images"); ++i) {
    EXPECT_EQ(image_copy(a, i), image_copy(b, i)) << label << ": image " << i;
    EXPECT_EQ(a.json["images"][i].value("name", ""), b.json["images"][i].value("name", "")) << label;
  }

  for (std::size_t m = 0; m < count_of(a.json, "meshes"); ++m) {
    for (std::size_t p = 0; p < a.json["meshes"][m]["primitives"].size(); ++p) {
      const Json& prim = a.json["meshes"][m]["primitives"][p];
      if (!prim.contains("extensions") || !prim["extensions"].contains("KHR_draco_mesh_compression")) continue;
      auto da = decode_draco_primitive(a, static_cast<int>(m), static_cast<int>(p));
      auto db = decode_draco_primitive(b, static_cast<int>(m), static_cast<int>(p));
      ASSERT_TRUE(da && db) << label << ": Draco mesh " << m;
      EXPECT_EQ(da->indices, db->indices) << label;
      ASSERT_EQ(da->attributes.size(), db->attributes.size());
      for (std::size_t k = 0; k < da->attributes.size(); ++k)
        EXPECT_EQ(da->attributes[k].bytes, db->attributes[k].bytes) << label << ": " << da->attributes[k].semantic;
    }
  }

  ASSERT_EQ(count_of(a.json, "animations"), count_of(b.json, "animations"));
  for (std::size_t i = 0; i < count_of(a.json, "animations"); ++i) {
    auto ca = read_clip(a, static_cast<int>(i));
    auto cb = read_clip(b, static_cast<int>(i));
    ASSERT_TRUE(ca && cb) << label;
    ASSERT_EQ(ca->tracks.size(), cb->tracks.size());
    for (std::size_t t = 0; t < ca->tracks.size(); ++t) {
      const Track& ta = ca->tracks[t];
      const Track& tb = cb->tracks[t];
      std::vector<float> va(ta.width), vb(tb.width);
      ASSERT_EQ(ta.width, tb.width);
      for (int s = 0; s <= 40; ++s) {
        const float time = ca->start_s() - 0.1f + (ca->duration_s() + 0.2f) * s / 40.0f;
        sample_track(ta, time, va);
        sample_track(tb, time, vb);
        for (int c = 0; c < ta.width; ++c)
          ASSERT_NEAR(va[c], vb[c], kSampleTolerance)
              << label << ": animation " << i << " track " << t << " t=" << time;
      }
    }
  }
}

class AssetRoundTrip : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(AssetRoundTrip, PassThroughKeepsTheDocument) {
  const auto path = GetParam();
  const Document original = load_asset(path);
  Document edited = load_asset(path);
  RetimeOptions retime_options;
  retime_options.scale = 1.0;
  ASSERT_TRUE(retime(edited, retime_options).has_value());
  ASSERT_TRUE(offset(edited, OffsetOptions{}).has_value());
  for (const FileFormat format : {FileFormat::kGlb, FileFormat::kGltf, FileFormat::kEmbedded}) {
    const std::string label = path.filename().string() + " as format " + std::to_string(static_cast<int>(format));
    const Document back = write_and_reparse(edited, format);
    expect_same_document(original, back, label);
    EXPECT_EQ(has_draco_meshes(original.json), has_draco_meshes(back.json)) << label;
  }
}

class DracoAsset : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(DracoAsset, NoDracoDecodesToTheSameVertices) {
  const auto path = GetParam();
  const Document original = load_asset(path);
  ASSERT_TRUE(has_draco_meshes(original.json));
  Document plain = load_asset(path);
  ASSERT_TRUE(decompress_draco_meshes(plain).has_value());
  const Document back = write_and_reparse(std::move(plain), FileFormat::kGlb);
  EXPECT_FALSE(has_draco_meshes(back.json));
  for (std::size_t m = 0; m < count_of(original.json, "meshes"); ++m) {
    auto decoded = decode_draco_primitive(original, static_cast<int>(m), 0);
    ASSERT_TRUE(decoded.has_value());
    for (const auto& attribute : decoded->attributes) {
      const int acc = back.json["meshes"][m]["primitives"][0]["attributes"][attribute.semantic].get<int>();
      const auto view = back.json["accessors"][acc]["bufferView"].get<int>();
      const auto bytes = buffer_view_bytes(back, view);
      EXPECT_EQ(Bytes(bytes.begin(), bytes.end()), attribute.bytes) << attribute.semantic;
    }
    auto indices = read_accessor_uints(back, back.json["meshes"][m]["primitives"][0]["indices"].get<int>());
    ASSERT_TRUE(indices.has_value());
    EXPECT_EQ(*indices, decoded->indices);
  }
}

std::string test_name(const ::testing::TestParamInfo<std::filesystem::path>& info) {
  std::string s = std::filesystem::relative(info.param, ANIM_ASSETS_DIR).string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

std::vector<std::filesystem::path> draco_assets() {
  std::vector<std::filesystem::path> out;
  for (const auto& p : all_shared_assets())
    if (p.parent_path().filename() == "glTF-Draco") out.push_back(p);
  return out;
}

INSTANTIATE_TEST_SUITE_P(SharedAssets, AssetRoundTrip, ::testing::ValuesIn(all_shared_assets()), test_name);
INSTANTIATE_TEST_SUITE_P(SharedAssets, DracoAsset, ::testing::ValuesIn(draco_assets()), test_name);

}  // namespace
}  // namespace anim::test
