// Document-level compression: the world-space bound checked independently over generated rigs
// (fixed seeds) and the shared assets, what is kept exactly, constant tracks, pass-through and
// rejections.
#include "libanim/ops/compress.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "support/assets.h"
#include "support/gltf_builder.h"
#include "support/hostile_clips.h"

namespace anim::test {
namespace {

// A generated rig: a chain of `bones` nodes with a side branch, every bone turning smoothly (a sum
// of sines per axis, sampled at 60 keys per second over 2 s), the root moving, one bone scaling;
// with `morph_targets`, the branch also holds a triangle with that many targets whose weights move.
Json generated_rig(unsigned seed, int bones, int morph_targets = 0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), length(0.2f, 1.0f), rate(0.5f, 4.0f);
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0}}}});
  Json nodes = Json::array();
  for (int i = 0; i < bones; ++i) {
    Json node = {{"name", "bone" + std::to_string(i)}};
    if (i > 0) node["translation"] = {unit(rng) * 0.3f, length(rng), unit(rng) * 0.3f};
    if (i + 1 < bones) node["children"] = {i + 1};
    nodes.push_back(node);
  }
  // The side branch hangs off the middle bone.
  nodes[bones / 2]["children"].push_back(bones);
  nodes.push_back({{"name", "branch"}, {"translation", {length(rng), 0.0f, 0.0f}}});
  b.json["nodes"] = nodes;
  const int keys = 121;
  std::vector<float> times;
  for (int k = 0; k < keys; ++k) times.push_back(2.0f * k / (keys - 1));
  const int input = b.add_floats(times, "SCALAR", 1, true);
  Json samplers = Json::array(), channels = Json::array();
  const auto add = [&](const std::vector<float>& values, const char* type, int components, int node, const char* path) {
    samplers.push_back({{"input", input}, {"output", b.add_floats(values, type, components)}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  for (int node = 0; node <= bones; ++node) {
    const glm::vec3 amp(unit(rng), unit(rng), unit(rng)), freq(rate(rng), rate(rng), rate(rng));
    std::vector<float> rotations;
    for (const float t : times) {
      const glm::quat q = glm::quat(amp * glm::sin(freq * t));
      rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
    }
    add(rotations, "VEC4", 4, node, "rotation");
  }
  std::vector<float> root, scale;
  for (const float t : times) {
    root.insert(root.end(), {0.3f * std::sin(2 * t), 0.1f * t, 0.0f});
    const float s = 1.0f + 0.2f * std::sin(3 * t);
    scale.insert(scale.end(), {s, s, s});
  }
  add(root, "VEC3", 3, 0, "translation");
  add(scale, "VEC3", 3, 1, "scale");
  if (morph_targets > 0) {
    Json targets = Json::array();
    for (int k = 0; k < morph_targets; ++k)
      targets.push_back({{"POSITION", b.add_floats({0, 0, 0.1f * (k + 1), 0, 0, 0, 0.2f, 0, 0}, "VEC3", 3, true)}});
    b.json["meshes"] =
        Json::array({Json{{"primitives",
                           {{{"attributes", {{"POSITION", b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true)}}},
                             {"targets", targets}}}}}});
    b.json["nodes"][bones]["mesh"] = 0;
    std::vector<float> weights;
    for (const float t : times)
      for (int k = 0; k < morph_targets; ++k) weights.push_back(0.5f + 0.5f * std::sin(rate(rng) * t + k));
    add(weights, "SCALAR", 1, bones, "weights");
  }
  b.json["animations"] = Json::array({Json{{"name", "Wave"}, {"samplers", samplers}, {"channels", channels}}});
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

// The rotation of a world matrix with a uniform scale (the generated rigs' only kind).
glm::quat rotation_of(const glm::mat4& m) {
  const glm::mat3 r(glm::normalize(glm::vec3(m[0])), glm::normalize(glm::vec3(m[1])), glm::normalize(glm::vec3(m[2])));
  return glm::normalize(glm::quat_cast(r));
}

// The largest world-space error of animation `index` of `after` against `before`, measured here
// without the op's code: every node's origin, and points `distance` away along 14 directions (the
// axes and the cube's diagonals, in the node's frame), at 240 Hz and at 2000 random instants.
double measured_error(const Document& before, const Document& after, int index, double distance) {
  auto tree = read_node_tree(before);
  auto a = read_clip(before, index);
  auto b = read_clip(after, index);
  EXPECT_TRUE(tree && a && b);
  if (!tree || !a || !b) return 1e30;
  std::vector<float> instants;
  const float start = a->start_s(), end = a->end_s();
  for (int i = 0; i <= static_cast<int>((end - start) * 240); ++i) instants.push_back(start + i / 240.0f);
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> when(start, end);
  for (int i = 0; i < 2000; ++i) instants.push_back(when(rng));
  std::vector<glm::vec3> directions;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if ((x != 0) + (y != 0) + (z != 0) == 1 || (x != 0 && y != 0 && z != 0))
          directions.push_back(glm::normalize(glm::vec3(x, y, z)));
  double worst = 0;
  for (const float t : instants) {
    const ScenePose pa = pose_scene(*tree, &*a, t), pb = pose_scene(*tree, &*b, t);
    for (std::size_t n = 0; n < pa.world.size(); ++n) {
      worst = std::max(worst, static_cast<double>(glm::length(glm::vec3(pa.world[n][3] - pb.world[n][3]))));
      // The far points: a direction in the node's rotated frame, `distance` long in world units.
      const glm::quat ra = rotation_of(pa.world[n]), rb = rotation_of(pb.world[n]);
      for (const glm::vec3& d : directions) {
        const glm::vec3 fa = glm::vec3(pa.world[n][3]) + ra * d * static_cast<float>(distance);
        const glm::vec3 fb = glm::vec3(pb.world[n][3]) + rb * d * static_cast<float>(distance);
        worst = std::max(worst, static_cast<double>(glm::length(fa - fb)));
      }
    }
  }
  return worst;
}

std::size_t keys_of(const Document& doc, int index) {
  auto clip = read_clip(doc, index);
  std::size_t keys = 0;
  for (const Track& t : clip->tracks) keys += t.key_count();
  return keys;
}

TEST(Compress, GeneratedRigsStayWithinTheToleranceAtEveryInstant) {
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    for (const bool quantize : {false, true}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + (quantize ? " quantised" : ""));
      const Document original = document_of(generated_rig(seed, 3 + static_cast<int>(seed)));
      Document doc = document_of(generated_rig(seed, 3 + static_cast<int>(seed)));
      CompressOptions o;
      o.tolerance = 2e-3 * (1 + 4 * (seed % 3));
      o.distance = 0.25;
      o.quantize = quantize;
      auto report = compress(doc, o);
      ASSERT_TRUE(report.has_value()) << report.error().message;
      ASSERT_EQ(report->animations.size(), 1u);
      const CompressedAnimation& a = report->animations[0];
      EXPECT_LT(a.keys_after, a.keys_before);
      EXPECT_LT(a.bytes_after, a.bytes_before);
      EXPECT_EQ(a.bytes_before, animation_data_bytes(original, 0));
      EXPECT_EQ(a.keys_after, keys_of(doc, 0));
      EXPECT_LE(a.max_error, *o.tolerance);
      // Measured here: a float's rounding of the positions above the bound at most.
      EXPECT_LE(measured_error(original, doc, 0, *o.distance), *o.tolerance * (1 + 1e-3) + 1e-6);
      auto clip = read_clip(doc, 0);
      EXPECT_EQ(clip->start_s(), 0.0f);
      EXPECT_EQ(clip->end_s(), 2.0f);
    }
  }
}

