// anim-retime: time-stretch, set the duration of, trim or resample glTF animations.
#include <cstdio>

#include "libanim/ops/retime.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-retime",
      "Retime glTF animations: stretch, set the duration, trim, resample.",
      "Edits the animation named by --anim (with --anim left out: every animation). Steps run in this\n"
      "order:\n"
      "  --trim FROM:TO  keep [FROM, TO] s of every track, then shift it to start at 0 s\n"
      "                  (keys are added at FROM and TO so the kept motion is unchanged)\n"
      "  --scale K       map every key time t to t*K (K > 1 is slower; the pivot is 0 s, so a\n"
      "                  hold before the first key stretches too); CUBICSPLINE tangents are\n"
      "                  rescaled so curves keep their shape\n"
      "  --duration S    the same stretch with K chosen so that end - start = S\n"
      "  --fps N         resample every track onto keys start + i/N (and the exact end):\n"
      "                  LINEAR and CUBICSPLINE become LINEAR, STEP stays STEP; -v prints the\n"
      "                  largest error (in the tracks' units, rotations in degrees); rotation\n"
      "                  keys more than 34 degrees apart get slerp samples between them, so that\n"
      "                  players that lerp quaternion components (Blender's importer) stay within\n"
      "                  0.05 degrees of the slerp (docs/players.md)\n"
      "Work is bounded: a request for more than 4194304 keys per track (kMaxKeysPerTrack) or 67108864\n"
      "in all (kMaxTotalKeys), or for key times beyond float32, is refused with the estimate (exit 2;\n"
      "exit 4 when the animation itself is too long for any grid of one key per second).\n"
      "Everything else in the file passes through unchanged.",
      "cat samples/walker.gltf | anim-retime --anim Walk --scale 2 | anim-offset --by 0.5 -o slow.glb",
      // --trim FROM:TO sets both ends; its messages name them as FROM and TO.
      {{"animation", "--anim"}, {"duration_s", "--duration"}, {"trim_from_s", "--trim FROM"}, {"trim_to_s", "TO"}}};
  RetimeOptions options;
  std::string trim;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, std::string("animation name or index; ") + tools::kAnimDefaultAll);
        app.add_option("--scale", options.scale, "time stretch factor K > 0");
        app.add_option("--duration", options.duration_s, "new duration in seconds (> 0)");
        app.add_option("--fps", options.fps, "resample at N keys per second (> 0)");
        app.add_option("--trim", trim, "FROM:TO in seconds, the part to keep");
        app.add_option("--joints", options.joints,
                       "GLOB: edit only these joints' tracks (repeatable; * ? [abc], or a node index; default: all)")
            ->allow_extra_args(false);
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (!trim.empty()) {
          ANIM_TRY_ASSIGN(const tools::TimeRange range, tools::parse_time_range(trim, "--trim"));
          options.trim_from_s = range.from_s;
          options.trim_to_s = range.to_s;
        }
        std::vector<std::optional<tools::KeySpan>> before;  // -v: each animation's span before the edit
        return ctx.transform(
            [&](Document& doc) {
              if (ctx.verbose()) before = tools::key_spans(doc);
              return retime(doc, options);
            },
            [&](const RetimeReport& report) {
              for (const auto& a : report.animations) {
                std::string text =
                    "retimed " + (a.name.empty() ? "#" + std::to_string(a.index)
                                                 : "'" + a.name + "' (#" + std::to_string(a.index) + ")");
                text += ": ";
                const std::size_t i = static_cast<std::size_t>(a.index);
                if (i < before.size() && before[i])
                  text += format_seconds(before[i]->end_s - before[i]->start_s) + " -> ";
                text += format_seconds(a.duration_s);
                if (a.resampled) {
                  char line[160];
                  std::snprintf(line, sizeof line, "; resampled, largest error %.3g (units), %.3g deg",
                                a.max_vector_error, a.max_rotation_error_rad * 57.29577951308232);
                  text += line;
                  if (a.added_rotation_keys)
                    text +=
                        ", " + std::to_string(a.added_rotation_keys) + " rotation keys added (at most 34 deg apart)";
                }
                ctx.info(text);
              }
              if (!options.scale && !options.duration_s && !options.fps && !options.trim_from_s)
                ctx.warn("no --scale, --duration, --fps or --trim given: the animations pass through unchanged");
            });
      });
}
