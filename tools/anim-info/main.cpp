// anim-info: prints a JSON (or, with --text, a table) summary of a glTF file: skins, animations, scenes, meshes,
// materials, images, extensions and byte sizes.
#include "libanim/ops/info.h"
#include "tools/common/tool.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-info", "Summarise the skins, animations, scenes, meshes, materials and images of a glTF file.",
      "Prints JSON on stdout (or -o FILE): skins with joint names, parents and bone lengths;\n"
      "animations with name, start, end and duration, cycle/action mode and weight (extras),\n"
      "and per track the node, path, interpolation and key count; scenes and their root nodes,\n"
      "node count and hierarchy depth; meshes with primitives, vertices, indices, morph targets\n"
      "and whether they are Draco-compressed; materials; images with type, bytes and (PNG,\n"
      "JPEG) width and height; texture count; extensionsUsed/Required; byte sizes of the JSON\n"
      "(re-serialised without whitespace), each buffer and all images.\n"
      "Times are in seconds. The schema is in libanim/ops/info.h; keys are only ever added.",
      "anim-retime --scale 2 walker.glb | anim-info --text"};
  bool text = false;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) { app.add_flag("--text", text, "a short human-readable table instead of JSON"); },
      [&](tools::Context& ctx) {
        return ctx.report([&](const Document& doc) -> Result<std::string> {
          ANIM_TRY_ASSIGN(const Json summary, summarize(doc));
          return text ? summary_text(summary) : summary.dump(2) + "\n";
        });
      },
      tools::Output::kText);
}
