// bake-skin as a user runs it: help, the outputs of every skinned asset through the Khronos validator,
// error lines and exit codes for each rejection, warnings, pipes and deterministic output.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "libanim/gltf/accessor.h"
#include "libanim/ops/bake_skin.h"
#include "support/assets.h"
#include "support/morph_mesh.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kAssets = ANIM_ASSETS_DIR;

::testing::AssertionResult is_one_line(const std::string& err, const std::string& prefix,
                                       const std::vector<std::string>& parts) {
  if (line_count(err) != 1) return ::testing::AssertionFailure() << "expected one line on stderr, got:\n" << err;
  if (err.rfind(prefix, 0) != 0) return ::testing::AssertionFailure() << "bad prefix: " << err;
  for (const auto& p : parts)
    if (err.find(p) == std::string::npos) return ::testing::AssertionFailure() << "'" << p << "' missing in: " << err;
  return ::testing::AssertionSuccess();
}

TEST(BakeSkinCli, HelpListsEveryOptionExitCodesAndAnExample) {
  TempDir dir;
  const RunResult r = run("bake-skin --help", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty());
  for (const char* s : {"--anim", "--time", "--frames", "--fps", "--from", "--to", "--no-normals", "--max-size",
                        "256MB", "targetNames", "--method", "--mesh", "--all-meshes", "--draco",
                        "--draco-position-bits", "--threads", "Exit codes", "Example:"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  const RunResult v = run("bake-skin --version", dir.path());
  EXPECT_EQ(v.out, "bake-skin (anim-tools) " ANIM_VERSION "\n");
}

TEST(BakeSkinCli, OutputsOfEverySkinnedAssetValidateWithZeroErrors) {
  TempDir dir;
  const std::vector<std::string> files = {"CesiumMan/glTF/CesiumMan.gltf",
                                          "CesiumMan/glTF-Binary/CesiumMan.glb",
                                          "CesiumMan/glTF-Embedded/CesiumMan.gltf",
                                          "CesiumMan/glTF-Draco/CesiumMan.gltf",
                                          "RiggedSimple/glTF-Embedded/RiggedSimple.gltf",
                                          "RiggedSimple/glTF-Draco/RiggedSimple.gltf",
                                          "RiggedFigure/glTF-Binary/RiggedFigure.glb",
                                          "RiggedFigure/glTF-Draco/RiggedFigure.gltf",
                                          "Fox/glTF/Fox.gltf",
                                          "RecursiveSkeletons/glTF-Binary/RecursiveSkeletons.glb",
                                          "SimpleSkin/glTF-Embedded/SimpleSkin.gltf"};
  const std::vector<std::pair<std::string, std::string>> modes = {
      {"rest", ""},
      {"t", "--anim 0 --time 0.6"},
      {"dqs", "--anim 0 --time 0.9 --method dqs"},
      {"frames", "--anim 0 --frames --fps 8"},
      {"draco", "--anim 0 --time 0.3 --draco --draco-position-bits 12"}};
  std::vector<fs::path> outputs;
  for (const auto& file : files)
    for (const auto& [name, args] : modes)
      for (const std::string ext : {".glb", ".gltf"}) {
        std::string flat = file;
        std::replace(flat.begin(), flat.end(), '/', '_');
        const fs::path sub = dir / (flat + "." + name + ext.substr(1));
        fs::create_directories(sub);
        const fs::path out = sub / ("out" + ext);
        const RunResult r =
            run("bake-skin -q " + args + " \"" + kAssets + "/" + file + "\" -o \"" + out.string() + "\"", dir.path());
        EXPECT_EQ(r.exit_code, 0) << file << " " << args << ": " << r.err;
        if (r.exit_code == 0) outputs.push_back(out);
      }
  ASSERT_EQ(outputs.size(), files.size() * modes.size() * 2);
  EXPECT_TRUE(validates(dir.path(), outputs));
}

// --time and --frames need an animation: with --anim left out, the file's only one (said with -v),
// the same bytes as naming it.
TEST(BakeSkinCli, TheOnlyAnimationIsTakenWhenOneIsNeeded) {
  TempDir dir;
  const std::string cesium = "\"" + kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb\"";
  for (const std::string args : {"--time 0.5", "--frames --fps 4"}) {
    const RunResult taken = run("bake-skin -v " + args + " " + cesium + " -o taken.glb", dir.path());
    ASSERT_EQ(taken.exit_code, 0) << args << ": " << taken.err;
    EXPECT_NE(taken.err.find("bake-skin: --anim left out: taking the file's only animation, #0"), std::string::npos)
        << taken.err;
    const RunResult named = run("bake-skin --anim 0 " + args + " " + cesium + " -o named.glb", dir.path());
    ASSERT_EQ(named.exit_code, 0) << named.err;
    EXPECT_EQ(read_file_text(dir / "taken.glb"), read_file_text(dir / "named.glb")) << args;
    EXPECT_TRUE(validates(dir.path(), {"taken.glb"})) << args;
  }
  // Without -v nothing is said; without --time or --frames the rest pose is baked, as before.
  const RunResult quiet = run("bake-skin --time 0.5 " + cesium + " -o quiet.glb", dir.path());
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.err, "");
  const RunResult rest = run("bake-skin -v " + cesium + " -o rest.glb", dir.path());
  EXPECT_EQ(rest.exit_code, 0);
  EXPECT_EQ(rest.err.find("left out"), std::string::npos) << rest.err;
}

TEST(BakeSkinCli, RejectionsPrintOneErrorLineAndWriteNothing) {
  TempDir dir;
  // A joint index out of range: RiggedSimple's skin without its last joint.
  nlohmann::ordered_json broken =
      nlohmann::ordered_json::parse(read_file_text(kAssets + "/RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  broken["skins"][0]["joints"].erase(broken["skins"][0]["joints"].size() - 1);
  write_file_text(dir / "joints.gltf", broken.dump());
  const std::string simple = kAssets + "/RiggedSimple/glTF-Embedded/RiggedSimple.gltf";
  const std::string fox = kAssets + "/Fox/glTF-Binary/Fox.glb";
  struct Case {
    std::string args;
    int exit_code;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {kAssets + "/AnimatedCube/glTF/AnimatedCube.gltf", 4, {"AnimatedCube.gltf: /nodes: ", "nothing to bake"}},
      {"joints.gltf", 1, {"joints.gltf: /meshes/0/primitives/0/attributes/JOINTS_0: ", "joint 1"}},
      // With several animations, the one to bake must be named: the error lists them.
      {fox + " --time 1",
       2,
       {"/animations: ", "--time needs --anim", "3 animations (#0 'Survey', #1 'Walk', #2 'Run')"}},
      {fox + " --frames", 2, {"/animations: ", "--frames needs --anim", "(#0 'Survey', #1 'Walk', #2 'Run')"}},
      {simple + " --anim 0 --frames --fps 0", 2, {"--fps"}},
      {simple + " --anim 0 --frames --draco", 2, {"--draco"}},
      {simple + " --anim 0 --frames --time 1", 2, {"--time"}},
      {simple + " --anim NoSuch", 2, {"/animations: ", "no animation"}},
      {fox + " --anim walk --time 1",
       2,
       {"/animations: ", "no animation 'walk' (did you mean 'Walk'?): the file has 3"}},
      {simple + " --mesh NoSuch", 2, {"/meshes: ", "no skinned or morphed mesh named"}},
      {simple + " --mesh x --all-meshes", 2, {"--all-meshes"}},
      {simple + " --method cubic", 2, {"--method"}},
      {simple + " --threads -1", 2, {"--threads"}},
      {simple + " --threads 100000", 2, {"--threads must be 0 (all cores) to 256"}},
      {simple + " --draco --draco-position-bits 99", 2, {"RiggedSimple.gltf"}},
      // RiggedSimple's animation runs from 0.0416666 s to 2.08333 s.
      {simple + " --anim 0 --frames --from 99", 2, {"/animations/0: ", "--from 99 s is outside the animation (0.0416"}},
      {simple + " --anim 0 --frames --to 0.01", 2, {"/animations/0: ", "--to 0.01 s is outside the animation"}},
      {simple + " --anim 0 --frames --from 1 --to 0.5", 2, {"/animations/0: ", "--from (1 s) must be before --to"}},
      {simple + " --anim 0 --from 1", 2, {"--from needs --frames"}},
      {simple + " --anim 0 --to 1", 2, {"--to needs --frames"}},
      {simple + " --anim 0 --no-normals", 2, {"--no-normals needs --frames"}},
      {simple + " --anim 0 --frames --max-size 12XB", 2, {"--max-size takes bytes with an optional kB, MB or GB"}},
      {simple + " --anim 0 --frames --max-size 2GB", 2, {"--max-size must be 1 byte to 1073741824 bytes", "'2GB'"}},
      {simple + " --anim 0 --frames --max-size 0", 2, {"--max-size must be 1 byte to", "'0'"}},
      {simple + " --anim 0 --frames --max-size 1e3x", 2, {"--max-size takes bytes"}},
  };
  for (const Case& c : cases) {
    const RunResult r = run("bake-skin " + c.args + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << ": " << r.err;
    EXPECT_TRUE(is_one_line(r.err, "bake-skin: error: ", c.mentions)) << c.args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

TEST(BakeSkinCli, TimeOutsideTheAnimationWarnsAndStillBakes) {
  TempDir dir;
  const std::string in = kAssets + "/RiggedSimple/glTF-Binary/RiggedSimple.glb";
  const RunResult r = run("bake-skin " + in + " --anim 0 --time 99 -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_one_line(r.err, "bake-skin: warning: ", {"RiggedSimple.glb: /animations/0: ", "clamped", "baking"}));
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
  const RunResult quiet = run("bake-skin -q " + in + " --anim 0 --time 99 -o quiet.glb", dir.path());
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  EXPECT_EQ(read_file_text(dir / "out.glb"), read_file_text(dir / "quiet.glb"));
}

TEST(BakeSkinCli, WeightsSummingToZeroWarnOncePerPrimitive) {
  TempDir dir;
  Document doc = load_asset(asset("RiggedSimple/glTF-Embedded/RiggedSimple.gltf"));
  Json& attributes = doc.json["meshes"][0]["primitives"][0]["attributes"];
  std::vector<float> w = *read_accessor_floats(doc, attributes["WEIGHTS_0"].get<int>());
  std::fill(w.begin() + 20, w.begin() + 28, 0.0f);  // vertices 5 and 6
  attributes["WEIGHTS_0"] = add_float_accessor(doc, w, "VEC4", false);
  auto files = write_document(std::move(doc), WriteOptions{FileFormat::kEmbedded});
  ASSERT_TRUE(files.has_value());
  write_file_text(dir / "zero.gltf", std::string(files->front().bytes.begin(), files->front().bytes.end()));
  const RunResult r = run("bake-skin zero.gltf -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(
      is_one_line(r.err, "bake-skin: warning: ",
                  {"zero.gltf: /meshes/0/primitives/0/attributes/WEIGHTS_0: ", "2 vertices", "vertex 5", "sum"}));
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
}

TEST(BakeSkinCli, ChainsInAPipeAndIsDeterministicAcrossThreadCounts) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  const RunResult pipe = run("cat " + in + " | bake-skin --anim 0 --time 0.5 | anim-info", dir.path());
  EXPECT_EQ(pipe.exit_code, 0) << pipe.err;
  EXPECT_FALSE(pipe.out.empty());
  ASSERT_EQ(run("bake-skin " + in + " --anim 0 --frames --threads 1 -o a.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("bake-skin " + in + " --anim 0 --frames --threads 3 -o b.glb", dir.path()).exit_code, 0);
  ASSERT_EQ(run("bake-skin " + in + " --anim 0 --frames -o c.glb", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "a.glb"), read_file_text(dir / "b.glb"));
  EXPECT_EQ(read_file_text(dir / "a.glb"), read_file_text(dir / "c.glb"));
}

// The tools write a file piece by piece, straight from the document's buffers (OutputBytes::kPieces);
// what lands in a file, on stdout and in a .gltf's .bin is the op's result written joined.
TEST(BakeSkinCli, FramesWrittenInPiecesAreTheOpsResultWrittenJoined) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  BakeSkinOptions options;
  options.animation = "0";
  options.mode = BakeMode::kFrames;
  auto joined_files = [&](FileFormat format, const std::string& bin_name) {
    Document doc = load_asset(in);
    EXPECT_TRUE(bake_skin(doc, options).has_value());
    WriteOptions write;
    write.format = format;
    write.bin_name = bin_name;
    auto files = write_document(std::move(doc), write);
    EXPECT_TRUE(files.has_value());
    std::vector<std::pair<std::string, std::string>> texts;  // relative path, bytes
    for (const OutputFile& f : *files) texts.emplace_back(f.relative_path, std::string(f.bytes.begin(), f.bytes.end()));
    return texts;
  };
  const auto glb = joined_files(FileFormat::kGlb, "out.bin");
  ASSERT_EQ(glb.size(), 1u);
  ASSERT_EQ(run("bake-skin " + in + " --anim 0 --frames -o a.glb", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "a.glb"), glb[0].second);
  const RunResult piped = run("bake-skin " + in + " --anim 0 --frames | cat", dir.path());
  EXPECT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.out, glb[0].second);
  // A .gltf: its .bin (and the texture, unpacked) are side files.
  const auto gltf = joined_files(FileFormat::kGltf, "b.bin");
  ASSERT_GE(gltf.size(), 2u);
  EXPECT_EQ(gltf[1].first, "b.bin");
  ASSERT_EQ(run("bake-skin " + in + " --anim 0 --frames -o b.gltf", dir.path()).exit_code, 0);
  EXPECT_EQ(read_file_text(dir / "b.gltf"), gltf[0].second);
  for (std::size_t i = 1; i < gltf.size(); ++i) EXPECT_EQ(read_file_text(dir / gltf[i].first), gltf[i].second);
}

void write_embedded(Document doc, const fs::path& path) {
  auto files = write_document(std::move(doc), WriteOptions{FileFormat::kEmbedded});
  ASSERT_TRUE(files.has_value());
  write_file_text(path, std::string(files->front().bytes.begin(), files->front().bytes.end()));
}

TEST(BakeSkinCli, AMorphOnlyMeshIsBakedAtTheTimeAndKeptByFramesAndBothValidate) {
  TempDir dir;
  const MorphMesh morph;
  Document doc = morph.document();
  doc.json["meshes"][0]["extras"] = {{"targetNames", {"open", "close"}}, {"kept", true}};
  write_embedded(std::move(doc), dir / "morph.gltf");
  const std::string input = read_file_text(dir / "morph.gltf");
  const RunResult r = run("bake-skin morph.gltf --anim Morph --time 1.5 -o baked.gltf", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Document out = load_asset(dir / "baked.gltf");
  const Json& mesh = out.json["meshes"][out.json["nodes"][0]["mesh"].get<int>()];
  const Json& prim = mesh["primitives"][0];
  EXPECT_FALSE(prim.contains("targets"));
  EXPECT_FALSE(mesh.contains("weights"));
  EXPECT_EQ(mesh["extras"], Json({{"kept", true}}));  // the names went with the targets
  EXPECT_FALSE(out.json.contains("animations"));      // its only channel animated the frozen weights
  const std::vector<float> p = *read_accessor_floats(out, prim["attributes"]["POSITION"].get<int>());
  const std::vector<float> expected = morph.morphed_positions(morph.weights_at(1.5f));  // weights (0.625, 0.75)
  ASSERT_EQ(p.size(), expected.size());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p[i], expected[i], 1e-6f) << i;

  const RunResult frames = run("bake-skin morph.gltf --anim Morph --frames -o frames.glb", dir.path());
  ASSERT_EQ(frames.exit_code, 0) << frames.err;
  EXPECT_TRUE(is_one_line(frames.err, "bake-skin: warning: ", {"morph.gltf: /nodes/0: ", "already vertex animation"}));
  EXPECT_TRUE(validates(dir.path(), {"baked.gltf", "frames.glb"}));
  EXPECT_EQ(read_file_text(dir / "morph.gltf"), input);
}

TEST(BakeSkinCli, DanglingAccessorsAndAbsurdFramesAreOneErrorLineAndNoOutput) {
  TempDir dir;
  const std::string simple = kAssets + "/RiggedSimple/glTF-Embedded/RiggedSimple.gltf";
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(read_file_text(simple));
  nlohmann::ordered_json position = j, ibm = j;
  position["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9999;
  write_file_text(dir / "position.gltf", position.dump());
  ibm["skins"][0]["inverseBindMatrices"] = 9999;
  write_file_text(dir / "ibm.gltf", ibm.dump());
  // Key times stretched to 10^6 s: --frames at 30 fps would be 3 * 10^7 frames.
  Document doc = load_asset(simple);
  for (Json& sampler : doc.json["animations"][0]["samplers"]) {
    std::vector<float> times = *read_accessor_floats(doc, sampler["input"].get<int>());
    for (float& t : times) t *= 1e6f;
    sampler["input"] = add_float_accessor(doc, times, "SCALAR", true);
  }
  write_embedded(std::move(doc), dir / "long.gltf");
  struct Case {
    std::string args;
    std::string input;
    int exit_code;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      // The reader's validation at load or bake-skin's own check, whichever sees it first.
      {"position.gltf", "position.gltf", 1, {"position.gltf: /meshes/0/primitives/0/attributes/POSITION: ", "9999"}},
      {"ibm.gltf", "ibm.gltf", 1, {"ibm.gltf: /skins/0/inverseBindMatrices: ", "9999"}},
      {"long.gltf --anim 0 --frames",
       "long.gltf",
       2,
       {"long.gltf: /animations/0: ", "frames", "keys a track may have", "lower --fps"}},
  };
  for (const Case& c : cases) {
    const std::string before = read_file_text(dir / c.input);
    const RunResult r = run("bake-skin " + c.args + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << ": " << r.err;
    EXPECT_TRUE(is_one_line(r.err, "bake-skin: error: ", c.mentions)) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_EQ(read_file_text(dir / c.input), before) << c.args;
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir.path()))
      files += e.path().filename() != "position.gltf" && e.path().filename() != "ibm.gltf" &&
               e.path().filename() != "long.gltf";
    EXPECT_EQ(files, 0u) << c.args << ": no output or temp file is left";
  }
}

// The one morph target list of a primitive, with the POSITION deltas of each target.
std::vector<std::vector<float>> target_positions(const Document& doc, const Json& prim) {
  std::vector<std::vector<float>> out;
  for (const Json& t : prim["targets"]) out.push_back(*read_accessor_floats(doc, t["POSITION"].get<int>()));
  return out;
}

TEST(BakeSkinCli, FramesSpanPositionsOnlyAndTargetNamesValidate) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  const RunResult r = run(
      "bake-skin " + in + " --anim 0 --frames --fps 10 --from 0.5 --to 1.5 --no-normals -v -o span.gltf", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 11 frames from 0.5 s to 1.5 s: the first is the mesh, each of the 10 others a target.
  EXPECT_NE(r.err.find("bake-skin: node 2: mesh 0 baked, 3273 vertices, 10 morph targets\n"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bake-skin: baked #0 into morph targets: 11 frames at 10 fps\n"), std::string::npos) << r.err;
  const Document out = load_asset(dir / "span.gltf");
  const Json& mesh = out.json["meshes"][0];
  const Json& prim = mesh["primitives"][0];
  ASSERT_EQ(prim["targets"].size(), 10u);
  EXPECT_TRUE(prim["attributes"].contains("NORMAL"));  // the base keeps its normals
  for (const Json& t : prim["targets"]) EXPECT_EQ(t.size(), 1u) << t.dump() << ": POSITION only";
  for (const auto& d : target_positions(out, prim))
    EXPECT_TRUE(std::any_of(d.begin(), d.end(), [](float x) { return x != 0.0f; })) << "an all-zero target";
  ASSERT_EQ(mesh["extras"]["targetNames"].size(), 10u);
  EXPECT_EQ(mesh["extras"]["targetNames"][0], "frame_0001_0.600s");
  EXPECT_EQ(mesh["extras"]["targetNames"][9], "frame_0010_1.500s");
  EXPECT_TRUE(validates(dir.path(), {"span.gltf"}));
}

TEST(BakeSkinCli, MaxSizeRefusesWithTheEstimateExitTwoAndNoOutputAndLargerBudgetsBake) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  // 60 frames at 30 fps: 59 targets x 3273 vertices x 24 bytes and 14.4 kB of weights, 4.65 MB.
  const RunResult r = run("bake-skin " + in + " --anim 0 --frames --max-size 1MB -o out.glb", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(is_one_line(r.err, "bake-skin: error: ",
                          {"CesiumMan.glb: /animations/0: ", "--frames would write about 4.65 MB",
                           "(59 morph targets x 3273 vertices x 24 bytes, and 14.4 kB of weights for 60 frames)",
                           "more than --max-size 1 MB: use a lower --fps, a shorter --from/--to span, --no-normals or "
                           "a larger --max-size"}));
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  // The same bake within the default (256MB), a budget in bytes, and positions only in less.
  for (const std::string& args : {std::string(), std::string(" --max-size 4648968"),
                                  std::string(" --no-normals --max-size 2.4MB"), std::string(" --max-size 0.005gb")}) {
    const RunResult ok = run("bake-skin " + in + " --anim 0 --frames" + args + " -o ok.glb", dir.path());
    EXPECT_EQ(ok.exit_code, 0) << args << ": " << ok.err;
    EXPECT_TRUE(ok.err.empty()) << args << ": " << ok.err;
    EXPECT_TRUE(fs::exists(dir / "ok.glb")) << args;
    fs::remove(dir / "ok.glb");
  }
  const RunResult short_by_one =
      run("bake-skin " + in + " --anim 0 --frames --max-size 4648967 -o out.glb", dir.path());
  EXPECT_EQ(short_by_one.exit_code, 2) << short_by_one.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(BakeSkinCli, ProgressIsDrawnOnATerminalOnlyAndNeverInAFile) {
  TempDir dir;
  const std::string in = kAssets + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  // stderr to a file (run's capture): no progress line, not even a carriage return.
  const RunResult file = run("bake-skin " + in + " --anim 0 --frames --fps 60 -v -o a.glb", dir.path());
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(file.err.find('\r'), std::string::npos) << file.err;
  EXPECT_EQ(file.err.find("baking frames"), std::string::npos) << file.err;
  EXPECT_EQ(line_count(file.err), 2) << file.err;  // the two -v lines
  // On a terminal (util-linux script gives the tool a pseudo-terminal): "baking frames N/M" in place,
  // cleared at the end; with -q nothing. The output bytes are the same either way.
  if (run("command -v script", dir.path()).exit_code != 0) GTEST_SKIP() << "no script(1) to provide a terminal";
  const std::string bake = "bake-skin " + in + " --anim 0 --frames --fps 60";
  const RunResult tty = run("script -qec \"" + bake + " -o b.glb\" /dev/null", dir.path());
  ASSERT_EQ(tty.exit_code, 0) << tty.out << tty.err;
  EXPECT_NE(tty.out.find("\rbake-skin: baking frames "), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("/119"), std::string::npos) << tty.out;  // 119 frames at 60 fps
  const RunResult quiet = run("script -qec \"" + bake + " -q -o c.glb\" /dev/null", dir.path());
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out << quiet.err;
  EXPECT_EQ(quiet.out.find("baking frames"), std::string::npos) << quiet.out;
  EXPECT_EQ(read_file_text(dir / "a.glb"), read_file_text(dir / "b.glb"));
  EXPECT_EQ(read_file_text(dir / "a.glb"), read_file_text(dir / "c.glb"));
}

}  // namespace
}  // namespace anim::test
