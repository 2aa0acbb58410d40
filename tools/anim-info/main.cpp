// anim-info: prints a JSON (or, with --text, a table) summary of a glTF file: skins, animations, scenes, meshes,
// materials, images, extensions and byte sizes.
#include "libanim/ops/info.h"
#include "tools/common/tool.h"

namespace {

// Every line of `text` indented by two spaces: a report as an element of the JSON array.
std::string indented(const std::string& text) {
  std::string out = "  ";
  for (const char c : text) out += c == '\n' ? std::string("\n  ") : std::string(1, c);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-info", "Summarise the skins, animations, scenes, meshes, materials and images of a glTF file.",
      "Prints JSON on stdout (or -o FILE): the input's name; skins with joint names, parents and\n"
      "bone lengths; animations with name, start, end and duration, cycle/action mode and weight\n"
      "(extras), the bytes of their keyframe data, and per track the node, path, interpolation and\n"
      "key count; scenes and their root nodes, node count and hierarchy depth; meshes with\n"
      "primitives, vertices, indices, morph targets and whether they are Draco-compressed;\n"
      "materials; images with type, bytes and (PNG, JPEG) width and height; texture count;\n"
      "extensionsUsed/Required; byte sizes of the JSON (re-serialised without whitespace), each\n"
      "buffer and all images. Several inputs print one JSON document, an array of their reports in\n"
      "input order (--json-lines: one compact report a line); --text heads each table with its\n"
      "input's name (==> NAME <==). Times are in seconds. The schema is docs/info.md; keys are only\n"
      "ever added.",
      "anim-retime --scale 2 samples/walker.gltf | anim-info --text"};
  bool text = false, json_lines = false;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        auto* table = app.add_flag("--text", text, "a short human-readable table instead of JSON");
        app.add_flag("--json-lines", json_lines, "each report as one line of compact JSON (JSON Lines)")
            ->excludes(table);
      },
      [&](tools::Context& ctx) {
        return ctx.report([&](const Document& doc) -> Result<std::string> {
          ANIM_TRY_ASSIGN(const Json summary, summarize(doc, ctx.input_name()));
          const bool several = ctx.one_of_several_reports();
          if (text) return (several ? "==> " + ctx.input_name() + " <==\n" : std::string()) + summary_text(summary);
          if (json_lines) return summary.dump() + "\n";
          return several ? indented(summary.dump(2)) : summary.dump(2) + "\n";
        });
      },
      tools::Output::kText,
      [&]() {
        // Several reports make one document: a JSON array, JSON Lines, or tables a blank line apart.
        if (json_lines) return tools::ReportJoin{};
        if (text) return tools::ReportJoin{"", "\n", ""};
        return tools::ReportJoin{"[\n", ",\n", "\n]\n"};
      });
}
