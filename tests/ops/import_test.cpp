// anim-import's operation: the round trip (a generated BVH with every channel order and inner
// position channels, imported, written and read back, gives the world joint positions computed
// independently from the file's values), the units rule, --fps, the name, and the refusals.
#include "libanim/ops/import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/scene_pose.h"
#include "samples/bvh_sample.h"
#include "support/assets.h"

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>

namespace anim::test {
namespace {

std::span<const std::uint8_t> bytes_of(const std::string& text) {
  return std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// The document as a reader sees it: written as GLB and parsed again.
Document written_and_read(Document&& doc) {
  auto files = write_document(std::move(doc), WriteOptions{});
  EXPECT_TRUE(files.has_value());
  auto back =
      parse_document((*files)[0].bytes, [](const std::string&) -> Result<Bytes> { return io_error("no side files"); });
  EXPECT_TRUE(back.has_value()) << back.error().message;
  return std::move(*back);
}

// Every channel order over the joints, position channels on some inner joints (alone, mixed in
// among the rotations, partial), several roots.
samples::BvhSpec every_order_spec(std::size_t frames) {
  samples::BvhSpec spec = samples::chain_take(17, frames, 30, 1);
  const char* orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  for (std::size_t j = 1; j < spec.joints.size(); ++j) {
    auto& channels = spec.joints[j].channels;
    channels.clear();
    for (int i = 0; i < 3; ++i) channels.push_back(std::string(1, orders[j % 6][i]) + "rotation");
    if (j % 3 == 0) channels.insert(channels.begin() + 1, "Xposition");
    if (j % 5 == 0) channels.insert(channels.end(), {"Zposition", "Yposition"});
    spec.joints[j].sway = glm::dvec3(0.05, 0.04, 0.03);
  }
  samples::BvhJointSpec second{"Prop", -1, glm::dvec3(0.5, 0.2, 0), {"Yrotation", "Xposition"}, {0, 90, 0}};
  second.sway = glm::dvec3(0.3, 0, 0);
  second.end_site = true;
  second.end_offset = glm::dvec3(0, 0, 0.25);
  spec.joints.push_back(second);
  return spec;
}

double largest_distance(const Document& doc, const samples::BvhSpec& spec, double scale, double fps = 0) {
  const auto tree = read_node_tree(doc);
  EXPECT_TRUE(tree.has_value());
  const auto clip = read_clip(doc, 0);
  EXPECT_TRUE(clip.has_value());
  double worst = 0;
  for (std::size_t f = 0; f < spec.frames; ++f) {
    const double t = static_cast<double>(f) * spec.frame_time_s;
    if (fps > 0 && std::fabs(t * fps - std::round(t * fps)) > 1e-9) continue;  // between grid keys
    const ScenePose pose = pose_scene(*tree, &*clip, static_cast<float>(t));
    const auto expected = samples::bvh_world_positions(spec, f, scale);
    EXPECT_EQ(expected.size(), tree->parents.size());
    for (std::size_t n = 0; n < tree->parents.size(); ++n) {
      const auto it = expected.find(node_name(doc, static_cast<int>(n)));
      if (it == expected.end()) {
        ADD_FAILURE() << "node " << node_name(doc, static_cast<int>(n)) << " is not a joint of the file";
        continue;
      }
      worst = std::max(worst, glm::length(glm::dvec3(pose.world[n][3]) - it->second));
    }
  }
  return worst;
}

TEST(Import, WorldPositionsAtEveryFrameEqualTheFilesOwnForwardKinematics) {
  const samples::BvhSpec spec = every_order_spec(40);
  const std::string text = samples::write_bvh(spec);
  Document doc;
  ImportOptions options;
  options.source_name = "orders";
  const auto report = import_motion(doc, bytes_of(text), options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  EXPECT_TRUE(report->warnings.empty());
  EXPECT_EQ(report->format, "BVH");
  EXPECT_EQ(report->frames, 40u);
  EXPECT_EQ(report->keys, 40u);
  EXPECT_EQ(report->joints, spec.joints.size() + 6);  // six End Sites
  const Document back = written_and_read(std::move(doc));
  EXPECT_EQ(back.json["animations"][0]["name"], "orders");
  EXPECT_EQ(back.json["scenes"][0]["nodes"].size(), 2u);  // two roots
  // The skeleton is about 1.5 units: float keys and FK keep well within 1e-5 of it.
  const double worst = largest_distance(back, spec, 1.0);
  EXPECT_LE(worst, 1e-5);
  std::printf("every order: %zu nodes x 40 frames, largest distance %.3g\n", report->joints, worst);
}

// A test helper that writes a glTF clip as BVH: node `root` and its descendants, each a joint with
// its rest translation as OFFSET and six channels per frame (position = local translation - OFFSET,
// rotation as ZXY angles), every leaf an End Site at its own origin.
std::string clip_as_bvh(const Document& doc, const NodeTree& tree, const Clip& clip, int root, double fps,
                        std::size_t frames) {
  std::string out = "HIERARCHY\n";
  std::vector<int> order;
  const auto number = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, " %.9g", v);
    return std::string(buf);
  };
  const std::function<void(int, bool)> joint = [&](int n, bool is_root) {
    order.push_back(n);
    const glm::vec3 t = tree.local[static_cast<std::size_t>(n)].translation;
    out += std::string(is_root ? "ROOT " : "JOINT ") + node_name(doc, n) + "\n{\nOFFSET" + number(t.x) + number(t.y) +
           number(t.z) + "\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    bool leaf = true;
    for (std::size_t c = 0; c < tree.parents.size(); ++c)
      if (tree.parents[c] == n) {
        joint(static_cast<int>(c), false);
        leaf = false;
      }
    if (leaf) out += "End Site\n{\nOFFSET 0 0 0\n}\n";
    out += "}\n";
  };
  joint(root, true);
  out += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time:" + number(1.0 / fps) + "\n";
  for (std::size_t f = 0; f < frames; ++f) {
    const ScenePose pose = pose_scene(tree, &clip, static_cast<float>(static_cast<double>(f) / fps));
    std::string line;
    for (const int n : order) {
      const Transform& local = pose.pose.local[static_cast<std::size_t>(n)];
      const glm::vec3 offset = tree.local[static_cast<std::size_t>(n)].translation;
      float z = 0, x = 0, y = 0;
      glm::extractEulerAngleZXY(glm::mat4_cast(local.rotation), z, x, y);
      for (const float v : {local.translation.x - offset.x, local.translation.y - offset.y,
                            local.translation.z - offset.z, glm::degrees(z), glm::degrees(x), glm::degrees(y)})
        line += number(v);
    }
    out += line.substr(1) + "\n";
  }
  return out;
}

// The round trip: the sample take written out as BVH and imported again gives the same world
// pose at every frame.
TEST(Import, TheSampleTakeWrittenAsBvhAndImportedAgainKeepsItsWorldPose) {
  const Document take = load_asset(ANIM_SOURCE_DIR "/samples/walker_take.gltf");
  const auto tree = read_node_tree(take);
  ASSERT_TRUE(tree.has_value());
  const auto clip = read_clip(take, 0);
  ASSERT_TRUE(clip.has_value());
  const int hips = 0;
  ASSERT_EQ(node_name(take, hips), "Hips");
  const std::size_t frames = 133;  // 5.5 s at 24 fps
  const std::string text = clip_as_bvh(take, *tree, *clip, hips, 24.0, frames);
  Document doc;
  ImportOptions options;
  options.scale = 1;
  ASSERT_TRUE(import_motion(doc, bytes_of(text), options).has_value());
  const Document back = written_and_read(std::move(doc));
  const auto tree2 = read_node_tree(back);
  const auto clip2 = read_clip(back, 0);
  ASSERT_TRUE(tree2.has_value() && clip2.has_value());
  double worst = 0;
  std::size_t compared = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    const float t = static_cast<float>(static_cast<double>(f) / 24.0);
    const ScenePose a = pose_scene(*tree, &*clip, t), b = pose_scene(*tree2, &*clip2, t);
    for (std::size_t n = 0; n < tree2->parents.size(); ++n) {
      const std::string name = node_name(back, static_cast<int>(n));
      if (name.size() > 4 && name.compare(name.size() - 4, 4, "_end") == 0) continue;
      int original = -1;
      for (std::size_t m = 0; m < tree->parents.size(); ++m)
        if (node_name(take, static_cast<int>(m)) == name) original = static_cast<int>(m);
      ASSERT_GE(original, 0) << name;
      worst =
          std::max(worst, static_cast<double>(glm::length(glm::vec3(a.world[static_cast<std::size_t>(original)][3]) -
                                                          glm::vec3(b.world[n][3]))));
      ++compared;
    }
  }
  EXPECT_EQ(compared, frames * 19);
  // Positions printed with 9 digits, angles through float Euler extraction: well within 1e-5 of 1.8 m.
  EXPECT_LE(worst, 1e-5);
  std::printf("walker_take as BVH and back: 19 joints x %zu frames, largest distance %.3g m\n", frames, worst);
}

TEST(Import, TranslationTracksOnlyWhereTheFileHasPositionChannels) {
  const samples::BvhSpec spec = every_order_spec(3);
  Document doc;
  ASSERT_TRUE(import_motion(doc, bytes_of(samples::write_bvh(spec)), {}).has_value());
  const auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  std::size_t translations = 0, rotations = 0;
  for (const Channel& c : clip->channels) (c.path == TrackPath::kTranslation ? translations : rotations)++;
  std::size_t moving = 0;
  for (const auto& joint : spec.joints)
    moving += std::any_of(joint.channels.begin(), joint.channels.end(),
                          [](const std::string& c) { return c.find("position") != std::string::npos; });
  EXPECT_EQ(translations, moving);
  EXPECT_EQ(rotations, spec.joints.size());
  EXPECT_EQ(clip->name, "motion");  // no name and no source name
}

// The unit that makes a person of the height: 1.7 m in each unit, and the boundaries between them
// (geometric means of the neighbouring units' heights).
TEST(Import, TheUnitGuessIsTheOneThatMakesAPersonOfTheSkeleton) {
  EXPECT_STREQ(guess_length_unit(170).name, "centimetres");
  EXPECT_STREQ(guess_length_unit(67).name, "inches");
  EXPECT_STREQ(guess_length_unit(30).name, "the CMU database's units");
  EXPECT_DOUBLE_EQ(guess_length_unit(30).metres, 0.0254 / 0.45);
  EXPECT_STREQ(guess_length_unit(1700).name, "millimetres");
  EXPECT_STREQ(guess_length_unit(44).name, "the CMU database's units");
  EXPECT_STREQ(guess_length_unit(46).name, "inches");
  EXPECT_STREQ(guess_length_unit(106).name, "inches");
  EXPECT_STREQ(guess_length_unit(108).name, "centimetres");
  EXPECT_STREQ(guess_length_unit(537).name, "centimetres");
  EXPECT_STREQ(guess_length_unit(539).name, "millimetres");
}

TEST(Import, ATallSkeletonIsTakenAsCentimetresUnlessScaleIsGiven) {
  const samples::BvhSpec spec = samples::chain_take(30, 4, 30, 100);
  const std::string text = samples::write_bvh(spec);
  Document doc;
  const auto report = import_motion(doc, bytes_of(text), {});
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->warnings.size(), 1u);
  EXPECT_NE(report->warnings[0].message.find("taken as centimetres (`scale` 0.01); give `scale` 1"), std::string::npos)
      << report->warnings[0].message;
  EXPECT_DOUBLE_EQ(report->scale, 0.01);
  EXPECT_GT(report->height, 10.0);
  EXPECT_LE(largest_distance(doc, spec, 0.01), 1e-5);

