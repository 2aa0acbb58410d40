// fk-rotate: write an action in which one joint turns by a rotation and its children follow.
#include <cstdio>

#include "libanim/ops/fk_rotate.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "fk-rotate", "Write an animation in which a joint turns by a rotation and its children follow.",
      "Appends an animation (an action unless --mode says otherwise) that turns --joint by --angle\n"
      "degrees about --axis, from the start pose (--anim A at --time T; with --anim left out: the rest\n"
      "pose) to the requested rotation times the start rotation. The joint turns about its own\n"
      "origin; its descendants swing about it and nothing outside its subtree moves.\n"
      "--space says where axis and angle are given: world (the scene), model (the frame the\n"
      "skeleton's root joint is defined in: the parent of the root joint of the first skin holding the\n"
      "joint, the scene when no skin does), parent (the joint's parent frame) or local (the joint's own\n"
      "frame). World and model rotations are converted into the parent space first, as the paper does.\n"
      "The duration is |angle| / --speed (the paper's 3 rad/s), or --duration; --keys keys at equal\n"
      "steps, which glTF players slerp between (default: neighbouring keys at most 34 degrees apart,\n"
      "at least 2, so that players that lerp quaternion components, Blender's importer among them,\n"
      "stay within 0.05 degrees of the slerp; see docs/players.md).\n"
      "With --anim, the other channels of A are held at their values at T, so the new action alone\n"
      "shows the start pose around the turn. A turn needing more than 4194304 keys (one per 34\n"
      "degrees or less) or lasting beyond float range is refused. --joint is a node name, or a node index\n"
      "when no node has that name (for models without names).\n"
      "Joint limits (the paper's bend limits) hold for FK as for IK: from node\n"
      "extras.anim_tools.limits, or --limits FILE.json (the schema ik-solve reads); a turn past them\n"
      "stops at the limit with a warning saying how many degrees were cut, or with --strict exit 1.",
      "fk-rotate --joint UpperArm_L --axis 0,0,1 --angle 60 samples/walker.gltf | ik-solve --effector Hand_R --target "
      "0.3,1.2,0.2 -o out.glb",
      // The op's messages name its fields; these are the ones whose flag is not their name.
      tools::with_flags(tools::kMotionFieldFlags, {{"angle_deg", "--angle"}})};
  FkRotateOptions options;
  std::string axis = "0,0,1";
  std::string limits;
  tools::PlayOptions play;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--joint", options.joint, "the node to turn: its name, or its index when no node has that name")
            ->required();
        app.add_option("--axis", axis, "X,Y,Z rotation axis (any non-zero length)")->capture_default_str();
        app.add_option("--angle", options.angle_deg, "rotation angle in degrees (any finite value)")->required();
        tools::add_choice(app, "--space", options.space,
                          {{"world", RotationSpace::kWorld},
                           {"model", RotationSpace::kModel},
                           {"parent", RotationSpace::kParent},
                           {"local", RotationSpace::kLocal}},
                          "world | model | parent | local: the frame of --axis");
        tools::add_motion_options(app, options, "time in seconds of the --anim pose (default 0; --at, its old name)");
        app.add_option("--keys", options.keys,
                       "number of keys (>= 2), exactly; default: at most 34 degrees apart, at least 2")
            ->default_str("auto");
        app.add_option("--name", options.name, "name of the new animation (default: 'FK JOINT')");
        app.add_option("--limits", limits, "FILE.json with joint limits (overrides node extras)");
        app.add_flag("--strict", options.strict, "exit 1 (and write no output) when the limits cut the turn");
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        ANIM_TRY_ASSIGN(options.axis, tools::parse_vec3(axis, "--axis"));
        ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, PlayMode::kAction));
        ANIM_TRY_ASSIGN(options.limits_text, tools::read_optional_text_file(limits));
        options.limits_file = limits;
        std::string written, start = "the rest pose";  // -v: the new animation and where it starts
        return ctx.transform(
            [&](Document& doc) -> Result<FkRotateReport> {
              ANIM_TRY_ASSIGN(FkRotateReport report, fk_rotate(doc, options));
              if (report.start_animation >= 0)
                start = tools::animation_named(doc, report.start_animation) + " at " +
                        format_seconds(options.at_s.value_or(0.0));
              if (report.start_animation >= 0 && options.animation.empty())
                ctx.info(tools::only_animation_taken(doc, report.start_animation));
              written = tools::animation_named(doc, report.animation);
              return report;
            },
            [&](const FkRotateReport& report) {
              char line[160];
              std::snprintf(line, sizeof line, " turns %.6g deg in %s space, %d keys over %.6g s", options.angle_deg,
                            rotation_space_name(options.space), report.keys, report.duration_s);
              ctx.info("added " + written + " from " + start + ": " + report.label + line);
            });
      });
}