// The check's original side cached in full, in part (a few instants, the others recomputed on every
// attempt) or not at all: the same candidates pass, so the same output and the same measured errors.
TEST(Compress, TheCheckCachedInFullInPartOrNotAtAllGivesTheSameResult) {
  const Json rig = generated_rig(4, 6, 2);
  for (const bool angle : {false, true}) {
    SCOPED_TRACE(angle ? "with an angle tolerance" : "positions only");
    CompressOptions o;
    o.tolerance = 4e-3;
    o.distance = 0.25;
    if (angle) o.angle_tolerance_deg = 0.5;
    Document cached = document_of(rig);
    auto expected = compress(cached, o);
    ASSERT_TRUE(expected.has_value()) << expected.error().message;
    const CompressedAnimation& e = expected->animations[0];
    EXPECT_LT(e.keys_after, e.keys_before);
    // 520-630 bytes an instant (7 moving nodes, 2 weights) of about 1000: none, 3, or 31-38 cached.
    for (const std::size_t bytes : {std::size_t{0}, std::size_t{2000}, std::size_t{20000}}) {
      SCOPED_TRACE("cache of " + std::to_string(bytes) + " bytes");
      Document doc = document_of(rig);
      o.cache_bytes = bytes;
      auto report = compress(doc, o);
      ASSERT_TRUE(report.has_value()) << report.error().message;
      const CompressedAnimation& a = report->animations[0];
      EXPECT_EQ(a.keys_after, e.keys_after);
      EXPECT_EQ(a.bytes_after, e.bytes_after);
      EXPECT_EQ(a.max_error, e.max_error);
      EXPECT_EQ(a.max_error_node, e.max_error_node);
      EXPECT_EQ(a.max_error_time_s, e.max_error_time_s);
      EXPECT_EQ(a.max_angle_error_deg, e.max_angle_error_deg);
      EXPECT_EQ(a.max_morph_error, e.max_morph_error);
      EXPECT_EQ(doc.json.dump(), cached.json.dump());
      EXPECT_EQ(doc.buffers, cached.buffers);
    }
  }
}