  ImportOptions one;
  one.scale = 1;
  Document kept;
  const auto as_is = import_motion(kept, bytes_of(text), one);
  ASSERT_TRUE(as_is.has_value());
  EXPECT_TRUE(as_is->warnings.empty());
  EXPECT_LE(largest_distance(kept, spec, 1.0), 1e-5 * 100);

  ImportOptions half;
  half.scale = 0.5;
  Document halved;
  ASSERT_TRUE(import_motion(halved, bytes_of(text), half).has_value());
  EXPECT_LE(largest_distance(halved, spec, 0.5), 1e-5 * 50);
}

TEST(Import, AScaleThatTakesALengthOutOfFloatRangeIsRefused) {
  // fuzz-op-import's finding: OFFSET 1e1 under a huge `scale` wrote a node translation of 3e39.
  const std::string text = samples::write_bvh(samples::chain_take(3, 2, 30, 10));
  ImportOptions huge;
  huge.scale = 1e38;
  Document doc;
  const auto report = import_motion(doc, bytes_of(text), huge);
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kBadInput);
  EXPECT_NE(report.error().message.find("times `scale` 1e38 leaves float range"), std::string::npos)
      << report.error().message;
}

TEST(Import, FpsResamplesOntoTheFrameGrid) {
  samples::BvhSpec spec = every_order_spec(61);
  spec.frame_time_s = 1.0 / 120.0;
  ImportOptions options;
  options.fps = 30;
  options.name = "Take";
  Document doc;
  const auto report = import_motion(doc, bytes_of(samples::write_bvh(spec)), options);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  EXPECT_EQ(report->keys, 16u);  // 0.5 s at 30 fps
  const auto clip = read_clip(doc, 0);
  ASSERT_TRUE(clip.has_value());
  EXPECT_EQ(clip->name, "Take");
  for (const Track& t : clip->tracks) {
    ASSERT_EQ(t.key_count(), 16u);
    EXPECT_FLOAT_EQ(t.times[1], 1.0f / 30.0f);
  }
  // The kept frames are the file's own.
  EXPECT_LE(largest_distance(doc, spec, 1.0, 30), 1e-5);
}

