// Files that shrink (issue 23): an output holds only buffer bytes something references, so dropping
// or compressing animations gives their bytes back, and a file no edit touched keeps its bytes.
// (Every tool's golden runs are checked for dead bytes in validator_test.cpp.)
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "support/assets.h"
#include "support/dead_bytes.h"
#include "support/gltf_builder.h"
#include "support/run.h"

namespace anim::test {
namespace {

std::size_t file_bytes(const fs::path& p) { return static_cast<std::size_t>(fs::file_size(p)); }

// The bytes of the accessors (count x element size) that animation `index`'s samplers use.
std::size_t animation_accessor_bytes(const fs::path& glb, std::size_t index) {
  const Json j = load_asset(glb).json;
  std::set<std::size_t> used;
  for (const auto& s : j["animations"][index]["samplers"]) {
    used.insert(s["input"].get<std::size_t>());
    used.insert(s["output"].get<std::size_t>());
  }
  std::size_t total = 0;
  for (const std::size_t a : used)
    total += j["accessors"][a]["count"].get<std::size_t>() * dead_bytes_detail::element_bytes(j["accessors"][a]);
  return total;
}

TEST(DeadBytes, TheCheckerFindsBytesNothingReferences) {
  TempDir dir;
  GltfBuilder b;
  b.json["asset"] = {{"version", "2.0"}};
  const int view = b.add_view(Bytes(100, 0));
  b.add_accessor(view, 5126, "SCALAR", 2, 8);  // reads [8, 16) of 100 bytes
  const Bytes glb = b.glb();
  write_file_text(dir / "planted.glb", std::string(glb.begin(), glb.end()));
  const DeadBytes d = dead_bytes(dir / "planted.glb");
  EXPECT_EQ(d.buffer_bytes, 100u);
  EXPECT_EQ(d.dead, 92u) << "the 8 bytes before and the 84 after the accessor";
  EXPECT_EQ(d.where, "[0, 8)");
  EXPECT_FALSE(no_dead_bytes(dir.path(), {"planted.glb"}));

  // Any tool writes only the accessor's bytes (anim-offset --by 0 edits nothing).
  ASSERT_EQ(run("anim-offset --by 0 planted.glb -o out.glb", dir.path()).exit_code, 0);
  EXPECT_TRUE(no_dead_bytes(dir.path(), {"out.glb"}));
  EXPECT_EQ(dead_bytes(dir / "out.glb").buffer_bytes, 8u);
  EXPECT_TRUE(validates(dir.path(), {"out.glb"}));
}

TEST(DeadBytes, AnUntouchedFileKeepsItsBytes) {
  TempDir dir;
  for (const char* a : {"Fox/glTF-Binary/Fox.glb", "CesiumMan/glTF-Binary/CesiumMan.glb"}) {
    const fs::path in = asset(a);
    ASSERT_EQ(run("anim-offset --by 0 " + in.string() + " -o once.glb", dir.path()).exit_code, 0);
    ASSERT_EQ(run("anim-offset --by 0 once.glb -o twice.glb", dir.path()).exit_code, 0);
    EXPECT_EQ(read_file_text(dir / "once.glb"), read_file_text(dir / "twice.glb")) << a;
    EXPECT_TRUE(no_dead_bytes(dir.path(), {"once.glb"})) << a;
  }
}

TEST(DeadBytes, ADroppedAnimationGivesItsBytesBack) {
  TempDir dir;
  const fs::path fox = asset("Fox/glTF-Binary/Fox.glb");
  const std::size_t survey = animation_accessor_bytes(fox, 0);
  ASSERT_GT(survey, 20000u);
  ASSERT_EQ(run("anim-prune --drop-anim Survey --drop-unused " + fox.string() + " -o pruned.glb", dir.path()).exit_code,
            0);
  EXPECT_LE(file_bytes(dir / "pruned.glb") + survey, file_bytes(fox))
      << "the file shrinks by at least Survey's " << survey << " bytes of keys";
  EXPECT_TRUE(no_dead_bytes(dir.path(), {"pruned.glb"}));
  EXPECT_TRUE(validates(dir.path(), {"pruned.glb"}));
}

TEST(DeadBytes, CompressedAnimationsShrinkTheBuffer) {
  TempDir dir;
  const fs::path fox = asset("Fox/glTF-Binary/Fox.glb");
  ASSERT_EQ(run("anim-compress --report r.json " + fox.string() + " -o c.glb", dir.path()).exit_code, 0);
  const nlohmann::json report = nlohmann::json::parse(read_file_text(dir / "r.json"));
  std::size_t saved = 0;
  for (const auto& a : report["animations"])
    saved += a["bytes_before"].get<std::size_t>() - a["bytes_after"].get<std::size_t>();
  ASSERT_GT(saved, 5000u);
  const DeadBytes before = dead_bytes(fox), after = dead_bytes(dir / "c.glb");
  // The buffer loses what the keys lost (up to 3 bytes of alignment padding per accessor aside).
  const std::size_t accessors = load_asset(dir / "c.glb").json["accessors"].size();
  EXPECT_LE(after.buffer_bytes + saved, before.buffer_bytes + 3 * accessors)
      << "buffer " << before.buffer_bytes << " -> " << after.buffer_bytes << ", keys saved " << saved;
  EXPECT_LT(file_bytes(dir / "c.glb"), file_bytes(fox));
  EXPECT_EQ(after.dead, 0u) << after.where;
}

}  // namespace
}  // namespace anim::test
