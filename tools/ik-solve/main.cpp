// ik-solve: write an action that moves a joint chain until the effector reaches a target (CCD).
#include "libanim/ops/ik_solve.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "ik-solve", "Write an animation that moves a joint chain until the effector reaches a target (IK).",
      "Appends an animation (an action unless --mode says otherwise) that moves the chain above\n"
      "--effector (--joint also names it) from the start pose (--anim A at --time T; with --anim left\n"
      "out: the rest pose) to a pose where the effector reaches --target (in --target-space world, the\n"
      "scene, or model, the frame of the skeleton's root joint). The solver is the paper's CCD\n"
      "variant: each iteration turns the chain's bones from the OLDEST to the youngest so that the\n"
      "direction to the effector lines up with the direction to the target, each turn clamped to\n"
      "--clamp degrees (this stops the 180-degree flips of\n"
      "a straight chain whose target is nearer than its length); --order tip-first is classic CCD.\n"
      "--chain auto takes the fewest bones whose summed length exceeds the distance from their base to\n"
      "the target (the paper's estimate); when that chain does not reach, it grows one bone at a time\n"
      "up to the skin's root joint (or the hierarchy's root) before giving up. --max-iter auto is\n"
      "the paper's estimate (the angle the oldest bone must turn / clamp, times 2), granted again\n"
      "while the effector keeps getting nearer (by 0.2% per round, up to 1000). Iterations stop\n"
      "within --tolerance or when one changes nothing.\n"
      "Joint limits come from node extras.anim_tools.limits, or --limits FILE.json\n"
      "({\"joints\": {NAME: {\"min_deg\": [x,y,z], \"max_deg\": [x,y,z]}}}, Euler XYZ degrees from the rest\n"
      "rotation; see docs/kinematics.md); no joint leaves its range.\n"
      "Keys: --keys K solves for targets along the straight line from the effector to the target; the\n"
      "duration is the largest angle a joint turns / --speed, or --duration. Without --keys (and for a\n"
      "moving target) keys more than 34 degrees apart get slerp samples between them, so that players\n"
      "that lerp quaternion components (Blender's importer) stay within 0.05 degrees of the slerp.\n"
      "A moving target, --target-track FILE.json ({\"times\": [...], \"positions\": [[x,y,z], ...]}) or\n"
      "--target-node NAME (moved by --anim), is solved at every frame (--fps) from the previous frame's\n"
      "solution and baked as keys; with --anim, that animation's other channels are copied in.\n"
      "An unreachable target is not an error: the chain stretches toward it, a warning gives the\n"
      "distance left and the chain used, and so does the report (--report FILE.json, or -v); --strict\n"
      "makes it exit 1 with no output (the report is still written). --effector and --target-node\n"
      "are node names, or node indices when no node has that name (for models without names).\n"
      "Bounds: --keys and the frames of a moving target at most 4194304, --max-iter at most 100000.",
      "ik-solve --effector Hand_L --target 0.4,1.3,0.3 --report ik.json samples/walker.gltf -o reach.glb",
      // The op's messages name its fields; these are the ones whose flag is not their name.
      tools::with_flags(tools::kMotionFieldFlags, {{"clamp_deg", "--clamp"}, {"max_iterations", "--max-iter"}})};
  IkSolveOptions options;
  std::string target, target_track, chain = "auto", max_iter = "auto", limits, report_file;
  bool strict = false;
  tools::PlayOptions play;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        // --effector says which joint: the one that reaches; --joint is every tool's word for one joint.
        app.add_option("--effector,--joint", options.effector,
                       "the joint that must reach the target: name, or index when no node has that name")
            ->required();
        app.add_option("--target", target, "X,Y,Z target position");
        tools::add_choice(app, "--target-space", options.target_space,
                          {{"world", TargetSpace::kWorld}, {"model", TargetSpace::kModel}},
                          "world | model: the frame of --target and --target-track");
        app.add_option("--target-track", target_track, "FILE.json: a moving target, times and positions");
        app.add_option("--target-node", options.target_node,
                       "a node (name or index) moved by --anim: its position is the moving target");
        tools::add_choice(app, "--order", options.order,
                          {{"oldest-first", CcdOrder::kOldestFirst}, {"tip-first", CcdOrder::kTipFirst}},
                          "oldest-first (the paper) | tip-first (classic CCD)");
        app.add_option("--clamp", options.clamp_deg, "largest turn of a bone per iteration, degrees in (0, 180]")
            ->capture_default_str();
        app.add_option("--chain", chain, "N (bones above the effector that turn, >= 1) | auto")->capture_default_str();
        app.add_option("--max-iter", max_iter, "N (iterations per solve, 1..100000) | auto")->capture_default_str();
        app.add_option("--tolerance", options.tolerance,
                       "reach distance in world units (> 0); default 1e-3 of the model's size")
            ->default_str("auto");
        app.add_option("--limits", limits, "FILE.json with joint limits (overrides node extras)");
        tools::add_motion_options(
            app, options, "time in seconds of the --anim pose (default 0; fixed target only; --at, its old name)");
        app.add_option("--keys", options.keys,
                       "keys of a fixed-target animation (>= 2), exactly; default: 2, plus keys where the "
                       "chain turns more than 34 degrees between them")
            ->default_str("auto");
        app.add_option("--fps", options.fps, "frames per second of a moving-target bake (> 0)")->capture_default_str();
        app.add_option("--name", options.name, "name of the new animation (default: 'IK EFFECTOR')");
        app.add_option("--report", report_file, "write the solve report as JSON to FILE (- for stderr)");
        app.add_flag("--strict", strict, "exit 1 (and write no output) when the target is not reached");
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (!target.empty()) {
          ANIM_TRY_ASSIGN(options.target, tools::parse_vec3(target, "--target"));
        }
        ANIM_TRY_ASSIGN(options.chain, tools::parse_count_or_auto(chain, "--chain"));
        ANIM_TRY_ASSIGN(options.max_iterations, tools::parse_count_or_auto(max_iter, "--max-iter"));
        ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, PlayMode::kAction));
        ANIM_TRY_ASSIGN(options.limits_text, tools::read_optional_text_file(limits));
        options.progress = ctx.progress("solving frames");
        options.limits_file = limits;
        if (!target_track.empty()) {
          ANIM_TRY_ASSIGN(const Bytes bytes, tools::read_option_file(target_track));
          ANIM_TRY_ASSIGN(
              options.target_track,
              parse_target_track(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                                 target_track));
        }
        std::string written, start = "the rest pose";  // -v: the new animation and where it starts
        return ctx.transform(
            [&](Document& doc) -> Result<IkSolveReport> {
              ANIM_TRY_ASSIGN(IkSolveReport report, ik_solve(doc, options));
              if (report.start_animation >= 0)
                start = tools::animation_named(doc, report.start_animation) +
                        (options.at_s ? " at " + format_seconds(*options.at_s) : "");
              if (report.start_animation >= 0 && options.animation.empty())
                ctx.info(tools::only_animation_taken(doc, report.start_animation));
              written = tools::animation_named(doc, report.animation);
              return report;
            },
            [&](const IkSolveReport& report) -> Result<void> {
              ctx.info("added " + written + " from " + start + ": " + ik_report_line(report));
              if (!report_file.empty()) ANIM_TRY(tools::write_option_file(report_file, ik_report_json(report)));
              // A miss is never silent: a warning, or with --strict the one error line.
              if (!report.reached && strict) return bad_input_error(report.miss + " (--strict)");
              if (!report.reached) ctx.warn(report.miss);
              return {};
            });
      });
}
