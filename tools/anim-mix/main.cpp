// anim-mix: play layered cycles and actions with weights and fades, and bake the result into one animation.
#include "libanim/ops/mix.h"
#include "tools/common/json_file.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-mix",
      "Bake layered cycles and actions, with weights and fades, into one new animation.",
      "Each --layer plays an animation of the file on a shared timeline from 0 to --duration:\n"
      "  NAME[:cycle|action][,weight=W][,start=S][,end=S][,fade-in=S][,fade-out=S][,speed=K]\n"
      "      [,joints=GLOB][,additive]\n"
      "A cycle loops (period: its last key time) from start until end (default: forever); an\n"
      "action plays once from start and is then switched off. fade-in ramps the layer's weight\n"
      "linearly from 0 at start; fade-out ramps it to 0 at the moment it switches off. Mode and\n"
      "weight default to the animation's extras.anim_tools (see track tools), else cycle with\n"
      "weight 1; an action without a weight gets 4, so that it shows over the cycles (the paper).\n"
      "On each joint the layers that animate it are averaged with their weights (rotations with\n"
      "hemisphere alignment, normalised); below a total weight of 1 the result blends toward the\n"
      "rest pose; a joint no layer moves keeps its rest pose. joints=GLOB limits a layer to some\n"
      "joints; additive layers add their values as offsets after the average. The same layers can\n"
      "come from --spec FILE.json: {\"name\", \"duration\", \"fps\", \"layers\": [{\"animation\",\n"
      "\"mode\", \"weight\", \"start\", \"end\", \"fade_in\", \"fade_out\", \"speed\", \"joints\",\n"
      "\"additive\"}]}. The result has keys every 1/fps s and a pair of keys at each instant a layer\n"
      "jumps (switching on or off without a fade, a loop that does not close, a STEP key), so sharp\n"
      "changes stay sharp; it is appended as animation --name and marked as --mode. Keys are counted\n"
      "first: more than 4194304 per track or 67108864 in all is refused with the estimate (exit 2, or 4\n"
      "when a clip loops so fast that even one second of it is too many).",
      "anim-mix --layer Walk:cycle --layer Wave:action,start=0.5,fade-in=0.2,fade-out=0.3 --duration 3 "
      "samples/walker.gltf | bake-skin --anim mix --time 1",
      {{"layers", "--layer"}, {"duration_s", "--duration"}}};
  std::vector<std::string> layer_texts;
  std::string spec_file;
  MixSpec spec;
  std::optional<double> duration;
  std::optional<double> fps;
  std::optional<std::string> name;
  tools::PlayOptions play;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--layer", layer_texts, "a layer, as above (repeatable)")->allow_extra_args(false);
        app.add_option("--spec", spec_file, "the layers (and duration, fps, name) as a JSON file");
        app.add_option("--duration", duration, "length of the baked animation in seconds (> 0)");
        app.add_option("--fps", fps, "keys per second of the result (default 30)");
        app.add_option("--name", name, "name of the new animation (default: mix)");
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        spec.layers.clear();  // a batch worker runs this once per input
        if (!spec_file.empty()) {
          ANIM_TRY_ASSIGN(const Json json, tools::read_json_file(spec_file, "--spec"));
          auto parsed = parse_mix_spec(json);
          if (!parsed) return tools::option_file_error("--spec", spec_file, parsed.error());
          spec = std::move(*parsed);
        }
        for (const std::string& text : layer_texts) {
          ANIM_TRY_ASSIGN(LayerSpec layer, tools::parse_layer_spec(text));
          spec.layers.push_back(std::move(layer));
        }
        if (duration) spec.duration_s = *duration;
        if (fps) spec.fps = *fps;
        if (name) spec.name = *name;
        if (spec.duration_s == 0 && !duration) return usage_error("--duration is required (or \"duration\" in --spec)");
        ANIM_TRY_ASSIGN(const PlayInfo play_info, tools::play_info_from(play, PlayMode::kAction));
        std::string written;  // -v: the new animation
        return ctx.transform(
            [&](Document& doc) -> Result<MixReport> {
              ANIM_TRY_ASSIGN(MixReport report, mix(doc, spec, play_info));
              written = tools::animation_named(doc, report.animation);
              return report;
            },
            [&](const MixReport& report) {
              ctx.info("baked " + written + " from " + std::to_string(spec.layers.size()) +
                       (spec.layers.size() == 1 ? " layer: " : " layers: ") + format_seconds(spec.duration_s) + ", " +
                       std::to_string(report.keys) + " keys per track" +
                       (report.added_rotation_keys ? " (" + std::to_string(report.added_rotation_keys) +
                                                         " rotation keys added, at most 34 degrees apart)"
                                                   : std::string()));
            });
      });
}
