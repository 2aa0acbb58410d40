// anim-import: a motion-capture file (BVH) or a scene (FBX, Collada) into glTF: the skeleton as nodes,
// the motion as animations, a scene's skinned meshes and materials.
#include <filesystem>

#include "libanim/core/format.h"
#include "libanim/import/assimp_scene.h"
#include "libanim/ops/import.h"
#include "tools/common/play_options.h"
#include "tools/common/tool.h"
#include "tools/common/uri_reader.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-import",
      "Import a motion-capture file (BVH) or an FBX/Collada scene as a glTF skeleton and animations.",
      "Reads BVH (Biovision Hierarchy) with the project's own reader: ROOT, JOINT and End Site (a leaf\n"
      "node named <joint>_end, so the last bone has a length), every channel order, position channels\n"
      "on any joint, several ROOTs; tabs, CRLF and exponents. Writes one node per joint and one\n"
      "animation (named after the file, or --name) with a rotation track per joint with rotation\n"
      "channels (composed in the file's channel order) and a translation track per joint with position\n"
      "channels (OFFSET + the channels, as three.js's BVHLoader plays it), LINEAR keys at the file's\n"
      "frame times, or resampled with --fps.\n"
      "Units: glTF is in metres. --scale K multiplies every length; without it, a skeleton taller than\n"
      "10 units is taken, with a warning, in the unit that makes it a person's height: CMU's (1/0.45 in)\n"
      "up to 45 units, inches up to 107, centimetres up to 538, else millimetres; --scale 1 keeps the\n"
      "file's units.\n"
      "FBX (binary or ASCII) and Collada are read with assimp: every node, every animation stack as one\n"
      "animation (its name kept), skinned meshes (JOINTS_0/WEIGHTS_0, the 4 largest weights normalised,\n"
      "NORMAL, TEXCOORD_0, inverse bind matrices), base colours and base-colour textures (embedded ones,\n"
      "and files inside the input's folder); pivot helper nodes folded into their joints; the file's\n"
      "unit and axes converted to metres, +Y up, front +Z; --scale K multiplies every length on top.",
      "anim-import samples/mocap.bvh | anim-retime --fps 24 -o mocap.glb",
      {},
      "BVH, FBX or Collada"};
  ImportOptions options;
  tools::PlayOptions play;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--name", options.name,
                       "name of the animation (default: the input's file name, without extension)");
        app.add_option("--fps", options.fps, "resample the keys onto N frames per second (default: the file's frames)");
        app.add_option(
            "--scale", options.scale,
            "multiply every length by K (default: 1, or a guessed unit for a skeleton taller than 10 units)");
        tools::add_play_options(app, play, PlayMode::kAction);
      },
      [&](tools::Context& ctx) -> Result<void> {
        ANIM_TRY_ASSIGN(options.play, tools::play_info_from(play, PlayMode::kAction));
        if (ctx.io().input != "-") options.source_name = std::filesystem::path(ctx.io().input).stem().string();
        options.read_scene = read_assimp_scene;
        const std::string folder =
            ctx.io().input != "-" ? std::filesystem::path(ctx.io().input).parent_path().string() : ctx.io().base_dir;
        options.read_uri = tools::make_uri_reader({folder, ctx.io().allowed_uri_roots});
        return ctx.create([&](const Bytes& bytes, Document& doc) { return import_motion(doc, bytes, options); },
                          [&](const ImportReport& r) {
                            if (r.format != "BVH") {
                              ctx.info("imported " + r.format + ": " + std::to_string(r.joints) + " nodes, " +
                                       std::to_string(r.meshes) + " meshes (" + std::to_string(r.skins) +
                                       " skinned), " + std::to_string(r.animations) + " animations, up to " +
                                       std::to_string(r.keys) + " keys per track");
                              return;
                            }
                            ctx.info("imported " + r.format + ": " + std::to_string(r.joints) + " joints, " +
                                     std::to_string(r.frames) + " frames of " + format_seconds(r.frame_time_s) + ", " +
                                     std::to_string(r.keys) + " keys per track; " + format_number(r.height) +
                                     " units tall, scale " + format_number(r.scale));
                          });
      });
}
