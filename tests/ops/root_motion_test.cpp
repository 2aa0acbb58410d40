// Document-level anim-root: --extract keeps every joint's world pose and --bake undoes it; --in-place
// holds the hips over one spot; a walk cycle's root moves steadily; the new root keeps the scene and
// skins right; every refusal.
#include <gtest/gtest.h>

#include <cmath>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_insert.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "libanim/ops/clip.h"
#include "libanim/ops/root_motion.h"
#include "support/assets.h"

namespace anim::test {
namespace {

const char* const kTake = ANIM_SOURCE_DIR "/samples/walker_take.gltf";
const char* const kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";
constexpr double kRelativeTolerance = 1e-6;  // of the model's size

// Instants to compare at: every key of the clip and the midpoints between them.
std::vector<float> instants(const Clip& clip) {
  std::vector<float> keys;
  for (const Track& t : clip.tracks) keys.insert(keys.end(), t.times.begin(), t.times.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<float> out;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    out.push_back(keys[k]);
    if (k + 1 < keys.size()) out.push_back(0.5f * (keys[k] + keys[k + 1]));
  }
  return out;
}

// The largest distance between the world matrices' columns of nodes [0, nodes) of two documents'
// animation `index` over `times` (positions and rotated axes, in model units).
double world_difference(const Document& a, const Document& b, int index, std::size_t nodes,
                        const std::vector<float>& times) {
  const NodeTree ta = *read_node_tree(a), tb = *read_node_tree(b);
  const Clip ca = *read_clip(a, index), cb = *read_clip(b, index);
  double worst = 0;
  for (const float t : times) {
    const ScenePose pa = pose_scene(ta, &ca, t), pb = pose_scene(tb, &cb, t);
    for (std::size_t n = 0; n < nodes; ++n)
      for (int c = 0; c < 4; ++c)
        worst =
            std::max(worst, static_cast<double>(glm::length(glm::vec3(pa.world[n][c]) - glm::vec3(pb.world[n][c]))));
  }
  return worst;
}

double size_of(const Document& doc) { return model_size(doc, *read_node_tree(doc)); }

TEST(RootMotion, ExtractKeepsEveryJointsWorldPoseAndMakesARoot) {
  for (const GroundYaw yaw : {GroundYaw::kNo, GroundYaw::kYes}) {
    for (const GroundAxes axes : {GroundAxes::kGround, GroundAxes::kAll}) {
      const Document original = load_asset(kTake);
      Document doc = load_asset(kTake);
      RootOptions options;
      options.yaw = yaw;
      options.axes = axes;
      const auto report = root_motion(doc, options);
      ASSERT_TRUE(report) << report.error().message;
      EXPECT_TRUE(report->created);
      EXPECT_EQ(report->root_name, "root");
      EXPECT_EQ(report->hips_name, "Hips");
      const std::size_t nodes = count_of(original.json, "nodes");
      ASSERT_EQ(count_of(doc.json, "nodes"), nodes + 1);
      // At every key and midway between keys (the sample's tracks are LINEAR on shared keys).
      const Clip clip = *read_clip(original, 0);
      const std::vector<float> times = instants(clip);
      const double worst = world_difference(original, doc, 0, nodes, times);
      EXPECT_LE(worst, kRelativeTolerance * size_of(original)) << "yaw " << (yaw == GroundYaw::kYes);
      // The hips now only bob (xz) or stand still (xyz) relative to the root.
      const Clip edited = *read_clip(doc, 0);
      for (const Channel& c : edited.channels) {
        if (c.node != report->hips || c.path != TrackPath::kTranslation) continue;
        const Track& track = edited.tracks[static_cast<std::size_t>(c.track)];
        for (std::size_t k = 0; k < track.key_count(); ++k) {
          EXPECT_NEAR(track.key_value(k)[0], 0.0f, 1e-6f);
          EXPECT_NEAR(track.key_value(k)[2], 0.0f, 1e-6f);
          if (axes == GroundAxes::kAll) {
            EXPECT_NEAR(track.key_value(k)[1], 0.0f, 1e-6f);
          }
        }
      }
    }
  }
}

TEST(RootMotion, TheNewRootTakesTheHipsPlaceInTheSceneAndTheSkin) {
  Document doc = load_asset(kWalker);
  const int hips = *find_node(doc, "Hips", "test");
  RootOptions options;
  options.root = "Armature";
  const auto report = root_motion(doc, options);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->root_name, "Armature");
  const Json& root = doc.json["nodes"][report->root];
  EXPECT_EQ(root["children"], Json::array({hips}));
  EXPECT_FALSE(root.contains("translation"));
  EXPECT_EQ(doc.json["scenes"][0]["nodes"][0], report->root);
  EXPECT_EQ(doc.json["skins"][0]["skeleton"], report->root);
  const NodeTree tree = *read_node_tree(doc);
  EXPECT_EQ(tree.parents[static_cast<std::size_t>(hips)], report->root);
  // Walk is in place: its root does not travel. Wave does not move the hips: not reported.
  ASSERT_EQ(report->animations.size(), 1u);
  EXPECT_NEAR(report->animations[0].displacement, 0.0, 1e-6);
}

TEST(RootMotion, ExtractThenBakeGivesTheOriginal) {
  for (const GroundYaw yaw : {GroundYaw::kNo, GroundYaw::kYes}) {
    const Document original = load_asset(kTake);
    Document doc = load_asset(kTake);
    RootOptions options;
    options.yaw = yaw;
    const auto extracted = root_motion(doc, options);
    ASSERT_TRUE(extracted) << extracted.error().message;
    options.mode = RootMode::kBake;
    const auto baked = root_motion(doc, options);
    ASSERT_TRUE(baked) << baked.error().message;
    EXPECT_FALSE(baked->created);
    EXPECT_EQ(baked->root, extracted->root);
    // The root has no channel left, and the hips' tracks are the original's at every key.
    const Clip before = *read_clip(original, 0), after = *read_clip(doc, 0);
    for (const Channel& c : after.channels) EXPECT_NE(c.node, baked->root);
    const double size = size_of(original);
    for (const Channel& c : before.channels) {
      const Track& a = before.tracks[static_cast<std::size_t>(c.track)];
      const Track* b = nullptr;
      for (const Channel& d : after.channels)
        if (d.node == c.node && d.path == c.path) b = &after.tracks[static_cast<std::size_t>(d.track)];
      ASSERT_NE(b, nullptr);
      std::vector<float> va(4), vb(4);
      for (const float t : a.times) {
        sample_track(a, t, std::span(va.data(), static_cast<std::size_t>(a.width)));
        sample_track(*b, t, std::span(vb.data(), static_cast<std::size_t>(a.width)));
        float sign = 1.0f;
        if (c.path == TrackPath::kRotation && va[0] * vb[0] + va[1] * vb[1] + va[2] * vb[2] + va[3] * vb[3] < 0)
          sign = -1.0f;
        const double tol = c.path == TrackPath::kTranslation ? kRelativeTolerance * size : kRelativeTolerance;
        for (int k = 0; k < a.width; ++k) ASSERT_NEAR(va[k], sign * vb[k], tol) << "t=" << t << " node " << c.node;
      }
    }
    EXPECT_LE(world_difference(original, doc, 0, count_of(original.json, "nodes"), instants(before)),
              kRelativeTolerance * size);
  }
}

TEST(RootMotion, InPlaceHoldsTheHipsOverOneSpotAndKeepsTheRest) {
  const Document original = load_asset(kTake);
  Document doc = load_asset(kTake);
  RootOptions options;
  options.mode = RootMode::kInPlace;
  const auto report = root_motion(doc, options);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->root, -1);
  EXPECT_EQ(count_of(doc.json, "nodes"), count_of(original.json, "nodes"));
  EXPECT_NEAR(report->animations[0].distance, 4.5, 1e-5);  // what was removed
  const NodeTree tree = *read_node_tree(doc);
  const Clip before = *read_clip(original, 0), after = *read_clip(doc, 0);
  const int hips = report->hips;
  const double size = size_of(original);
  const ScenePose first = pose_scene(tree, &after, 0.0f);
  for (const float t : instants(before)) {
    const ScenePose a = pose_scene(tree, &before, t), b = pose_scene(tree, &after, t);
    const glm::vec3 hb(b.world[hips][3]), ha(a.world[hips][3]), h0(first.world[hips][3]);
    EXPECT_NEAR(hb.x, h0.x, kRelativeTolerance * size) << t;
    EXPECT_NEAR(hb.z, h0.z, kRelativeTolerance * size) << t;
    EXPECT_NEAR(hb.y, ha.y, kRelativeTolerance * size) << t;  // the bobbing stays
    // Every joint below the hips, relative to the hips: unchanged.
    for (std::size_t n = 0; n < a.world.size(); ++n) {
      bool below = false;
      for (int p = tree.parents[n]; p >= 0 && !below; p = tree.parents[static_cast<std::size_t>(p)]) below = p == hips;
      if (!below) continue;
      const glm::mat4 ra = glm::inverse(a.world[hips]) * a.world[n], rb = glm::inverse(b.world[hips]) * b.world[n];
      for (int c = 0; c < 4; ++c)
        ASSERT_LE(glm::length(glm::vec3(ra[c]) - glm::vec3(rb[c])), kRelativeTolerance * size) << t << " " << n;
    }
  }
}

