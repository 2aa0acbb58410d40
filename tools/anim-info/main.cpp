// anim-info: prints a JSON (or, with --text, a table) summary of a glTF file's skins, animations and meshes.
#include "libanim/ops/info.h"
#include "tools/common/tool.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-info", "Summarise the skins, animations and meshes of a glTF file.",
      "Prints JSON on stdout (or -o FILE): skins with joint names, parents and bone lengths;\n"
      "animations with name, start, end and duration, and per track the node, path,\n"
      "interpolation and key count; meshes and whether they are Draco-compressed.\n"
      "Times are in seconds.",
      "anim-retime --scale 2 in.glb | anim-info --text"};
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
