// Generated rotation keys play alike in every player: each generating tool's output, sampled at many
// instants, stays within kPlayerAgreement_deg under component-wise lerp then normalise (Blender's
// importer) of glTF's slerp; and three.js (tests/reference/threejs_players.mjs) still plays what the
// unspaced keys gave, so the added keys are exact samples of the slerp.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "libanim/gltf/animation_io.h"
#include "libanim/math/quat.h"
#include "libanim/ops/common.h"
#include "libanim/track/rotation_spacing.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";
constexpr double kDeg = std::numbers::pi / 180.0;
// Float32 keys and three's float32 slerp: 1e-6-level differences, far below the agreement angle.
constexpr double kFloatSlack_rad = 2e-6;
constexpr int kInstants = 4000;

// What a player that lerps each component and normalises (Blender's importer) shows at t.
void nlerp(const Track& t, float time, float* q) {
  std::size_t k = 0;
  while (k + 2 < t.key_count() && t.times[k + 1] <= time) ++k;
  double u = 0;
  if (t.key_count() > 1) u = std::clamp((double{time} - t.times[k]) / (double{t.times[k + 1]} - t.times[k]), 0.0, 1.0);
  const float* a = t.key_value(k);
  const float* b = t.key_value(std::min(k + 1, t.key_count() - 1));
  double v[4], len = 0;
  for (int i = 0; i < 4; ++i) {
    v[i] = (1 - u) * a[i] + u * b[i];
    len += v[i] * v[i];
  }
  for (int i = 0; i < 4; ++i) q[i] = static_cast<float>(v[i] / std::sqrt(len));
}

// The largest angle between nlerp and slerp of the track over [0, end_s] at kInstants instants.
double worst_nlerp_rad(const Track& t, float end_s) {
  double worst = 0;
  float slerped[4], lerped[4];
  for (int i = 0; i <= kInstants; ++i) {
    const float time = end_s * static_cast<float>(i) / kInstants;
    sample_track(t, time, slerped);
    nlerp(t, time, lerped);
    worst = std::max(worst, quat_angle_rad(slerped, lerped));
  }
  return worst;
}

Clip clip_named(const fs::path& file, const std::string& animation) {
  const Document doc = load_asset(file);
  auto index = find_animation(doc, animation);
  EXPECT_TRUE(index) << file << " has no animation " << animation;
  if (!index) return {};
  auto clip = read_clip(doc, *index);
  EXPECT_TRUE(clip);
  return clip ? *clip : Clip{};
}

// Which keys of the spaced output the tool wrote before spacing (the other keys are the added ones).
// end_s: the end of the generated animation.
using KeptKey = std::function<bool(float time_s, float end_s)>;

struct Case {
  std::string label;
  std::string command;    // writes out.glb
  std::string animation;  // the generated one
  std::string unspaced;   // a command writing before.glb without spacing (--keys), or empty...
  KeptKey kept;           // ...and then the keys the unspaced output has
};

// The rotation tracks (LINEAR) of a clip by node.
std::map<int, const Track*> rotations_by_node(const Clip& clip) {
  std::map<int, const Track*> out;
  for (const Channel& c : clip.channels)
    if (c.path == TrackPath::kRotation && clip.tracks[c.track].interpolation == Interpolation::kLinear)
      out[c.node] = &clip.tracks[c.track];
  return out;
}

Track keep_only(const Track& t, const KeptKey& kept) {
  Track out = t;
  out.times.clear();
  out.values.clear();
  for (std::size_t k = 0; k < t.key_count(); ++k) {
    if (!kept(t.times[k], t.end_s())) continue;
    out.times.push_back(t.times[k]);
    out.values.insert(out.values.end(), t.key_value(k), t.key_value(k) + 4);
  }
  return out;
}

// Key times of a frame grid i / fps from 0 (below the end, not within 1/1000 frame of it) and the end.
KeptKey on_grid(double fps) {
  return [=](float time, float end_s) {
    if (time == end_s) return true;
    const double i = std::round(time * fps);
    return static_cast<float>(i / fps) == time && i / fps < end_s - 1e-3 / fps;
  };
}

