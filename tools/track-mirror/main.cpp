// track-mirror: make a glTF animation a cycle (mirrored in time, or closed), or mirror it left/right.
#include <optional>

#include "libanim/ops/mirror.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "track-mirror",
      "Make a glTF animation a cycle by mirroring it in time or closing it; or mirror it left/right.",
      "Edits the animation --anim (with --anim left out: the file's only animation; with several, a\n"
      "usage error lists their names), in place or, with --name, as a new one.\n"
      "Default: mirror in time. The keys are copied and appended in reverse order, reflected about the\n"
      "animation's end D: the result plays forward and back over twice the duration, its pose at D+x\n"
      "is the pose at D-x, and the turning key at D is not doubled. (STEP keys move to the other end of\n"
      "their step, as a step reversed in time does; CUBICSPLINE tangents are negated and swapped.)\n"
      "--close S instead adds closing keys after D: each track holds its last value up to D, then\n"
      "returns to its first key's value at D+S (LINEAR blends, STEP jumps back, CUBICSPLINE arrives\n"
      "with the first key's tangent), so the pose at the end equals the pose at the start.\n"
      "--joints GLOB (repeatable) limits either to the tracks of matching joints; the others keep\n"
      "their keys (a sampler they share with a matching joint is split). Both mark the result a cycle\n"
      "unless --mode says otherwise.\n"
      "--left-right mirrors every pose across the plane --plane x|y|z (its normal; through the world\n"
      "origin) and swaps left and right joints: each joint plays its partner's motion relative to the\n"
      "partner's rest, reflected, on its own rest. Partners are found by structure: the children of\n"
      "partners pair across them, those of a joint without a partner among themselves, with bone\n"
      "lengths equal within 1% of the rig's size and mirror-image rest offsets where the rest pose\n"
      "has them; names decide what the structure leaves open: the conventions *Left*/*Right*,\n"
      "*left*/*right*, *LEFT*/*RIGHT*, *_L/*_R, *_l/*_r, *.L/*.R, *.l/*.r, L_*/R_*, l_*/r_*, *_L_*/*_R_*\n"
      "(a trailing index, b_LeftArm_09 vs b_RightArm_06, ignored when no exact partner exists) or\n"
      "--pair 'L_*=R_*' ('*' matches any text, the same on both sides). When names and structure\n"
      "disagree, the structure wins with a warning; when nothing decides, the tool refuses (exit 2)\n"
      "and asks for --pair A=B: without '*' it pairs two joints outright (names, or node indices).\n"
      "Joints without a partner mirror onto themselves. Exact for a rest pose symmetric across the\n"
      "plane (a warning gives the largest asymmetry); mirroring twice gives back the original. The\n"
      "result keeps the animation's --mode/--weight unless given. Animators call this \"mirror\" too.",
      "track-mirror --anim Walk --left-right --name WalkMirrored samples/walker.gltf | anim-info --text",
      {{"animation", "--anim"}, {"close_s", "--close"}, {"pairs", "--pair"}}};
  MirrorOptions options;
  bool left_right = false;
  std::optional<double> close_s;
  std::optional<MirrorPlane> plane;
  std::vector<std::string> pairs;
  tools::PlayOptions play;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, std::string("animation name or index; ") + tools::kAnimDefaultOnly);
        app.add_option("--close", close_s, "S > 0: close the cycle with keys back to the first over S seconds");
        app.add_option("--joints", options.joints,
                       "GLOB: only the tracks of matching joints (repeatable; default: all)")
            ->allow_extra_args(false);
        app.add_flag("--left-right", left_right, "mirror poses across a plane, swapping left and right joints");
        tools::add_choice(app, "--plane", plane,
                          {{"x", MirrorPlane::kX}, {"y", MirrorPlane::kY}, {"z", MirrorPlane::kZ}},
                          "x | y | z: normal of the mirror plane for --left-right")
            ->default_str("x");
        app.add_option("--pair", pairs,
                       "A=B partner joints (names or node indices), or a name pattern 'L_*=R_*' (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--name", options.name, "write the result as a new animation of this name (default: in place)");
        tools::add_play_options(app, play, PlayMode::kCycle);
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (left_right && close_s) return usage_error("--close and --left-right cannot be combined");
        if (!left_right && (plane || !pairs.empty()))
          return usage_error("--plane and --pair apply to --left-right only");
        options.mode = left_right ? MirrorMode::kLeftRight : close_s ? MirrorMode::kClose : MirrorMode::kTime;
        options.close_s = close_s.value_or(0);
        options.plane = plane.value_or(MirrorPlane::kX);
        options.pairs.clear();  // a batch worker runs this once per input
        for (const std::string& text : pairs) {
          ANIM_TRY_ASSIGN(const PairRule rule, tools::parse_pair_rule(text));
          options.pairs.push_back(rule);
        }
        if (play.given()) {
          ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, left_right ? PlayMode::kAction : PlayMode::kCycle));
        }
        std::string source_named, written;  // -v: the animation edited and the one written
        return ctx.transform(
            [&](Document& doc) -> Result<MirrorReport> {
              source_named = tools::animation_named(doc, options.animation);
              ANIM_TRY_ASSIGN(MirrorReport report, mirror(doc, options));
              written = tools::animation_named(doc, report.animation);
              return report;
            },
            [&](const MirrorReport& report) {
              const char* done = left_right ? "mirrored left/right " : close_s ? "closed " : "mirrored in time ";
              ctx.info(done + source_named + (written == source_named ? "" : " into " + written) + ": " +
                       std::to_string(report.tracks) + " tracks written, " + format_seconds(report.duration_s) +
                       (left_right ? ", " + std::to_string(report.pairs) + " joints with a partner" : ""));
            });
      });
}
