// anim-retarget against a reference: with --align-rest none, the keys equal three.js's own
// SkeletonUtils.retargetClip (tests/reference/threejs_retarget.mjs, three pinned in its lockfile) given
// the same bone map, per-bone offsets G_source,rest^-1 * G_target,rest and hips scale: rotations within
// 1e-4 rad, the hips' position within 1e-5 of the model's size. The walker (arms down, identity bone
// axes, metres) onto the mannequin (T-pose, bones along +Y, centimetres under a 0.01 Armature).
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

int node_named(const Document& doc, const std::string& name) {
  for (std::size_t n = 0; n < count_of(doc.json, "nodes"); ++n)
    if (doc.json["nodes"][n].value("name", std::string()) == name) return static_cast<int>(n);
  return -1;
}

// The clip's value of (node, path) at t, or `rest` where no channel animates it.
std::vector<float> value_at(const Clip& clip, int node, TrackPath path, float t, std::vector<float> rest) {
  for (const Channel& c : clip.channels)
    if (c.node == node && c.path == path) {
      const Track& track = clip.tracks[static_cast<std::size_t>(c.track)];
      std::vector<float> out(static_cast<std::size_t>(track.width));
      sample_track(track, t, out);
      return out;
    }
  return rest;
}

// The angle between two unit quaternions (ours, three's [x, y, z, w]), up to sign: 4 asin(|a - b| / 2)
// on the nearer sign, which stays exact for float32 values where 2 acos(|a . b|) loses 1e-4 rad.
double rotation_angle(const std::vector<float>& a, const nlohmann::json& b) {
  double minus = 0, plus = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    const double x = a[c], y = b[c].get<double>();
    minus += (x - y) * (x - y);
    plus += (x + y) * (x + y);
  }
  return 4.0 * std::asin(std::min(1.0, std::sqrt(std::min(minus, plus)) / 2.0));
}

TEST(RetargetReference, AlignRestNoneEqualsThreeJsRetargetClip) {
  TempDir dir;
  const std::string walker = ANIM_SOURCE_DIR "/samples/walker.gltf",
                    mannequin = ANIM_SOURCE_DIR "/samples/mannequin.gltf";
  for (const std::string clip_name : {"Walk", "Wave"}) {
    const RunResult ours = run("anim-retarget --from \"" + walker + ":" + clip_name +
                                   "\" --align-rest none --report r.json \"" + mannequin + "\" -o out.glb",
                               dir.path());
    ASSERT_EQ(ours.exit_code, 0) << ours.err;
    const RunResult three = run("node " ANIM_SOURCE_DIR "/tests/reference/threejs_retarget.mjs \"" + mannequin +
                                    "\" \"" + walker + "\" r.json " + clip_name,
                                dir.path());
    ASSERT_EQ(three.exit_code, 0) << three.err;
    const auto reference = nlohmann::json::parse(three.out);
    const Document doc = load_asset(dir / "out.glb");
    const NodeTree tree = *read_node_tree(doc);
    const Clip clip = *read_clip(doc, 0);
    const double size_cm = 100.0 * model_size(doc, tree);  // the Armature's children are in centimetres
    ASSERT_GE(reference["times"].size(), 10u);
    ASSERT_EQ(reference["rotations"].size(), 19u);  // every mapped joint
    double worst_rad = 0, worst_position = 0;
    for (const auto& [name, rows] : reference["rotations"].items()) {
      const int node = node_named(doc, name);
      ASSERT_GE(node, 0) << name;
      const glm::quat rest = tree.local[static_cast<std::size_t>(node)].rotation;
      for (std::size_t k = 0; k < reference["times"].size(); ++k) {
        const float t = reference["times"][k].get<float>();
        const std::vector<float> q = value_at(clip, node, TrackPath::kRotation, t, {rest.x, rest.y, rest.z, rest.w});
        worst_rad = std::max(worst_rad, rotation_angle(q, rows[k]));
      }
    }
    const int hips = node_named(doc, reference["hips"].get<std::string>());
    const glm::vec3 rest_t = tree.local[static_cast<std::size_t>(hips)].translation;
    for (std::size_t k = 0; k < reference["times"].size(); ++k) {
      const std::vector<float> p = value_at(clip, hips, TrackPath::kTranslation, reference["times"][k].get<float>(),
                                            {rest_t.x, rest_t.y, rest_t.z});
      for (std::size_t c = 0; c < 3; ++c)
        worst_position = std::max(
            worst_position, std::fabs(static_cast<double>(p[c]) - reference["hips_positions"][k][c].get<double>()));
    }
    EXPECT_LE(worst_rad, 1e-4) << clip_name;
    EXPECT_LE(worst_position, 1e-5 * size_cm) << clip_name;
    // The test can fail: the default rest swing turns the arms far from three's plain transfer.
    const RunResult swung =
        run("anim-retarget --from \"" + walker + ":" + clip_name + "\" \"" + mannequin + "\" -o swung.glb", dir.path());
    ASSERT_EQ(swung.exit_code, 0) << swung.err;
    const Clip swing = *read_clip(load_asset(dir / "swung.glb"), 0);
    const int arm = node_named(doc, "mixamorig:LeftArm");
    const auto& row = reference["rotations"]["mixamorig:LeftArm"][0];
    const std::vector<float> q =
        value_at(swing, arm, TrackPath::kRotation, reference["times"][0].get<float>(), {0, 0, 0, 1});
    EXPECT_GT(rotation_angle(q, row), 0.5) << clip_name;
  }
}

}  // namespace
}  // namespace anim::test
