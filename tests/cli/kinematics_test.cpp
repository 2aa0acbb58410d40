// fk-rotate and ik-solve as a user runs them: outputs validate, the written file reaches the target,
// reports, --strict, and every rejection (exit code, one error line naming input and pointer, no output).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/scene_io.h"
#include "support/assets.h"
#include "support/run.h"

namespace anim::test {
namespace {

const std::string kWalker = ANIM_SOURCE_DIR "/samples/walker.gltf";

Document load(const fs::path& p) { return load_asset(p); }

// Effector world position when the last animation of the file plays alone, at its end.
glm::vec3 effector_at_end(const fs::path& file, const std::string& effector) {
  const Document doc = load(file);
  const int index = static_cast<int>(doc.json["animations"].size()) - 1;
  auto tree = read_node_tree(doc);
  Pose pose = rest_pose(*tree);
  auto clip = read_clip(doc, index);
  apply_clip(*clip, clip->end_s(), pose);
  std::vector<glm::mat4> world;
  local_to_world(tree->parents, pose.local, world);
  for (std::size_t i = 0; i < world.size(); ++i)
    if (node_name(doc, static_cast<int>(i)) == effector) return glm::vec3(world[i][3]);
  ADD_FAILURE() << "no node " << effector;
  return {};
}

TEST(Kinematics, HelpListsTheOptionsAndExitCodes) {
  TempDir dir;
  for (const char* tool : {"fk-rotate", "ik-solve"}) {
    const RunResult r = run(std::string(tool) + " --help", dir.path());
    EXPECT_EQ(r.exit_code, 0) << tool;
    EXPECT_NE(r.out.find("Exit codes"), std::string::npos) << tool;
    EXPECT_NE(r.out.find("--speed"), std::string::npos) << tool;
  }
  const RunResult ik = run("ik-solve --help", dir.path());
  for (const char* opt :
       {"--effector", "--target", "--order", "--clamp", "--chain", "--max-iter", "--tolerance", "--limits",
        "--target-track", "--target-node", "--fps", "--report", "--strict", "--keys", "--mode"})
    EXPECT_NE(ik.out.find(opt), std::string::npos) << opt;
  const RunResult fk = run("fk-rotate --help", dir.path());
  for (const char* opt :
       {"--joint", "--axis", "--angle", "--space", "--anim", "--at", "--duration", "--keys", "--name"})
    EXPECT_NE(fk.out.find(opt), std::string::npos) << opt;
}

TEST(Kinematics, CommonContract) {
  TempDir dir;
  for (const std::string tool : {"fk-rotate", "ik-solve"}) {
    const RunResult v = run(tool + " --version", dir.path());
    EXPECT_EQ(v.exit_code, 0);
    EXPECT_EQ(v.out, tool + " (anim-tools) " ANIM_VERSION "\n");
    const std::string needed = tool == "fk-rotate" ? " --joint Head --angle 10" : " --effector Hand_L --target 0,1,0";
    const RunResult u = run(tool + needed + " --no-such-option x.glb", dir.path());
    EXPECT_EQ(u.exit_code, 2) << u.err;
    EXPECT_EQ(line_count(u.err), 1) << u.err;
    const RunResult missing = run(tool + needed + " missing.glb -o out.glb", dir.path());
    EXPECT_EQ(missing.exit_code, 3) << missing.err;
    EXPECT_NE(missing.err.find(tool + ": error: "), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
    // -o may name the input: all input is read before output is opened.
    fs::copy_file(kWalker, dir / "same.gltf", fs::copy_options::overwrite_existing);
    const RunResult same = run(tool + needed + " same.gltf -o same.gltf", dir.path());
    EXPECT_EQ(same.exit_code, 0) << same.err;
    EXPECT_EQ(load(dir / "same.gltf").json["animations"].size(), 3u);
  }
}

TEST(Kinematics, WrittenFileReachesTheTargetAndTheReportSaysSo) {
  TempDir dir;
  const RunResult r =
      run("ik-solve --effector Hand_L --target 0.45,1.2,0.25 --report ik.json \"" + kWalker + "\" -o reach.glb",
          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto report = nlohmann::json::parse(read_file_text(dir / "ik.json"));
  EXPECT_EQ(report["reached"], true);
  const float tolerance = report["tolerance"].get<float>();
  EXPECT_LE(glm::length(effector_at_end(dir / "reach.glb", "Hand_L") - glm::vec3(0.45f, 1.2f, 0.25f)),
            tolerance * 1.001f);
  // -v prints the same on stderr
  const RunResult v =
      run("ik-solve -v --effector Hand_L --target 0.45,1.2,0.25 \"" + kWalker + "\" -o v.glb", dir.path());
  EXPECT_NE(v.err.find("'Hand_L': reached"), std::string::npos) << v.err;
}

TEST(Kinematics, MovingTargetFromATrackFile) {
  TempDir dir;
  write_file_text(dir / "track.json",
                  R"({"times": [0, 0.5, 1], "positions": [[0.4, 1.2, 0.2], [0.3, 1.3, 0.25], [0.45, 1.15, 0.2]]})");
  const RunResult r = run("ik-solve --effector Hand_L --chain 2 --target-track track.json --fps 10 --report - \"" +
                              kWalker + "\" -o baked.gltf",
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.err);
  EXPECT_EQ(report["frames"].size(), 11u);
  EXPECT_EQ(report["reached"], true);
  EXPECT_LE(glm::length(effector_at_end(dir / "baked.gltf", "Hand_L") - glm::vec3(0.45f, 1.15f, 0.2f)),
            report["tolerance"].get<float>() * 1.001f);
}

TEST(Kinematics, FkThenIkInAPipe) {
  TempDir dir;
  const RunResult r = run("fk-rotate --joint UpperArm_R --axis 0,0,1 --angle -60 --name Raise \"" + kWalker +
                              "\" | ik-solve --effector Hand_L --target 0.3,1.5,0.2 --name Reach -o both.glb",
                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Document doc = load(dir / "both.glb");
  ASSERT_EQ(doc.json["animations"].size(), 4u);
  EXPECT_EQ(doc.json["animations"][2]["name"], "Raise");
  EXPECT_EQ(doc.json["animations"][3]["name"], "Reach");
  EXPECT_EQ(doc.json["animations"][3]["extras"]["anim_tools"]["mode"], "action");
}

TEST(Kinematics, StrictFailsOnAnUnreachableTargetButStillWritesTheReport) {
  TempDir dir;
  const RunResult loose =
      run("ik-solve --effector Hand_L --target 3,1.4,0 \"" + kWalker + "\" -o loose.glb", dir.path());
  EXPECT_EQ(loose.exit_code, 0) << loose.err;
  EXPECT_TRUE(fs::exists(dir / "loose.glb"));
  const RunResult strict =
      run("ik-solve --strict --report r.json --effector Hand_L --target 3,1.4,0 \"" + kWalker + "\" -o strict.glb",
          dir.path());
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_EQ(line_count(strict.err), 1) << strict.err;
  EXPECT_NE(strict.err.find("ik-solve: error: " + kWalker + ": "), std::string::npos) << strict.err;
  EXPECT_NE(strict.err.find("not reached"), std::string::npos) << strict.err;
  EXPECT_FALSE(fs::exists(dir / "strict.glb"));
  EXPECT_EQ(nlohmann::json::parse(read_file_text(dir / "r.json"))["reached"], false);
}

// Fox's right hand: the estimated chain (one bone) misses by 1.5 units; --chain auto lengthens it
// and the file written reaches the target when played (FK of the IK result).
TEST(Kinematics, AutoChainReachesOnFoxAndAMissIsNeverSilent) {
  TempDir dir;
  const std::string fox = " \"" + asset("Fox/glTF-Binary/Fox.glb").string() + "\"";
  const RunResult r =
      run("ik-solve --effector b_RightHand_08 --target=-8,25,35 --report r.json" + fox + " -o fox.glb", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto report = nlohmann::json::parse(read_file_text(dir / "r.json"));
  EXPECT_EQ(report["reached"], true);
  EXPECT_EQ(report["chain_estimate"], 1);
  EXPECT_EQ(report["chain"].size(), 2u);
  EXPECT_LE(glm::length(effector_at_end(dir / "fox.glb", "b_RightHand_08") - glm::vec3(-8, 25, 35)),
            report["tolerance"].get<float>() * 1.001f);
  // --chain 1 is taken as given: a warning with the distance and the chain, exit 0.
  const RunResult one =
      run("ik-solve --effector b_RightHand_08 --chain 1 --target=-8,25,35" + fox + " -o one.glb", dir.path());
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(line_count(one.err), 1) << one.err;
  EXPECT_EQ(one.err.rfind("ik-solve: warning: ", 0), 0u) << one.err;
  for (const char* words :
       {"'b_RightHand_08' stops 1.5", "with a chain of 1 bone ('b_RightForeArm_07')", "not reached"})
    EXPECT_NE(one.err.find(words), std::string::npos) << words << "\n" << one.err;
  EXPECT_TRUE(fs::exists(dir / "one.glb"));
  // Out of reach of any chain: the warning says the chain grew to the skin's root; --strict fails.
  const RunResult far = run("ik-solve --effector b_RightHand_08 --target=-8,250,35" + fox + " -o far.glb", dir.path());
  EXPECT_EQ(far.exit_code, 0) << far.err;
  EXPECT_EQ(line_count(far.err), 1) << far.err;
  EXPECT_NE(far.err.find("up to the skin's root joint: not reached"), std::string::npos) << far.err;
  const RunResult strict =
      run("ik-solve --strict --effector b_RightHand_08 --target=-8,250,35" + fox + " -o strict.glb", dir.path());
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_TRUE(is_error_line(strict.err, "ik-solve",
                            {"Fox.glb: the effector 'b_RightHand_08' stops", "not reached (--strict)"}));
  EXPECT_FALSE(fs::exists(dir / "strict.glb"));
}

// Absurd work is refused up front with the estimate: one error line, exit 2, no output.
TEST(Kinematics, AbsurdRequestsAreRefusedWithTheEstimate) {
  TempDir dir;
  write_file_text(dir / "long.json", R"({"times": [0, 1000], "positions": [[0.4, 1.2, 0.2], [0.4, 1.2, 0.2]]})");
  const std::string in = " \"" + kWalker + "\"";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"fk-rotate --joint Head --angle 1e10",
       "--angle 1e10 at one key per 34 degrees or less would write 3.33e8 keys per track; at most 4194304"},
      {"fk-rotate --joint Head --angle 1e308", "keys per track; at most 4194304"},
      {"fk-rotate --joint Head --angle 1e308 --keys 2", "beyond the range of glTF key times"},
      {"fk-rotate --joint Head --angle 10 --keys 100000000", "--keys 100000000 would write"},
      {"fk-rotate --joint Head --angle 10 --axis 1e300,0,0", "--axis must be within float range"},
      {"ik-solve --effector Hand_L --target-track long.json --fps 1e9",
       "--fps 1e9 over 1000 s of moving target would write 1e12 keys"},
      {"ik-solve --effector Hand_L --target-node Hand_R --anim Walk --fps 1e300", "--fps 1e300 over"},
      {"ik-solve --effector Hand_L --target 0.4,1.2,0.2 --duration 1e39", "--duration 1e39 s is beyond"},
      {"ik-solve --effector Hand_L --target 1e300,0,0", "--target must be within float range"},
      {"ik-solve --effector Hand_L --target 0.4,1.2,0.2 --chain 1e300", "--chain must be a whole number"},
      {"ik-solve --effector Hand_L --target 0.4,1.2,0.2 --max-iter 1000000", "--max-iter must be at most 100000"},
      {"ik-solve --effector Hand_L --target 0.4,1.2,0.2 --keys 100000000", "--keys 100000000 would write"},
  };
  for (const auto& [args, words] : cases) {
    const RunResult r = run(args + in + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(is_error_line(r.err, args.substr(0, args.find(' ')), {words})) << args;
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << args;
  }
  // A huge angle with explicit keys and duration is a finite turn, reduced before any cast.
  const RunResult ok =
      run("fk-rotate --joint Head --angle 1e308 --keys 2 --duration 1" + in + " -o ok.glb", dir.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(Kinematics, RejectionsGiveOneErrorLineAndNoOutput) {
  TempDir dir;
  write_file_text(dir / "bad_limits.json",
                  R"({"joints": {"LowerArm_L": {"min_deg": [10, 0, 0], "max_deg": [0, 0, 0]}}})");
  write_file_text(dir / "not_json.json", "{");
  write_file_text(dir / "bad_track.json", R"({"times": [0, 0], "positions": [[0,0,0],[0,0,0]]})");
  struct Case {
    std::string args;
    int code;
    std::string words;  // in the error line
  };
  const std::string in = " \"" + kWalker + "\"";
  const std::vector<Case> cases = {
      {"ik-solve --effector Tentacle --target 0,1,0" + in, 2, "/nodes: --effector: no node named 'Tentacle'"},
      {"ik-solve --effector Hand_L --chain 7 --target 0,1,0" + in, 2, "/nodes/8: --chain 7"},
      {"ik-solve --effector Hand_L --clamp 0 --target 0,1,0" + in, 2, "--clamp"},
      {"ik-solve --effector Hand_L --clamp -5 --target 0,1,0" + in, 2, "--clamp"},
      {"ik-solve --effector Hand_L --target nan,1,0" + in, 2, "--target"},
      {"ik-solve --effector Hand_L --target 1,2" + in, 2, "--target"},
      {"ik-solve --effector Hand_L --target 0,1,0 --limits bad_limits.json" + in, 2,
       "--limits bad_limits.json: /joints/LowerArm_L/min_deg/0"},
      {"ik-solve --effector Hand_L --target 0,1,0 --limits not_json.json" + in, 2,
       "--limits not_json.json: not valid JSON"},
      {"ik-solve --effector Hand_L --target 0,1,0 --limits missing.json" + in, 3, "missing.json"},
      {"ik-solve --effector Hand_L --target-track bad_track.json" + in, 2, "--target-track bad_track.json: /times/1"},
      {"ik-solve --effector Hand_L --target 0,1,0 --order random" + in, 2, "--order"},
      {"ik-solve --effector Hand_L --target 0,1,0 --max-iter 0" + in, 2, "--max-iter"},
      {"ik-solve --effector Hand_L --target 0,1,0 --chain two" + in, 2, "--chain"},
      {"ik-solve --effector Hand_L" + in, 2, "exactly one"},
      {"fk-rotate --joint Tail --angle 10" + in, 2, "/nodes: --joint: no node named 'Tail'"},
      {"fk-rotate --joint Head --angle 10 --axis 0,0,0" + in, 2, "--axis"},
      {"fk-rotate --joint Head --angle 10 --space scene" + in, 2, "--space"},
      {"fk-rotate --joint Head --angle 10 --speed 0" + in, 2, "--speed"},
      {"fk-rotate --joint Head --angle 10 --at 1" + in, 2,
       "/animations: --time needs --anim (the rest pose has no time): the file has 2 animations (#0 'Walk', #1 "
       "'Wave')"},
      {"fk-rotate --joint Head --angle 10 --anim Run" + in, 2, "/animations: no animation 'Run'"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.args + " -o out.glb", dir.path());
    EXPECT_EQ(r.exit_code, c.code) << c.args << "\n" << r.err;
    EXPECT_EQ(line_count(r.err), 1) << c.args << "\n" << r.err;
    const std::string tool = c.args.substr(0, c.args.find(' '));
    EXPECT_EQ(r.err.rfind(tool + ": error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.args << "\n" << r.err;
    if (c.words.rfind("/", 0) == 0) {
      EXPECT_NE(r.err.find(kWalker + ": " + c.words), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
  }
}

// A time, or a target node, needs an animation: with --anim left out, the file's only one (said
// with -v), the same bytes as naming it. CesiumMan has one animation.
TEST(Kinematics, TheOnlyAnimationIsTakenWhenOneIsNeeded) {
  TempDir dir;
  const std::string in = " \"" ANIM_ASSETS_DIR "/CesiumMan/glTF-Binary/CesiumMan.glb\"";
  for (const std::string args :
       {"fk-rotate --joint Skeleton_neck_joint_2 --angle 30 --time 1",
        "ik-solve --effector Skeleton_arm_joint_R__3_ --chain 2 --target 0,1,1 --time 1",
        "ik-solve --effector Skeleton_arm_joint_R__3_ --chain 2 --target-node Skeleton_arm_joint_L__2_ --fps 4"}) {
    const RunResult taken = run(args + " -v" + in + " -o taken.glb", dir.path());
    ASSERT_EQ(taken.exit_code, 0) << args << ": " << taken.err;
    const std::string tool = args.substr(0, args.find(' '));
    EXPECT_NE(taken.err.find(tool + ": --anim left out: taking the file's only animation, #0"), std::string::npos)
        << taken.err;
    const RunResult named = run(args + " --anim 0" + in + " -o named.glb", dir.path());
    ASSERT_EQ(named.exit_code, 0) << named.err;
    EXPECT_EQ(read_file_text(dir / "taken.glb"), read_file_text(dir / "named.glb")) << args;
  }
  EXPECT_TRUE(validates(dir.path(), {"taken.glb"}));
}

TEST(Kinematics, OutputsOnTheSampleRigAndTheHumanoidsValidate) {
  if (!fs::exists(ANIM_SOURCE_DIR "/tests/validator/node_modules/gltf-validator"))
    GTEST_FAIL() << "the validator is not installed: run make deps (npm ci in tests/validator)";
  TempDir dir;
  struct Input {
    std::string file, leaf, joint, anim, target_node;
  };
  const std::vector<Input> inputs = {
      {kWalker, "Hand_L", "UpperArm_L", "Walk", "Foot_R"},
      {asset("RiggedFigure/glTF-Binary/RiggedFigure.glb").string(), "arm_joint_L_3", "arm_joint_L_2", "0",
       "leg_joint_R_5"},
      {asset("CesiumMan/glTF-Draco/CesiumMan.gltf").string(), "Skeleton_arm_joint_L__2_", "Skeleton_arm_joint_L__3_",
       "0", "leg_joint_R_5"},
      {asset("Fox/glTF-Binary/Fox.glb").string(), "b_LeftHand_011", "b_Head_05", "Run", "b_RightFoot02_022"},
  };
  std::vector<std::string> outputs;
  int n = 0;
  for (const Input& i : inputs) {
    const std::vector<std::string> commands = {
        "fk-rotate --joint " + i.joint + " --axis 1,1,0 --angle 50",
        "fk-rotate --joint " + i.joint + " --axis 0,1,0 --angle 200 --space local --anim " + i.anim + " --at 0.5",
        "ik-solve --effector " + i.leaf + " --target 0.1,0.2,0.3 --keys 3",
        "ik-solve --effector " + i.leaf + " --chain 2 --target 0.1,0.2,0.3 --target-space model --anim " + i.anim +
            " --at 0.2 --order tip-first",
        "ik-solve --effector " + i.leaf + " --chain 2 --target-node " + i.target_node + " --anim " + i.anim +
            " --fps 10",
    };
    for (const std::string& c : commands) {
      for (const char* ext : {".glb", ".gltf"}) {
        const fs::path sub = dir / ("o" + std::to_string(n++));
        fs::create_directories(sub);
        const std::string out = (sub / (std::string("out") + ext)).string();
        const RunResult r = run(c + " -q \"" + i.file + "\" -o \"" + out + "\"", dir.path());
        EXPECT_EQ(r.exit_code, 0) << c << " " << i.file << ": " << r.err;
        if (r.exit_code == 0) outputs.push_back(out);
      }
    }
  }
  ASSERT_EQ(outputs.size(), 40u);
  EXPECT_TRUE(validates(dir.path(), outputs));
}

// fk-rotate respects joint limits as ik-solve does: a turn past them stops there with a warning
// naming the joint and the degrees cut; --strict makes that exit 1 with no output.
TEST(Kinematics, FkRotateStopsAtJointLimitsAndSaysSo) {
  TempDir dir;
  write_file_text(dir / "limits.json", R"({"joints": {"Head": {"min_deg": [-30, 0, 0], "max_deg": [30, 0, 0]}}})");
  const std::string turn = "fk-rotate --joint Head --axis 1,0,0 --angle 90 --space local ";
  const RunResult free_turn = run(turn + "\"" + kWalker + "\" -o free.glb", dir.path());
  ASSERT_EQ(free_turn.exit_code, 0) << free_turn.err;
  EXPECT_EQ(free_turn.err, "");
  const RunResult cut = run(turn + "--limits limits.json \"" + kWalker + "\" -o cut.glb", dir.path());
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  EXPECT_NE(cut.err.find("fk-rotate: warning: "), std::string::npos) << cut.err;
  EXPECT_NE(cut.err.find("joint 'Head' reaches its limits (limits.json)"), std::string::npos) << cut.err;
  EXPECT_NE(cut.err.find("cut by up to 60 deg"), std::string::npos) << cut.err;
  const RunResult strict = run(turn + "--limits limits.json --strict \"" + kWalker + "\" -o strict.glb", dir.path());
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_NE(strict.err.find("cut by up to 60 deg (--strict)"), std::string::npos) << strict.err;
  EXPECT_FALSE(fs::exists(dir / "strict.glb"));
}

}  // namespace
}  // namespace anim::test
