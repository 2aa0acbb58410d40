// ik_solve: the written file, played by itself, brings the effector to the target at the animation's
// end (and to the moving target at every frame); limits hold in the file; rejections.
#include "libanim/ops/ik_solve.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "libanim/gltf/joint_limits.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/play_info.h"
#include "ops/kinematics_support.h"
#include "support/assets.h"
#include "support/near.h"

namespace anim {
namespace {

int node_index(const Document& doc, const char* name) { return *find_node(doc, name, "test"); }

// Solves, writes, parses back and plays the new animation alone: returns the effector's world position
// at the animation's end.
struct Played {
  IkSolveReport report;
  Document out;
  glm::vec3 effector_at_end;
};

Played solve_and_play(Document doc, const IkSolveOptions& o) {
  auto report = ik_solve(doc, o);
  EXPECT_TRUE(report.has_value()) << report.error().pointer << ": " << report.error().message;
  Played p{*report, test::written(std::move(doc)), {}};
  const int effector = node_index(p.out, o.effector.c_str());
  auto clip = read_clip(p.out, p.report.animation);
  const auto world = test::played(p.out, p.report.animation, clip->end_s());
  p.effector_at_end = test::position(world[effector]);
  return p;
}

TEST(IkSolve, PlayedFromTheWrittenFileTheEffectorReachesTheTarget) {
  const glm::vec3 targets[] = {{0.45f, 1.2f, 0.25f}, {0.3f, 1.5f, 0.2f}, {0.1f, 1.1f, 0.3f}, {0.55f, 1.45f, -0.1f}};
  for (const CcdOrder order : {CcdOrder::kOldestFirst, CcdOrder::kTipFirst})
    for (const char* anim : {"", "Walk"})
      for (const glm::vec3& target : targets) {
        SCOPED_TRACE(std::string(anim) + " target " + std::to_string(target.x) + "," + std::to_string(target.y));
        IkSolveOptions o;
        o.effector = "Hand_L";
        o.target = target;
        o.order = order;
        o.animation = anim;
        if (*anim) o.at_s = 0.4;
        const Document in = test::walker();
        const int start_anim = *anim ? *find_animation(in, anim) : -1;
        const auto before = test::start_world(in, start_anim, 0.4f);
        Played p = solve_and_play(in, o);
        EXPECT_TRUE(p.report.reached) << ik_report_line(p.report);
        EXPECT_LE(glm::length(p.effector_at_end - target), p.report.tolerance * 1.001 + 1e-6)
            << ik_report_line(p.report);
        EXPECT_NEAR(glm::length(p.effector_at_end - target), p.report.distance, 1e-5);
        // The animation starts at the start pose, and nodes outside the chain's subtree never move.
        const auto at_start = test::played(p.out, p.report.animation, 0.0f);
        const auto at_end = test::played(p.out, p.report.animation, static_cast<float>(p.report.duration_s));
        auto tree = read_node_tree(p.out);
        const int base = node_index(p.out, p.report.chain.front().c_str());
        for (std::size_t i = 0; i < before.size(); ++i) {
          EXPECT_TRUE(test::mat_near(at_start[i], before[i], 1e-5f)) << i;
          bool below = false;
          for (int n = static_cast<int>(i); n >= 0; n = tree->parents[n]) below = below || n == base;
          if (!below) {
            EXPECT_TRUE(test::mat_near(at_end[i], before[i], 1e-5f)) << i;
          }
        }
        auto play = read_play_info(p.out, p.report.animation);
        EXPECT_EQ((*play)->mode, PlayMode::kAction);
        EXPECT_EQ((*play)->weight, kDefaultActionWeight);
      }
}

TEST(IkSolve, ChainAndIterationsComeFromThePapersEstimates) {
  IkSolveOptions o;
  o.effector = "Hand_L";
  o.target = glm::vec3(0.45f, 1.2f, 0.25f);
  Played p = solve_and_play(test::walker(), o);
  EXPECT_TRUE(p.report.chain_estimated);
  EXPECT_TRUE(p.report.iterations_estimated);
  // Arm bones 0.28125 + 0.25: enough for a target this near the upper arm, so the shoulder stays.
  EXPECT_EQ(p.report.chain, (std::vector<std::string>{"UpperArm_L", "LowerArm_L"}));
  o.chain = 4;
  o.max_iterations = 500;
  Played q = solve_and_play(test::walker(), o);
  EXPECT_EQ(q.report.chain, (std::vector<std::string>{"Chest", "Shoulder_L", "UpperArm_L", "LowerArm_L"}));
  EXPECT_EQ(q.report.max_iterations, 500);
  EXPECT_FALSE(q.report.iterations_estimated);
}

TEST(IkSolve, ModelSpaceTargetsAreInTheRootJointsParentFrame) {
  const Document in = test::load_asset(test::asset("CesiumMan/glTF/CesiumMan.gltf"));
  const auto world = test::start_world(in, -1, 0);
  const int hand = node_index(in, "Skeleton_arm_joint_L__2_");
  // A target a little away from the hand, given in the Armature's frame (node 1).
  const glm::vec3 target_world = test::position(world[hand]) + glm::vec3(0.05f, 0.05f, 0.05f);
  const glm::vec3 target_model = glm::vec3(glm::inverse(world[1]) * glm::vec4(target_world, 1));
  IkSolveOptions o;
  o.effector = "Skeleton_arm_joint_L__2_";
  o.target = target_model;
  o.target_space = TargetSpace::kModel;
  Played p = solve_and_play(in, o);
  EXPECT_TRUE(p.report.reached) << ik_report_line(p.report);
  EXPECT_LE(glm::length(p.effector_at_end - target_world), p.report.tolerance * 1.001);
}

TEST(IkSolve, UnreachableTargetIsAResultNotAnError) {
  IkSolveOptions o;
  o.effector = "Hand_L";
  o.target = glm::vec3(3, 1.4f, 0);
  o.chain = 2;
  Played p = solve_and_play(test::walker(), o);
  EXPECT_FALSE(p.report.reached);
  // Stretched: shoulder-side joint at (0.21875, 1.34375), arm 0.53125 long, pointing at the target.
  const glm::vec3 upper(0.21875f, 1.34375f, 0);
  EXPECT_NEAR(p.report.distance, glm::length(o.target.value() - upper) - 0.53125f, 2e-3);
}

TEST(IkSolve, LimitsFromExtrasAndFromAFileHoldAtEveryKey) {
  Document doc = test::walker();
  // The elbow is a hinge about X (0..120 degrees); the upper arm may swing 45 degrees each way.
  write_joint_limit(doc, node_index(doc, "LowerArm_L"), {0, 0, 0}, {120, 0, 0});
  IkSolveOptions o;
  o.effector = "Hand_L";
  o.target = glm::vec3(0.35f, 1.2f, 0.25f);
  o.chain = 2;
  o.keys = 4;
  o.limits_text = R"({"joints": {"UpperArm_L": {"min_deg": [-45, -45, -45], "max_deg": [45, 45, 45]}}})";
  o.limits_file = "limits.json";
  Played p = solve_and_play(std::move(doc), o);
  auto tree = read_node_tree(p.out);
  auto limits = read_joint_limits(p.out, *tree);
  ASSERT_TRUE(limits.has_value());
  std::vector<std::optional<JointLimit>> all = *limits;
  ASSERT_TRUE(apply_limits_file(p.out, *tree, *o.limits_text, "limits.json", all).has_value());
  auto clip = read_clip(p.out, p.report.animation);
  int checked = 0;
  for (const Channel& c : clip->channels) {
    if (c.path != TrackPath::kRotation || !all[c.node]) continue;
    const Track& t = clip->tracks[c.track];
    for (std::size_t k = 0; k < t.key_count(); ++k) {
      const float* v = t.key_value(k);
      EXPECT_TRUE(within_limit(*all[c.node], glm::quat(v[3], v[0], v[1], v[2]))) << "node " << c.node << " key " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8);
  for (const IkFrame& f : p.report.frames) EXPECT_LE(f.result.max_step_rad, 15 * 3.14159265f / 180 + 1e-4f);
}

TEST(IkSolve, MovingTargetTrackIsReachedAtEveryFrame) {
  TargetTrack track;
  for (int k = 0; k <= 8; ++k) {
    const float a = k * 3.14159265f / 4;
    track.times.push_back(0.25f * k);
    track.positions.push_back({0.35f + 0.1f * std::cos(a), 1.25f + 0.1f * std::sin(a), 0.2f});
  }
  for (const char* anim : {"", "Walk"}) {
    IkSolveOptions o;
    o.effector = "Hand_L";
    o.target_track = track;
    o.chain = 2;
    o.fps = 24;
    o.animation = anim;
    Document doc = test::walker();
    auto report = ik_solve(doc, o);
    ASSERT_TRUE(report.has_value()) << report.error().message;
    EXPECT_EQ(report->frames.size(), 49u);  // 2 s at 24 fps, and the end
    EXPECT_TRUE(report->reached) << ik_report_line(*report);
    const Document out = test::written(std::move(doc));
    const int hand = node_index(out, "Hand_L");
    for (const IkFrame& f : report->frames) {
      const auto world = test::played(out, report->animation, static_cast<float>(f.time_s));
      // The target at that time, linear between the track's keys.
      const float u = static_cast<float>(f.time_s) / 0.25f;
      const int k = std::min(7, static_cast<int>(u));
      const glm::vec3 target = glm::mix(track.positions[k], track.positions[k + 1], u - k);
      EXPECT_LE(glm::length(test::position(world[hand]) - target), report->tolerance * 1.001 + 1e-6) << f.time_s;
    }
  }
}

TEST(IkSolve, TargetNodeIsFollowedThroughTheAnimation) {
  IkSolveOptions o;
  o.effector = "Hand_L";
  o.target_node = "Hand_R";
  o.animation = "Wave";
  o.chain = 3;
  Document doc = test::walker();
  auto report = ik_solve(doc, o);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  const Document out = test::written(std::move(doc));
  const int left = node_index(out, "Hand_L"), right = node_index(out, "Hand_R");
  int reached = 0;
  for (const IkFrame& f : report->frames) {
    const auto world = test::played(out, report->animation, static_cast<float>(f.time_s));
    const float d = glm::length(test::position(world[left]) - test::position(world[right]));
    EXPECT_NEAR(d, f.result.distance, 1e-4) << f.time_s;
    reached += f.result.reached;
  }
  EXPECT_GT(reached, 0);
}

TEST(IkSolve, ATargetTooFarForFloatArithmeticIsRefusedNotWrittenAsNaN) {
  // Found by fuzz-op-ik-solve: a target at 3e38 overflowed Fox's foot chain and wrote NaN keys.
  const auto fox = test::asset("Fox/glTF-Binary/Fox.glb");
  IkSolveOptions o;
  o.effector = "b_RightFoot02_022";
  o.target = glm::vec3(1, 3e38f, 1);
  Document doc = test::load_asset(fox);
  const std::size_t animations = doc.json["animations"].size();
  auto r = ik_solve(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupported) << r.error().message;
  EXPECT_NE(r.error().message.find("not finite numbers"), std::string::npos) << r.error().message;
  EXPECT_EQ(doc.json["animations"].size(), animations);
  o.target = glm::vec3(1, 3e6f, 1);  // far, but within reach of the arithmetic: a result
  Document far = test::load_asset(fox);
  EXPECT_TRUE(ik_solve(far, o).has_value());
}

TEST(IkSolve, Rejections) {
  IkSolveOptions ok;
  ok.effector = "Hand_L";
  ok.target = glm::vec3(0.3f, 1.2f, 0.2f);
  auto fails = [](IkSolveOptions o, ErrorCode code, const std::string& pointer, const std::string& words) {
    Document doc = test::walker();
    auto r = ik_solve(doc, o);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, code) << r.error().message;
    EXPECT_EQ(r.error().pointer, pointer) << r.error().message;
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json["animations"].size(), 2u);
  };
  IkSolveOptions o = ok;
  o.effector = "Tentacle";
  fails(o, ErrorCode::kUsage, "/nodes", "Tentacle");
  o = ok;
  o.effector = "Hips";
  fails(o, ErrorCode::kUsage, "/nodes/0", "no parent");
  o = ok;
  o.chain = 7;
  fails(o, ErrorCode::kUsage, "/nodes/8", "only 6");
  o = ok;
  o.clamp_deg = 0;
  fails(o, ErrorCode::kUsage, "", "`clamp_deg`");
  o.clamp_deg = -5;
  fails(o, ErrorCode::kUsage, "", "`clamp_deg`");
  o = ok;
  o.target = glm::vec3(NAN, 1, 0);
  fails(o, ErrorCode::kUsage, "", "`target`");
  o = ok;
  o.target.reset();
  fails(o, ErrorCode::kUsage, "", "exactly one");
  o = ok;
  o.target_node = "Hand_R";
  fails(o, ErrorCode::kUsage, "", "exactly one");
  o = ok;
  o.tolerance = 0;
  fails(o, ErrorCode::kUsage, "", "`tolerance`");
  o = ok;
  o.keys = 1;
  fails(o, ErrorCode::kUsage, "", "`keys`");
  o = ok;
  o.target.reset();
  o.target_track = TargetTrack{{0}, {{0, 1, 0}}};
  o.at_s = 1;
  o.animation = "Walk";
  fails(o, ErrorCode::kUsage, "", "`at_s`");
  o = ok;
  o.target.reset();
  o.target_node = "Hand_R";  // moved by an animation, and the walker has two
  fails(o, ErrorCode::kUsage, "/animations", "`target_node` needs `animation`");
  o = ok;
  o.target.reset();
  o.target_node = "Hand_L";
  o.animation = "Walk";
  fails(o, ErrorCode::kUsage, "/nodes/8", "below the chain");
  o = ok;
  o.fps = 0;
  fails(o, ErrorCode::kUsage, "", "`fps`");
  for (const char* bad : {"{", "[]", R"({"joints": {"Elbow": {"min_deg": [0,0,0], "max_deg": [1,1,1]}}})",
                          R"({"joints": {"LowerArm_L": {"min_deg": [0,0], "max_deg": [1,1,1]}}})",
                          R"({"joints": {"LowerArm_L": {"min_deg": [10,0,0], "max_deg": [1,1,1]}}})",
                          R"({"joints": {"LowerArm_L": {"min_deg": [0,-95,0], "max_deg": [1,1,1]}}})",
                          R"({"joints": {"LowerArm_L": {"min": [0,0,0], "max_deg": [1,1,1]}}})"}) {
    o = ok;
    o.limits_text = bad;
    o.limits_file = "bad.json";
    fails(o, ErrorCode::kUsage, "", "`limits` bad.json");
  }
}

// Fox's right hand: the paper's estimate (one bone, which only reaches points on a sphere) misses
// this target by 1.5 units; --chain auto then lengthens the chain until it reaches, and the written
// file, played alone, brings the hand to the target (FK of the IK result).
TEST(IkSolve, AutoChainGrowsUntilItReachesOnFox) {
  const Document fox = test::load_asset(test::asset("Fox/glTF-Binary/Fox.glb"));
  IkSolveOptions o;
  o.effector = "b_RightHand_08";
  o.target = glm::vec3(-8, 25, 35);
  o.chain = 1;
  Played one = solve_and_play(fox, o);
  EXPECT_FALSE(one.report.reached);
  EXPECT_NEAR(one.report.distance, 1.5, 0.1);
  EXPECT_NE(one.report.miss.find("stops 1.5"), std::string::npos) << one.report.miss;
  EXPECT_NE(one.report.miss.find("with a chain of 1 bone ('b_RightForeArm_07')"), std::string::npos) << one.report.miss;
  o.chain = 0;
  Played grown = solve_and_play(fox, o);
  EXPECT_TRUE(grown.report.reached) << ik_report_line(grown.report);
  EXPECT_TRUE(grown.report.chain_estimated);
  EXPECT_EQ(grown.report.chain_estimate, 1);
  EXPECT_EQ(grown.report.chain, (std::vector<std::string>{"b_RightUpperArm_06", "b_RightForeArm_07"}));
  EXPECT_EQ(grown.report.miss, "");
  EXPECT_LE(glm::length(grown.effector_at_end - *o.target), grown.report.tolerance * 1.001);
  EXPECT_NE(ik_report_line(grown.report).find("(estimated 1, lengthened)"), std::string::npos)
      << ik_report_line(grown.report);
}

// Too far for any chain: auto grows to the skin's root joint and stops there; the miss names the
// distance and the chain. An explicit --chain is never lengthened.
TEST(IkSolve, AnUnreachableTargetSaysHowFarAndWithWhichChain) {
  const Document fox = test::load_asset(test::asset("Fox/glTF-Binary/Fox.glb"));
  IkSolveOptions o;
  o.effector = "b_RightHand_08";
  o.target = glm::vec3(-8, 250, 35);
  Played p = solve_and_play(fox, o);
  EXPECT_FALSE(p.report.reached);
  // The skin's root joint is _rootJoint: the chain climbs to it and not above (to the scene root).
  EXPECT_EQ(p.report.chain.front(), "_rootJoint");
  EXPECT_NE(p.report.miss.find("up to the skin's root joint: not reached"), std::string::npos) << p.report.miss;
  char distance[64];
  std::snprintf(distance, sizeof distance, "stops %.6g from the target", p.report.distance);
  EXPECT_NE(p.report.miss.find(distance), std::string::npos) << p.report.miss;
  EXPECT_NE(p.report.miss.find("with a chain of " + std::to_string(p.report.chain.size()) + " bones"),
            std::string::npos);
  const Json j = Json::parse(ik_report_json(p.report));
  EXPECT_EQ(j["warnings"].back(), p.report.miss);
  o.chain = 2;
  Played fixed = solve_and_play(fox, o);
  EXPECT_EQ(fixed.report.chain.size(), 2u);
  EXPECT_FALSE(fixed.report.chain_estimated);
}

TEST(IkSolve, UnnamedNodesAreNamedByIndexInOptionsAndMessages) {
  Document doc = test::walker();
  for (auto& node : doc.json["nodes"]) node.erase("name");
  IkSolveOptions o;
  o.effector = "8";  // Hand_L
  o.target = glm::vec3(3, 1.4f, 0);
  o.chain = 2;
  auto r = ik_solve(doc, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->effector_node, 8);
  EXPECT_EQ(r->chain_nodes, (std::vector<int>{6, 7}));
  EXPECT_NE(r->miss.find("the effector node 8 stops"), std::string::npos) << r->miss;
  EXPECT_NE(r->miss.find("(node 6 > node 7)"), std::string::npos) << r->miss;
  EXPECT_EQ(doc.json["animations"][r->animation]["name"], "IK node 8");
  EXPECT_EQ(Json::parse(ik_report_json(*r))["chain_nodes"], Json({6, 7}));
  o.effector = "99";
  r = ik_solve(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().message, "`effector`: no node named '99' (and 99 is not a node index: 20 nodes)");
  // A limits file names joints the same way.
  o.effector = "8";
  o.target = glm::vec3(0.3f, 1.2f, 0.2f);
  o.limits_text = R"({"joints": {"7": {"min_deg": [0, 0, 0], "max_deg": [0, 0, 0]}}})";
  o.limits_file = "l.json";
  r = ik_solve(doc, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  o.limits_text = R"({"joints": {"70": {"min_deg": [0, 0, 0], "max_deg": [0, 0, 0]}}})";
  r = ik_solve(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("`limits` l.json: /joints/70: no node named '70'"), std::string::npos)
      << r.error().message;
}

TEST(IkSolve, AbsurdWorkIsRefusedWithTheEstimate) {
  auto refused = [](IkSolveOptions o, const std::string& words) {
    Document doc = test::walker();
    auto r = ik_solve(doc, o);
    ASSERT_FALSE(r.has_value()) << words;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
    EXPECT_EQ(doc.json["animations"].size(), 2u);
  };
  IkSolveOptions ok;
  ok.effector = "Hand_L";
  ok.target = glm::vec3(0.3f, 1.2f, 0.2f);
  IkSolveOptions o = ok;
  o.keys = 5000000;
  refused(o, "`keys` 5000000 would write");
  o = ok;
  o.max_iterations = kMaxIterations + 1;
  refused(o, "`max_iterations` must be at most 100000");
  o = ok;
  o.tolerance = 1e300;
  refused(o, "`tolerance` must be within float range");
  o = ok;
  o.duration_s = 1e39;
  refused(o, "`duration_s` 1e39 s is beyond the range of glTF key times");
  o = ok;
  o.speed_rad_per_s = 1e-300;
  refused(o, "rad/s, a motion of");
  o = ok;
  o.target.reset();
  o.target_track = TargetTrack{{0, 1000}, {{0.3f, 1.2f, 0.2f}, {0.3f, 1.2f, 0.2f}}};
  o.fps = 1e9;
  refused(o, "`fps` 1e9 over 1000 s of moving target would write 1e12 keys per track; at most 4194304");
  o.target_track = TargetTrack{{0, 3e38f}, {{0.3f, 1.2f, 0.2f}, {0.3f, 1.2f, 0.2f}}};
  o.fps = 30;
  refused(o, "keys per track; at most 4194304");
  o = ok;
  o.target.reset();
  o.target_node = "Hand_R";
  o.animation = "Walk";
  o.fps = 1e300;
  refused(o, "`fps` 1e300 over");
}

TEST(IkSolve, MalformedLimitsInExtrasNameTheNode) {
  Document doc = test::walker();
  doc.json["nodes"][7]["extras"] = {{"anim_tools", {{"limits", {{"min_deg", {0, 0, 0}}, {"max_deg", {1, "x", 1}}}}}}};
  IkSolveOptions o;
  o.effector = "Hand_L";
  o.target = glm::vec3(0.3f, 1.2f, 0.2f);
  auto r = ik_solve(doc, o);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_EQ(r.error().pointer, "/nodes/7/extras/anim_tools/limits/max_deg/1");
}

TEST(IkSolve, TargetTrackFilesAreChecked) {
  EXPECT_TRUE(parse_target_track(R"({"times": [0, 1], "positions": [[0,0,0], [1,2,3]]})", "t.json").has_value());
  for (const char* bad :
       {"nope", R"({"times": [0, 1]})", R"({"times": [], "positions": []})",
        R"({"times": [0, 1], "positions": [[0,0,0]]})", R"({"times": [1, 0], "positions": [[0,0,0], [1,2,3]]})",
        R"({"times": [-1], "positions": [[0,0,0]]})", R"({"times": [0], "positions": [[0,0]]})",
        R"({"times": [0], "positions": [[0,"a",0]]})", R"({"times": [1e39], "positions": [[0,0,0]]})",
        R"({"times": [0], "positions": [[0,1e300,0]]})"}) {
    auto r = parse_target_track(bad, "t.json");
    ASSERT_FALSE(r.has_value()) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::kUsage);
    EXPECT_NE(r.error().message.find("`target_track` t.json"), std::string::npos);
  }
}

TEST(IkSolve, ReportJsonSaysWhatHappened) {
  Document doc = test::walker();
  IkSolveOptions o;
  o.effector = "Hand_L";
  o.target = glm::vec3(3, 1.4f, 0);
  auto r = ik_solve(doc, o);
  ASSERT_TRUE(r.has_value());
  const Json j = Json::parse(ik_report_json(*r));
  EXPECT_EQ(j["reached"], false);
  EXPECT_EQ(j["effector"], "Hand_L");
  EXPECT_GT(j["distance"].get<double>(), 1.0);
  EXPECT_EQ(j["chain"].size(), r->chain.size());
  EXPECT_EQ(j["order"], "oldest-first");
}

}  // namespace
}  // namespace anim
