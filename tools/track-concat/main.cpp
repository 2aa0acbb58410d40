// track-concat: one glTF animation that plays A, then B, then C (or their keys interleaved).
#include <deque>
#include <optional>

#include "libanim/ops/concat.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "track-concat",
      "Concatenate glTF animations in time, or interleave their keys.",
      "Writes one animation that plays --anim A (with --anim left out: the file's only animation; with\n"
      "several, a usage error lists their names), then each --then B / --then-file FILE[:ANIM] in the\n"
      "order given. B's keys are shifted by A's end + --gap - B's start (A's duration plus the gap for\n"
      "animations that start at 0), so the result lasts the sum of the durations plus the gaps.\n"
      "A joint (and path) that one part does not move holds its last value from the part before, or\n"
      "its rest pose (the node's own transform) before any part moved it. Where B starts exactly at\n"
      "A's end, B's first key wins at that time (A keeps its value up to one float step before it);\n"
      "equal values there become one key, so a cycle concatenated with itself has no doubled key.\n"
      "During a gap each track goes from A's last value to B's first by its interpolation (LINEAR\n"
      "blends, STEP holds, CUBICSPLINE eases). Tracks of different interpolation are converted to the\n"
      "more general one (STEP < LINEAR < CUBICSPLINE), keeping their curves (LINEAR rotations joined\n"
      "to CUBICSPLINE ones become Hermite curves through the same keys, close to the slerp).\n"
      "--interleave: no shift; each joint's keys from all the animations are merged on one timeline,\n"
      "ordered by time; at equal times the later animation's key stays (--prefer first: the first's).\n"
      "--then-file reads an animation from another glTF file; its joints are matched to this file's\n"
      "nodes by name (an error names the first joint this file lacks). FILE alone needs a file with\n"
      "one animation. Without --name the result replaces A; with --name it is added as a new\n"
      "animation and A stays. The result is marked --mode (default action) with --weight (default 1).\n"
      "Key times must stay within float32 (--gap included) and the result within 4194304 keys per\n"
      "track and 67108864 in all; past that the run is refused with the estimate.",
      "track-concat --anim Walk --then Wave samples/walker.gltf | track-mirror --anim Walk --close 0.25 -o "
      "walk-wave.glb",
      {{"animation", "--anim"}, {"gap_s", "--gap"}}};
  ConcatOptions options;
  std::vector<std::string> then;
  std::vector<std::string> then_files;
  bool interleave = false;
  std::optional<Prefer> prefer;
  tools::PlayOptions play;
  CLI::App* cli = nullptr;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        cli = &app;
        app.add_option("--anim", options.animation,
                       std::string("animation A: name or index; ") + tools::kAnimDefaultOnly);
        app.add_option("--then", then, "animation B of this file to play after A (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--then-file", then_files, "FILE[:ANIM]: an animation of another glTF file (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--gap", options.gap_s, "seconds between one animation's end and the next's start (>= 0)")
            ->capture_default_str();
        app.add_flag("--interleave", interleave, "merge the keys on one timeline instead of appending in time");
        tools::add_choice(app, "--prefer", prefer, {{"later", Prefer::kLater}, {"first", Prefer::kFirst}},
                          "later | first: whose key stays at equal times with --interleave")
            ->default_str("later");
        app.add_option("--name", options.name, "write the result as a new animation of this name (default: replace A)");
        app.add_option(
               "--joints", options.joints,
               "GLOB: join only these joints' tracks, the others stay A's (repeatable; * ? [abc], or a node index)")
            ->allow_extra_args(false);
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        options.mode = interleave ? ConcatMode::kInterleave : ConcatMode::kAppend;
        if (prefer && !interleave) return usage_error("--prefer applies to --interleave only");
        options.prefer = prefer.value_or(Prefer::kLater);
        if (play.given()) {
          ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, PlayMode::kAction));
        }
        // Parts in command-line order, whichever of the two options names them.
        options.then.clear();  // a batch worker runs this once per input
        std::deque<Document> others;
        std::size_t next_then = 0, next_file = 0;
        std::string parts_named;  // -v: "'Walk' (#0), then 'Run' (#1)", named before the edit
        for (const CLI::Option* o : cli->parse_order()) {
          if (o->get_name() == "--then") {
            options.then.push_back({then[next_then++], nullptr, ""});
          } else if (o->get_name() == "--then-file") {
            const tools::FileAnimation part = tools::parse_file_animation(then_files[next_file++]);
            ANIM_TRY_ASSIGN(Document other, ctx.read_other(part.path));
            others.push_back(std::move(other));
            options.then.push_back({part.animation, &others.back(), "'" + part.path + "'"});
          }
        }
        std::string written;
        return ctx.transform(
            [&](Document& doc) -> Result<ConcatReport> {
              parts_named = tools::animation_named(doc, options.animation);
              for (const AnimationSource& part : options.then)
                parts_named += ", then " + (part.document ? tools::animation_named(*part.document, part.animation) +
                                                                " of " + part.label
                                                          : tools::animation_named(doc, part.animation));
              ANIM_TRY_ASSIGN(ConcatReport report, concat(doc, options));
              written = tools::animation_named(doc, report.animation);
              return report;
            },
            [&](const ConcatReport& report) {
              ctx.info((interleave ? "interleaved " : "concatenated ") + parts_named + " into " + written + ": " +
                       format_seconds(report.duration_s));
            });
      });
}