TEST(Compress, QuantisedOutputsAreNormalisedShorts) {
  Document doc = document_of(generated_rig(11, 4));
  CompressOptions o;
  o.tolerance = 1e-2;
  o.quantize = true;
  ASSERT_TRUE(compress(doc, o).has_value());
  int shorts = 0;
  for (const Json& sampler : doc.json["animations"][0]["samplers"]) {
    const Json& output = doc.json["accessors"][sampler["output"].get<int>()];
    if (output["componentType"] == 5122) {
      EXPECT_TRUE(output["normalized"].get<bool>());
      ++shorts;
    }
    EXPECT_EQ(doc.json["accessors"][sampler["input"].get<int>()]["componentType"], 5126);
  }
  EXPECT_GT(shorts, 0);
}

// A vertex-animation bake as bake-skin --frames writes it: a triangle with `frames` - 1 morph
// targets and a LINEAR weights track whose frame k shows target k alone (frame 0: none), so every
// weight is exactly 0 or 1.
Json frame_bake(int frames) {
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0}}}});
  b.json["nodes"] = Json::array({Json{{"name", "baked"}, {"mesh", 0}}});
  Json targets = Json::array();
  for (int k = 1; k < frames; ++k)
    targets.push_back({{"POSITION", b.add_floats({0, 0, 0.01f * k, 0, 0, 0, 0.02f, 0, 0}, "VEC3", 3, true)}});
  b.json["meshes"] =
      Json::array({Json{{"primitives",
                         {{{"attributes", {{"POSITION", b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true)}}},
                           {"targets", targets}}}}}});
  std::vector<float> times, weights;
  for (int k = 0; k < frames; ++k) {
    times.push_back(k / 30.0f);
    for (int t = 1; t < frames; ++t) weights.push_back(t == k ? 1.0f : 0.0f);
  }
  const int input = b.add_floats(times, "SCALAR", 1, true);
  const int output = b.add_floats(weights, "SCALAR", 1);
  b.json["animations"] =
      Json::array({Json{{"name", "Walk"},
                        {"samplers", {{{"input", input}, {"output", output}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}});
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

TEST(Compress, MorphWeightsOfZeroAndOneBecomeNormalisedBytesExactly) {
  constexpr int kFrames = 9;
  const Document original = document_of(frame_bake(kFrames));
  Document doc = document_of(frame_bake(kFrames));
  CompressOptions o;
  o.quantize = true;
  auto report = compress(doc, o);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  const Json& sampler = doc.json["animations"][0]["samplers"][0];
  const Json& output = doc.json["accessors"][sampler["output"].get<int>()];
  EXPECT_EQ(output["componentType"], 5121) << output.dump();
  EXPECT_TRUE(output.value("normalized", false));
  // Every frame differs from its neighbours: all keys stay, their values exact.
  EXPECT_EQ(read_clip(doc, 0)->tracks[0].values, read_clip(original, 0)->tracks[0].values);
  EXPECT_EQ(report->animations[0].max_morph_error, 0.0);
  const std::size_t values = kFrames * (kFrames - 1);
  EXPECT_EQ(report->animations[0].bytes_before, kFrames * 4 + values * 4);
  EXPECT_EQ(report->animations[0].bytes_after, kFrames * 4 + values * 1);
  // Without --quantize the floats stay (and so does their accessor).
  Document floats = document_of(frame_bake(kFrames));
  ASSERT_TRUE(compress(floats, {}).has_value());
  EXPECT_EQ(floats.json["accessors"][floats.json["animations"][0]["samplers"][0]["output"].get<int>()]["componentType"],
            5126);
}

TEST(Compress, ATolerancePastTheModelsSizeWarnsAndTheMorphErrorSaysWhereItIs) {
  // The rig is about 2-3 units across: 0.5 is within it, 50 past it. At both the weights channel
  // goes back to the mesh's rest weights (once the check read weights no channel set any more).
  Document doc = document_of(generated_rig(7, 3, 2));
  CompressOptions o;
  o.tolerance = 0.5;
  auto report = compress(doc, o);
  ASSERT_TRUE(report.has_value());
  ASSERT_LT(*o.tolerance, report->model_size);
  EXPECT_TRUE(report->warnings.empty());
  const CompressedAnimation& a = report->animations[0];
  EXPECT_TRUE(a.morph_weights);
  EXPECT_GT(a.max_morph_error, 0.0);
  EXPECT_EQ(a.max_morph_error_node, 3) << "the branch holds the mesh";
  EXPECT_GE(a.max_morph_error_time_s, 0.0);
  EXPECT_LE(a.max_morph_error_time_s, 2.0);
  Document huge = document_of(generated_rig(7, 3, 2));
  o.tolerance = 50;
  report = compress(huge, o);
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->warnings.size(), 1u);
  EXPECT_EQ(report->warnings[0].message.rfind("`tolerance` 50 is larger than the whole model (", 0), 0u)
      << report->warnings[0].message;
  // Without weights: none reported.
  Document plain = document_of(generated_rig(7, 3));
  report = compress(plain, {});
  ASSERT_TRUE(report.has_value());
  EXPECT_FALSE(report->animations[0].morph_weights);
  EXPECT_EQ(report->animations[0].max_morph_error_node, -1);
}

TEST(Compress, MovingMorphWeightsTakeShortsAtATightBoundAndBytesAtALooseOne) {
  const auto weights_type = [](double tolerance) {
    Document doc = document_of(generated_rig(7, 3, 2));
    CompressOptions o;
    o.tolerance = tolerance;
    o.quantize = true;
    auto report = compress(doc, o);
    EXPECT_TRUE(report.has_value());
    EXPECT_LE(report->animations[0].max_morph_error, tolerance);
    for (const Json& channel : doc.json["animations"][0]["channels"])
      if (channel["target"]["path"] == "weights") {
        const Json& sampler = doc.json["animations"][0]["samplers"][channel["sampler"].get<int>()];
        return doc.json["accessors"][sampler["output"].get<int>()]["componentType"].get<int>();
      }
    return 0;
  };
  // The targets move vertices up to 0.2 (and 0.1 k): a byte's rounding moves them up to 0.2 / 510 per
  // weight, too much for 1e-4, well within 0.05.
  EXPECT_EQ(weights_type(1e-4), 5123);
  EXPECT_EQ(weights_type(0.05), 5121);
}

TEST(Compress, SameInputGivesTheSameResult) {
  Document a = document_of(generated_rig(3, 5)), b = document_of(generated_rig(3, 5));
  CompressOptions o;
  o.quantize = true;
  ASSERT_TRUE(compress(a, o).has_value());
  ASSERT_TRUE(compress(b, o).has_value());
  EXPECT_EQ(a.json.dump(), b.json.dump());
  EXPECT_EQ(a.buffers, b.buffers);
}

// Two nodes: "Still" with a rotation track that never leaves its rest value, "Held" with a
// translation that never changes but is not its rest value, "Moving" with a real move, and a
// pointer channel that must pass through.
Json constant_tracks() {
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0, 1, 2}}}});
  b.json["nodes"] = Json::array({Json{{"name", "Still"}, {"rotation", {0, 0, 0, 1}}},
                                 Json{{"name", "Held"}, {"translation", {1, 0, 0}}}, Json{{"name", "Moving"}}});
  const int input = b.add_floats({0, 1, 2, 3}, "SCALAR", 1, true);
  const int still = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC4", 4);
  const int held = b.add_floats({2, 0, 0, 2, 0, 0, 2, 0, 0, 2, 0, 0}, "VEC3", 3);
  const int short_input = b.add_floats({0, 1}, "SCALAR", 1, true);
  const int moving = b.add_floats({0, 0, 0, 0, 1, 0}, "VEC3", 3);
  b.json["animations"] = Json::array({Json{{"name", "Mixed"},
                                           {"samplers",
                                            {{{"input", input}, {"output", still}},
                                             {{"input", input}, {"output", held}},
                                             {{"input", short_input}, {"output", moving}}}},
                                           {"channels",
                                            {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                             {{"sampler", 1}, {"target", {{"node", 1}, {"path", "translation"}}}},
                                             {{"sampler", 2}, {"target", {{"node", 2}, {"path", "translation"}}}}}}}});
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