// The take's walk cut as a cycle, then extracted: the root moves forward at every key, and the
// reported speed is the travel over the duration (1.5 m/s in the sample).
TEST(RootMotion, AWalkCyclesRootMovesSteadilyAtTravelOverDuration) {
  Document doc = load_asset(kTake);
  ClipOptions cut;
  cut.clips = {{"Walk", 1.0, 3.0, PlayMode::kCycle}};
  ASSERT_TRUE(cut_clips(doc, cut));
  const auto report = root_motion(doc, RootOptions{});
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report->animations.size(), 1u);
  const RootReport::Entry& walk = report->animations[0];
  EXPECT_NEAR(walk.duration_s, 2.0, 1e-6);
  EXPECT_NEAR(walk.distance, 3.0, 1e-5);
  EXPECT_NEAR(walk.displacement, walk.distance, 1e-5);
  EXPECT_NEAR(walk.speed, walk.distance / walk.duration_s, 1e-12);
  EXPECT_NEAR(walk.speed, 1.5, 1e-5);
  EXPECT_NEAR(walk.turn_deg, 0.0, 1e-3);
  const Clip clip = *read_clip(doc, 0);
  const Track* root = nullptr;
  for (const Channel& c : clip.channels)
    if (c.node == report->root && c.path == TrackPath::kTranslation)
      root = &clip.tracks[static_cast<std::size_t>(c.track)];
  ASSERT_NE(root, nullptr);
  for (std::size_t k = 1; k < root->key_count(); ++k) {
    EXPECT_GT(root->key_value(k)[2], root->key_value(k - 1)[2]) << k;
    EXPECT_NEAR(root->key_value(k)[0], 0.0f, 1e-6f);
    EXPECT_NEAR(root->key_value(k)[1], 0.0f, 1e-6f);
  }
  EXPECT_NEAR(root->key_value(root->key_count() - 1)[2] - root->key_value(0)[2], 3.0f, 1e-5f);
}