KeptKey outside(double from_s, double to_s) {
  return [=](float time, float) { return !(time > static_cast<float>(from_s) && time < static_cast<float>(to_s)); };
}

std::vector<Case> cases() {
  // A 120-degree turn of the right arm over 0.8 s (spaced itself): the input of the cases that edit
  // an animation, whose own intervals then agree already, so every interval of their output counts.
  const std::string turn = "fk-rotate --joint UpperArm_R --axis 1,0,0 --angle 120 --duration 0.8 --name Turn \"" +
                           kWalker + "\" -o turn.glb && ";
  return {
      {"fk-rotate 200 deg", "fk-rotate --joint UpperArm_L --axis 1,1,0 --angle 200 \"" + kWalker + "\" -o out.glb",
       "FK UpperArm_L",
       "fk-rotate --joint UpperArm_L --axis 1,1,0 --angle 200 --keys 4 \"" + kWalker + "\" -o before.glb", nullptr},
      {"ik-solve fixed target",
       "ik-solve -q --effector Hand_R --target 0.3,1.5,0.4 --duration 0.8 \"" + kWalker + "\" -o out.glb", "IK Hand_R",
       "ik-solve -q --effector Hand_R --target 0.3,1.5,0.4 --duration 0.8 --keys 2 \"" + kWalker + "\" -o before.glb",
       nullptr},
      // Closing back from the turned arm over 0.3 s turns 120 degrees.
      {"track-mirror --close", turn + "track-mirror --anim Turn --close 0.3 turn.glb -o out.glb", "Turn", "",
       outside(0.8, 1.1)},
      // From the turned arm across a gap of 0.4 s to Walk's first pose.
      {"track-concat seam", turn + "track-concat --anim Turn --then Walk --gap 0.4 turn.glb -o out.glb", "Turn", "",
       outside(0.8, 1.2)},
      {"anim-mix at 2 fps",
       turn + "anim-mix --layer Turn:action --duration 0.8 --fps 2 --name mixed turn.glb -o out.glb", "mixed", "",
       on_grid(2)},
      {"anim-retime --fps 2", "anim-retime --anim Wave --fps 2 \"" + kWalker + "\" -o out.glb", "Wave", "", on_grid(2)},
  };
}

// A case's generated animation as written, and per node its LINEAR rotation track before spacing.
struct Played {
  Clip after;
  std::map<int, Track> before;
};

Played play_case(const Case& c, const TempDir& dir) {
  Played p;
  const RunResult r = run(c.command, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  p.after = clip_named(dir / "out.glb", c.animation);
  Clip unspaced;
  if (!c.unspaced.empty()) {
    const RunResult b = run(c.unspaced, dir.path());
    EXPECT_EQ(b.exit_code, 0) << b.err;
    unspaced = clip_named(dir / "before.glb", c.animation);
  }
  const auto unspaced_tracks = rotations_by_node(unspaced);
  for (const auto& [node, track] : rotations_by_node(p.after)) {
    if (c.kept)
      p.before[node] = keep_only(*track, c.kept);
    else if (unspaced_tracks.count(node))
      p.before[node] = *unspaced_tracks.at(node);
    else
      ADD_FAILURE() << "node " << node << " has no track in before.glb";
  }
  return p;
}

TEST(PlayerAgreement, GeneratedRotationsPlayAlikeUnderNlerpAndSlerp) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.label);
    TempDir dir;
    const Played p = play_case(c, dir);
    double worst_after = 0, worst_before = 0;
    std::size_t keys_after = 0, keys_before = 0;
    for (const auto& [node, track] : rotations_by_node(p.after)) {
      if (!p.before.count(node)) continue;
      const Track& before = p.before.at(node);
      worst_after = std::max(worst_after, worst_nlerp_rad(*track, p.after.end_s()));
      worst_before = std::max(worst_before, worst_nlerp_rad(before, p.after.end_s()));
      keys_after += track->key_count();
      keys_before += before.key_count();
      for (std::size_t k = 0; k + 1 < track->key_count(); ++k)
        EXPECT_LE(quat_angle_rad(track->key_value(k), track->key_value(k + 1)), kMaxKeyAngle_rad + 1e-4)
            << "node " << node << " key " << k;
    }
    EXPECT_LE(worst_after, kPlayerAgreement_deg * kDeg + kFloatSlack_rad) << worst_after / kDeg << " deg";
    // The case matters: without the added keys the players disagree by more than the stated angle.
    EXPECT_GT(worst_before, kPlayerAgreement_deg * kDeg) << worst_before / kDeg << " deg";
    EXPECT_GT(keys_after, keys_before);
  }
}

