// anim-clip: cut a long glTF animation (a take) into named cycles and actions, and find a loop in it.
#include "libanim/core/format.h"
#include "libanim/gltf/play_info.h"
#include "libanim/ops/clip.h"
#include "libanim/track/frame_grid.h"
#include "tools/common/tool.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-clip",
      "Cut a long animation (a take) into named cycles and actions.",
      "Each --clip NAME=FROM:TO[,cycle|action] (repeatable) becomes a new animation: the take (--anim;\n"
      "with --anim left out: the file's only animation) over FROM to TO seconds, starting at 0 s, exact\n"
      "at the cut points (a cut between keys gets the value sampled there; every key inside is kept),\n"
      "marked cycle or action (default action) with that mode's default weight (cycle 1, action 4).\n"
      "--clips FILE.csv reads the same as lines name,from,to[,mode] (a header line allowed). Clips may\n"
      "overlap. The take is dropped unless --keep-take.\n"
      "--find-loop NAME=FROM:TO searches FROM to TO (on a --loop-fps grid) for the two instants whose\n"
      "poses match best (joint positions relative to the hips, and their velocities), cycles of at\n"
      "least --min-loop seconds, the shortest cycle among equally good ones; it cuts the cycle there and\n"
      "closes it with track-mirror --close's closing keys over the last frame step, the hips' travel\n"
      "over the cycle kept. -v reports each clip and the loop's period and pose distance at the seam.\n"
      "A range outside the take, an empty range, a name used twice (or by an animation kept) or a bad\n"
      "CSV line (with its number) is refused with exit 2 and no output.",
      "anim-clip --find-loop Walk=1:4 --clip Wave=4:5.5,action samples/walker_take.gltf | anim-info --text",
      {{"animation", "--anim"},
       {"loop_fps", "--loop-fps"},
       {"min_loop_s", "--min-loop"},
       {"clips", "--clip"},
       {"find_loop", "--find-loop"}}};
  ClipOptions options;
  std::vector<std::string> clips;
  std::string clips_file, find_loop;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, "the take: animation name or index (default: the only one)");
        app.add_option("--clip", clips, "NAME=FROM:TO[,cycle|action]: a clip to cut, seconds (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--clips", clips_file, "FILE.csv: clips as name,from,to[,mode] lines");
        app.add_flag("--keep-take", options.keep_take, "keep the take beside its clips");
        app.add_option("--find-loop", find_loop, "NAME=FROM:TO: cut the best loop found in that range as a cycle");
        app.add_option("--loop-fps", options.loop_fps, "frames per second of the loop search grid (> 0)")
            ->capture_default_str();
        app.add_option("--min-loop", options.min_loop_s, "shortest cycle the loop search considers, seconds (> 0)")
            ->capture_default_str();
      },
      [&](tools::Context& ctx) -> Result<void> {
        options.clips.clear();  // a batch worker runs this once per input
        for (const std::string& text : clips) {
          ANIM_TRY_ASSIGN(ClipSpec spec, parse_clip_spec(text, "`clips`"));
          options.clips.push_back(std::move(spec));
        }
        if (!clips_file.empty()) {
          ANIM_TRY_ASSIGN(const Bytes bytes, tools::read_option_file(clips_file));
          auto parsed = parse_clip_list(std::string(bytes.begin(), bytes.end()));
          if (!parsed) return tools::option_file_error("--clips", clips_file, parsed.error());
          options.clips.insert(options.clips.end(), parsed->begin(), parsed->end());
        }
        if (!find_loop.empty()) {
          ANIM_TRY_ASSIGN(ClipSpec spec, parse_clip_spec(find_loop, "`find_loop`"));
          spec.mode = PlayMode::kCycle;
          options.find_loop = spec;
        }
        return ctx.transform(
            [&](Document& doc) { return cut_clips(doc, options); },
            [&](const ClipReport& report) {
              for (const ClipReport::Entry& clip : report.clips)
                ctx.info("cut '" + clip.name + "' (" + play_mode_name(clip.mode) + ", #" + std::to_string(clip.index) +
                         "): " + format_seconds(clip.from_s) + " to " + format_seconds(clip.to_s));
              if (report.loop)
                ctx.info("loop: period " + format_seconds(report.loop->period_s) + ", pose distance at the seam " +
                         format_quantity(report.loop->seam_distance, 3));
            });
      });
}
