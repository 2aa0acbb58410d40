// anim-import: a motion-capture file (BVH) into glTF: the skeleton as nodes, the motion as one animation.
#include <filesystem>

#include "libanim/core/format.h"
#include "libanim/ops/import.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-import",
      "Import a motion-capture file (BVH) as a glTF skeleton and animation.",
      "Reads BVH (Biovision Hierarchy) with the project's own reader: ROOT, JOINT and End Site (a leaf\n"
      "node named <joint>_end, so the last bone has a length), every channel order, position channels\n"
      "on any joint, several ROOTs; tabs, CRLF and exponents. Writes one node per joint and one\n"
      "animation (named after the file, or --name) with a rotation track per joint with rotation\n"
      "channels (composed in the file's channel order) and a translation track per joint with position\n"
      "channels (OFFSET + the channels, as three.js's BVHLoader plays it), LINEAR keys at the file's\n"
      "frame times, or resampled with --fps.\n"
      "Units: glTF is in metres. --scale K multiplies every length; without it, a skeleton taller than\n"
      "10 units is taken as centimetres (scale 0.01) with a warning, and --scale 1 keeps the file's units.\n"
      "FBX is not read yet (exit 4).",
      "anim-import samples/mocap.bvh | anim-retime --fps 24 -o mocap.glb",
      {},
      "BVH"};
  ImportOptions options;
  tools::PlayOptions play;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--name", options.name,
                       "name of the animation (default: the input's file name, without extension)");
        app.add_option("--fps", options.fps, "resample the keys onto N frames per second (default: the file's frames)");
        app.add_option("--scale", options.scale,
                       "multiply every length by K (default: 1, or 0.01 for a skeleton taller than 10 units)");
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, PlayMode::kAction));
        if (ctx.io().input != "-") options.source_name = std::filesystem::path(ctx.io().input).stem().string();
        return ctx.create([&](const Bytes& bytes, Document& doc) { return import_motion(doc, bytes, options); },
                          [&](const ImportReport& r) {
                            ctx.info("imported " + r.format + ": " + std::to_string(r.joints) + " joints, " +
                                     std::to_string(r.frames) + " frames of " + format_seconds(r.frame_time_s) + ", " +
                                     std::to_string(r.keys) + " keys per track; " + format_number(r.height) +
                                     " units tall, scale " + format_number(r.scale));
                          });
      });
}
