// track-copy: copy some joints' tracks from one glTF animation into another or into a new one.
#include <optional>

#include "libanim/ops/copy.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "track-copy",
      "Copy the tracks of some joints from one glTF animation into another or a new one.",
      "Copies every channel of --anim A (--from, its old name, still works; with --anim left out: the\n"
      "file's only animation; with several, a usage error lists their names) whose joint's node name\n"
      "matches --joints GLOB (repeatable; * ? [abc]; default *; a plain number N is node N when no\n"
      "node has that name), keys unchanged: the paper's first way to start a generated animation.\n"
      "--to B replaces B's tracks on the same joints and paths and keeps the rest of B (and its\n"
      "--mode/--weight unless given); --name NEW writes them as a new\n"
      "animation, marked --mode (default action) with --weight (default 1). One of the two is needed.\n"
      "--from-file FILE[:ANIM] copies from another glTF file instead: its joints are matched to this\n"
      "file's nodes by name, and an error names the first joint this file lacks. Channels without a\n"
      "joint (KHR_animation_pointer) are not copied.",
      "track-copy --anim Wave --joints '*Arm_R' --joints 'Hand_R' --to Walk samples/walker.gltf -o waving-walk.glb",
      {{"from.animation", "--anim"}}};
  CopyOptions options;
  options.joints.clear();
  std::string from_file;
  tools::PlayOptions play;
  CLI::App* cli = nullptr;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        cli = &app;
        app.add_option("--anim,--from", options.from.animation,
                       std::string("animation to copy from: name or index; ") + tools::kAnimDefaultOnly);
        app.add_option("--from-file", from_file, "FILE[:ANIM]: copy from an animation of another glTF file");
        app.add_option("--joints", options.joints,
                       "GLOB or node index: joints whose tracks are copied (repeatable; default *)")
            ->allow_extra_args(false);
        app.add_option("--to", options.to, "existing animation to copy into");
        app.add_option("--name", options.name, "or: name of a new animation to copy into");
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (options.joints.empty()) options.joints.emplace_back("*");
        if (cli->count("--anim") && !from_file.empty())
          return usage_error("--anim and --from-file cannot be combined: use --from-file FILE:ANIM");
        if (play.given()) {
          ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, PlayMode::kAction));
        }
        std::optional<Document> other;
        std::string source_named;  // -v: the source animation, named before the copy
        if (!from_file.empty()) {
          const tools::FileAnimation source = tools::parse_file_animation(from_file);
          ANIM_TRY_ASSIGN(other, ctx.read_other(source.path));
          options.from = {source.animation, &*other, "'" + source.path + "'"};
          source_named = tools::animation_named(*other, source.animation) + " of '" + source.path + "'";
        }
        std::string written;
        return ctx.transform(
            [&](Document& doc) -> Result<CopyReport> {
              if (!other) source_named = tools::animation_named(doc, options.from.animation);
              ANIM_TRY_ASSIGN(CopyReport report, copy_tracks(doc, options));
              written = tools::animation_named(doc, report.animation);
              return report;
            },
            [&](const CopyReport& report) {
              ctx.info("copied " + std::to_string(report.tracks) + (report.tracks == 1 ? " track" : " tracks") +
                       " from " + source_named + " into " + written);
            });
      });
}