TEST(Compress, ConstantTracksAtRestGoOthersKeepOneKeyAndTheSpanStays) {
  Document doc = document_of(constant_tracks());
  auto report = compress(doc, {});
  ASSERT_TRUE(report.has_value()) << report.error().message;
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  bool still = false;
  for (const Channel& c : clip->channels) {
    const Track& t = clip->tracks[c.track];
    if (c.node == 0) still = true;
    // "Held" spans the animation (0-3 s): its constant value stays at both ends.
    if (c.node == 1) {
      EXPECT_EQ(t.times, (std::vector<float>{0, 3}));
      EXPECT_EQ(t.values, (std::vector<float>{2, 0, 0, 2, 0, 0}));
    }
    if (c.node == 2) {
      EXPECT_EQ(t.key_count(), 2u);
    }
  }
  EXPECT_FALSE(still) << "a rotation track equal to the rest pose stays";
  EXPECT_EQ(clip->start_s(), 0.0f);
  EXPECT_EQ(clip->end_s(), 3.0f);
  EXPECT_EQ(report->animations[0].tracks_before, 3u);
  EXPECT_EQ(report->animations[0].tracks_after, 2u);
}

TEST(Compress, SharedAssetsStayWithinTheirDefaultBound) {
  for (const char* name : {"CesiumMan/glTF-Binary/CesiumMan.glb", "RiggedFigure/glTF-Binary/RiggedFigure.glb",
                           "InterpolationTest/glTF-Binary/InterpolationTest.glb"}) {
    SCOPED_TRACE(name);
    const Document original = load_asset(asset(name));
    Document doc = load_asset(asset(name));
    CompressOptions o;
    o.quantize = true;
    auto report = compress(doc, o);
    ASSERT_TRUE(report.has_value()) << report.error().message;
    std::size_t before = 0, after = 0;
    for (const CompressedAnimation& a : report->animations) {
      before += a.bytes_before;
      after += a.bytes_after;
      EXPECT_LE(measured_error(original, doc, a.index, report->distance), report->tolerance * (1 + 1e-3) + 1e-7)
          << a.name;
    }
    EXPECT_LT(after, before);
    EXPECT_NEAR(report->tolerance, kDefaultCompressToleranceFraction * report->model_size, 1e-12);
    EXPECT_NEAR(report->distance, kDefaultCompressDistanceFraction * report->model_size, 1e-12);
  }
}