TEST(PlayerAgreement, ThreeJsPlaysTheSameMotionAsWithoutTheAddedKeys) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.label);
    TempDir dir;
    const Played p = play_case(c, dir);
    const RunResult three = run("node " ANIM_SOURCE_DIR "/tests/reference/threejs_players.mjs out.glb", dir.path());
    ASSERT_EQ(three.exit_code, 0) << three.err;
    const auto played = nlohmann::json::parse(three.out);
    const nlohmann::json* anim = nullptr;
    for (const auto& a : played["animations"])
      if (a["name"] == c.animation) anim = &a;
    ASSERT_NE(anim, nullptr);
    double worst = 0;
    int compared = 0;
    for (const auto& channel : (*anim)["channels"]) {
      const int node = channel["node"].get<int>();
      ASSERT_TRUE(p.before.count(node)) << node;
      for (std::size_t i = 0; i < (*anim)["times"].size(); ++i) {
        float q[4], three_q[4];
        sample_track(p.before.at(node), (*anim)["times"][i].get<float>(), q);
        for (int j = 0; j < 4; ++j) three_q[j] = channel["rotations"][i][j].get<float>();
        worst = std::max(worst, quat_angle_rad(q, three_q));
        ++compared;
      }
    }
    EXPECT_GT(compared, 997);
    // three.js's float32 slerp of the spaced keys against glTF's slerp of the unspaced ones.
    EXPECT_LT(worst, 1e-5) << "rad";
  }
}

// The user's own key count wins: fk-rotate --keys 2 over 80 degrees keeps its two keys.
TEST(PlayerAgreement, KeysAskedForAreKept) {
  TempDir dir;
  ASSERT_EQ(
      run("fk-rotate --joint UpperArm_L --axis 1,1,0 --angle 80 --keys 2 \"" + kWalker + "\" -o two.glb", dir.path())
          .exit_code,
      0);
  ASSERT_EQ(
      run("fk-rotate --joint UpperArm_L --axis 1,1,0 --angle 80 \"" + kWalker + "\" -o auto.glb", dir.path()).exit_code,
      0);
  EXPECT_EQ(clip_named(dir / "two.glb", "FK UpperArm_L").tracks[0].key_count(), 2u);
  EXPECT_EQ(clip_named(dir / "auto.glb", "FK UpperArm_L").tracks[0].key_count(), 4u);  // 80 / 34 -> 3 parts
  // A turn narrower than the limit keeps two keys without asking.
  ASSERT_EQ(run("fk-rotate --joint UpperArm_L --axis 1,1,0 --angle 30 \"" + kWalker + "\" -o short.glb", dir.path())
                .exit_code,
            0);
  EXPECT_EQ(clip_named(dir / "short.glb", "FK UpperArm_L").tracks[0].key_count(), 2u);
}

TEST(PlayerAgreement, SpacedOutputsValidate) {
  if (!fs::exists(ANIM_SOURCE_DIR "/tests/validator/node_modules/gltf-validator"))
    GTEST_FAIL() << "the validator is not installed: run make deps (npm ci in tests/validator)";
  TempDir dir;
  std::vector<fs::path> files;
  int n = 0;
  for (const Case& c : cases()) {
    const fs::path sub = dir / ("c" + std::to_string(n++));
    fs::create_directories(sub);
    ASSERT_EQ(run(c.command, sub).exit_code, 0) << c.label;
    files.push_back(sub / "out.glb");
  }
  EXPECT_TRUE(validates(dir.path(), files));
}

}  // namespace
}  // namespace anim::test