TEST(Import, RefusesBadOptionsAndOtherFormats) {
  const std::string text = samples::write_bvh(samples::chain_take(6, 2, 30, 1));
  for (const double bad : {0.0, -1.0, std::nan(""), double(INFINITY)}) {
    ImportOptions o;
    o.fps = bad;
    Document doc;
    const auto r = import_motion(doc, bytes_of(text), o);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find("`fps`"), std::string::npos);
    o.fps.reset();
    o.scale = bad;
    const auto s = import_motion(doc, bytes_of(text), o);
    ASSERT_FALSE(s.has_value());
    EXPECT_NE(s.error().message.find("`scale`"), std::string::npos);
  }
  ImportOptions absurd;
  absurd.fps = 1e9;
  Document doc;
  const auto r = import_motion(doc, bytes_of(text), absurd);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("kMaxKeysPerTrack"), std::string::npos) << r.error().message;
  const auto fbx = import_motion(doc, bytes_of(std::string("Kaydara FBX Binary  \0", 21)), {});
  ASSERT_FALSE(fbx.has_value());
  EXPECT_EQ(fbx.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(fbx.error().message.find("FBX"), std::string::npos);
  const auto gltf = import_motion(doc, bytes_of("{\"asset\":{}}"), {});
  ASSERT_FALSE(gltf.has_value());
  EXPECT_EQ(gltf.error().code, ErrorCode::kUnsupported);
  const auto empty = import_motion(doc, bytes_of(""), {});
  ASSERT_FALSE(empty.has_value());
  EXPECT_EQ(empty.error().code, ErrorCode::kBadInput);
}

TEST(Import, AFrameTimeTooShortForFloatKeyTimesIsRefused) {
  samples::BvhSpec spec = samples::chain_take(6, 3, 30, 1);
  spec.frame_time_s = 1e-50;
  Document doc;
  const auto r = import_motion(doc, bytes_of(samples::write_bvh(spec)), {});
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_NE(r.error().message.find("too short for float key times"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace anim::test