TEST(Compress, RejectsOptionsOutOfRangeAndUnknownAnimations) {
  Document doc = document_of(generated_rig(1, 3));
  const auto message = [&](CompressOptions o) {
    auto r = compress(doc, o);
    EXPECT_FALSE(r.has_value());
    return r ? std::string() : r.error().message;
  };
  CompressOptions o;
  o.tolerance = 0;
  EXPECT_NE(message(o).find("`tolerance` must be a positive distance"), std::string::npos);
  o.tolerance = std::nan("");
  EXPECT_NE(message(o).find("`tolerance`"), std::string::npos);
  o = {};
  o.distance = -1;
  EXPECT_NE(message(o).find("`distance` must be a distance >= 0"), std::string::npos);
  o = {};
  o.angle_tolerance_deg = 200;
  EXPECT_NE(message(o).find("`angle_tolerance_deg` must be an angle in (0, 180]"), std::string::npos);
  o = {};
  o.animation = "Nope";
  EXPECT_NE(message(o).find("no animation 'Nope'"), std::string::npos);
  // The baseline of each: the same document compresses with valid options.
  EXPECT_TRUE(compress(doc, {}).has_value());
}

// One node turning 170 degrees about z at an even speed, a key every 1/60 s.
Json even_turn() {
  GltfBuilder b;
  b.json["scene"] = 0;
  b.json["scenes"] = Json::array({Json{{"nodes", {0}}}});
  b.json["nodes"] =
      Json::array({Json{{"name", "Turner"}, {"children", {1}}}, Json{{"name", "Tip"}, {"translation", {1, 0, 0}}}});
  std::vector<float> times, rotations;
  for (int k = 0; k <= 120; ++k) {
    times.push_back(k / 60.0f);
    const glm::quat q = glm::angleAxis(glm::radians(170.0f) * k / 120.0f, glm::vec3(0, 0, 1));
    rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
  }
  const int input = b.add_floats(times, "SCALAR", 1, true);
  const int output = b.add_floats(rotations, "VEC4", 4);
  b.json["animations"] =
      Json::array({Json{{"name", "Turn"},
                        {"samplers", {{{"input", input}, {"output", output}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}}}}});
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

TEST(Compress, RotationKeysStayCloseEnoughForLerpingPlayersUnlessAskedNotTo) {
  Document doc = document_of(even_turn());
  ASSERT_TRUE(compress(doc, {}).has_value());
  auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  const Track& spaced = clip->tracks[0];
  EXPECT_GE(spaced.key_count(), 6u);  // 170 degrees at most 34 apart
  EXPECT_LT(spaced.key_count(), 121u);
  for (std::size_t k = 0; k + 1 < spaced.key_count(); ++k) {
    const float* a = spaced.key_value(k);
    const float* b = spaced.key_value(k + 1);
    const double dot = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
    EXPECT_LE(2 * std::acos(std::min(1.0, dot)), glm::radians(34.0) + 1e-4) << k;  // float keys
  }
  Document slerp_only = document_of(even_turn());
  CompressOptions o;
  o.lerp_players = false;
  ASSERT_TRUE(compress(slerp_only, o).has_value());
  EXPECT_EQ(read_clip(slerp_only, 0)->tracks[0].key_count(), 2u);
}

TEST(Compress, AngleToleranceBoundsWorldRotations) {
  Document doc = document_of(generated_rig(5, 4));
  CompressOptions o;
  o.tolerance = 0.05;
  o.angle_tolerance_deg = 0.2;
  auto report = compress(doc, o);
  ASSERT_TRUE(report.has_value());
  EXPECT_LE(report->animations[0].max_angle_error_deg, 0.2);
  EXPECT_GT(report->animations[0].max_angle_error_deg, 0.0);
}

}  // namespace
}  // namespace anim::test