TEST(RootMotion, AnExistingRootJointIsUsedAndAMovingRootIsFoldedIn) {
  const Document original = load_asset(kTake);
  // A root joint above the hips, as exporters that add one write it.
  Document doc = load_asset(kTake);
  const int hips = *find_node(doc, "Hips", "test");
  const int joint = insert_parent_node(doc, hips, "Root");
  doc.json["skins"][0]["joints"].push_back(joint);
  const auto report = root_motion(doc, RootOptions{});
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_FALSE(report->created);
  EXPECT_EQ(report->root, joint);
  const std::size_t nodes = count_of(original.json, "nodes");
  const std::vector<float> times = instants(*read_clip(original, 0));
  EXPECT_LE(world_difference(original, doc, 0, nodes, times), kRelativeTolerance * size_of(original));
  // Extracting again, with yaw, onto the root named: its motion so far is folded into the hips first.
  RootOptions again;
  again.root = "Root";
  again.yaw = GroundYaw::kYes;
  const auto second = root_motion(doc, again);
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_EQ(second->root, joint);
  EXPECT_LE(world_difference(original, doc, 0, nodes, times), kRelativeTolerance * size_of(original));
}

TEST(RootMotion, RefusalsNameTheProblem) {
  struct Case {
    std::string what;
    RootOptions options;
    std::string message;
  };
  RootOptions not_parent;
  not_parent.root = "Chest";
  not_parent.hips = "Hips";
  RootOptions no_hips;
  no_hips.hips = "Tail";
  RootOptions bake_top;
  bake_top.mode = RootMode::kBake;
  RootOptions unknown;
  unknown.animation = "Run";
  RootOptions bake_unknown_root;
  bake_unknown_root.mode = RootMode::kBake;
  bake_unknown_root.root = "Nowhere";
  RootOptions taken;
  taken.root = "Walker";  // the mesh node: exists, and is not the hips' parent
  RootOptions siblings;
  siblings.hips = "Spine";  // its parent, Hips, carries the legs too
  const std::vector<Case> cases = {
      {"root not parent", not_parent, "`root` 'Chest' is not the parent of the hips, 'Hips'"},
      {"unknown hips", no_hips, "`hips`: no node named 'Tail'"},
      {"bake without root", bake_top, "no animation translates a child of 'Hips'"},
      {"unknown animation", unknown, "Run"},
      {"bake unknown root", bake_unknown_root, "`root`: no node named 'Nowhere'"},
      {"root translates no child", taken, "no animation translates a child of 'Walker'"},
      {"root with other children", siblings, "the root, 'Hips', has children besides the hips ('UpperLeg_L')"},
  };
  for (const Case& c : cases) {
    Document doc = load_asset(kTake);
    const Json before = doc.json;
    const auto report = root_motion(doc, c.options);
    ASSERT_FALSE(report) << c.what;
    EXPECT_EQ(report.error().code, ErrorCode::kUsage) << c.what;
    EXPECT_NE(report.error().message.find(c.message), std::string::npos) << c.what << ": " << report.error().message;
    EXPECT_EQ(doc.json, before) << c.what;
  }
  // A node named like the default new root, elsewhere in the hierarchy.
  Document doc = load_asset(kTake);
  doc.json["nodes"][1]["name"] = "root";
  const auto clash = root_motion(doc, RootOptions{});
  ASSERT_FALSE(clash);
  EXPECT_NE(clash.error().message.find("a node named 'root' exists"), std::string::npos) << clash.error().message;
  // No translation channel anywhere: no hips.
  Document still = load_asset(kWalker);
  RootOptions wave;
  wave.animation = "Wave";
  const auto none = root_motion(still, wave);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("name the hips with `hips`"), std::string::npos) << none.error().message;
}

}  // namespace
}  // namespace anim::test
