// anim-preview: PNG pictures of a glTF animation: a contact sheet of poses, or one onion-skin strip.
#include "libanim/gltf/node_names.h"
#include "libanim/ops/preview.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

namespace {

// "WxH" in whole pixels (the bounds are the op's).
anim::Result<std::pair<int, int>> parse_size(const std::string& text) {
  const auto x = text.find('x');
  const std::string w = text.substr(0, x), h = x == std::string::npos ? std::string() : text.substr(x + 1);
  if (x == std::string::npos || !anim::tools::is_decimal(w, true) || !anim::tools::is_decimal(h, true) ||
      w.size() > 6 || h.size() > 6)
    return anim::usage_error("--size takes WxH in pixels (for example 256x256), not '" + text + "'");
  return std::pair<int, int>(std::stoi(w), std::stoi(h));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace anim;
  static const std::string description =
      std::string(
          "Draws poses of one animation and writes a PNG (-o FILE.png, or stdout when it is not a\n"
          "terminal). A contact sheet: one cell per pose, --columns to a row, each labelled with its\n"
          "time; or, with --strip, every pose in one image, side by side along the motion and\n"
          "fading from light (first) to dark (last), onion-skin style; or, with --apng, an animated\n"
          "PNG (APNG: browsers and most viewers play it; others show its first frame) at --fps.\n"
          "Poses: --frames N evenly spaced over the animation, first and last instants included\n"
          "(default 8), or --times T1,T2,... in seconds (outside the animation: its nearest end, with\n"
          "a warning).\n--anim: ") +
      tools::kAnimDefaultOnly +
      ";\na file without animations draws its rest pose (its static meshes too).\n"
      "--skeleton: joints as dots (roots green squares, end joints blue), bones as orange lines, on\n"
      "a ground grid; --mesh: the skinned and morphed meshes, flat-shaded in each primitive's base\n"
      "colour (material factor and COLOR_0; textures are not drawn), depth-tested; --both\n"
      "(default): the skeleton over the meshes. A mesh that encloses the rest (a sky box) is left\n"
      "out (said with -v); --hide and --only choose the rest.\n"
      "One orthographic camera frames every pose of the sheet (glTF's +Y up) on what is drawn, so\n"
      "cells compare.\n"
      "--size WxH: each cell (the whole image with --strip), each side 16..4096 pixels, and a\n"
      "sheet of at most 33554432 pixels (32 Mi) in all. Same input and options, same bytes.";
  static const tools::ToolInfo info{
      "anim-preview",
      "Draw poses of a glTF animation as a PNG contact sheet or strip.",
      description.c_str(),
      "anim-retime --scale 2 samples/walker.gltf | anim-preview --anim Walk --frames 6 -o walk.png",
      {{"animation", "--anim"},
       {"times_s", "--times"},
       {"from_s", "--from"},
       {"to_s", "--to"},
       {"view_direction", "--view"},
       {"width", "--size"},
       {"height", "--size"}}};
  PreviewOptions options;
  std::vector<std::string> times;
  std::string view = "three-quarter", size;
  bool skeleton = false, mesh = false, both = false, strip = false, apng = false;
  CLI::Option* fps = nullptr;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, "animation name or index");
        app.add_option("--frames", options.frames, "N poses evenly spaced over the animation (1..1024; default 8)");
        app.add_option("--times", times, "T1,T2,...: the poses at these instants, in seconds")
            ->delimiter(',')
            ->allow_extra_args(false);
        app.add_option("--from", options.from_s,
                       "--frames (or --apng's --fps): first instant in seconds (default: the animation's start)");
        app.add_option("--to", options.to_s,
                       "--frames (or --apng's --fps): last instant in seconds, after --from (default: its end)");
        app.add_option("--view", view, "front, side, top, three-quarter or X,Y,Z (towards the camera)")
            ->capture_default_str();
        app.add_option("--size", size,
                       "WxH of a cell (of the image with --strip), 16..4096 each; default 256x256, "
                       "1024x256 with --strip");
        app.add_option("--columns", options.columns, "cells per row of the sheet (1..1024)")->capture_default_str();
        app.add_option("--hide", options.hide,
                       "NODE|GLOB: leave out these nodes, their meshes and joints, and their descendants "
                       "(a name, a glob or a node index; repeatable)")
            ->allow_extra_args(false);
        app.add_option("--only", options.only,
                       "NODE|GLOB: draw only these nodes and their descendants (repeatable); a mesh it "
                       "names is drawn even when it encloses the rest")
            ->allow_extra_args(false);
        CLI::Option* s = app.add_flag("--skeleton", skeleton, "draw joints and bones only");
        CLI::Option* m = app.add_flag("--mesh", mesh, "draw the meshes only");
        CLI::Option* b = app.add_flag("--both", both, "the skeleton over the meshes (the default)");
        s->excludes(m)->excludes(b);
        m->excludes(b);
        CLI::Option* st = app.add_flag("--strip", strip, "every pose in one onion-skin image instead of a sheet");
        app.add_flag("--apng", apng, "an animated PNG (one --size frame per pose, looping) instead of a sheet")
            ->excludes(st);
        fps = app.add_option("--fps", options.fps,
                             "--apng: frames per second (0.1..100); without --frames or --times, "
                             "the animation sampled at this rate")
                  ->capture_default_str();
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (fps->count() > 0 && !apng) return usage_error("--fps needs --apng: a sheet or a strip has no frame rate");
        options.draw = skeleton ? PreviewDraw::kSkeleton : mesh ? PreviewDraw::kMesh : PreviewDraw::kBoth;
        options.layout = strip ? PreviewLayout::kStrip : apng ? PreviewLayout::kAnimated : PreviewLayout::kSheet;
        if (strip) options.width = 1024;
        if (!size.empty()) {
          ANIM_TRY_ASSIGN(const auto wh, parse_size(size));
          options.width = wh.first;
          options.height = wh.second;
        }
        options.times_s.clear();  // a batch worker runs this once per input
        for (const std::string& t : times) {
          ANIM_TRY_ASSIGN(const double v, tools::parse_number(t, "--times"));
          options.times_s.push_back(v);
        }
        static const std::pair<const char*, render::ViewKind> kViews[] = {
            {"front", render::ViewKind::kFront},
            {"side", render::ViewKind::kSide},
            {"top", render::ViewKind::kTop},
            {"three-quarter", render::ViewKind::kThreeQuarter}};
        bool named = false;
        for (const auto& [name, kind] : kViews)
          if (view == name) options.view = kind, named = true;
        if (!named) {
          auto direction = tools::parse_vec3(view, "--view");
          if (!direction)
            return usage_error("--view must be front, side, top, three-quarter or X,Y,Z, not '" + view + "'");
          options.view_direction = *direction;
        }
        options.progress = ctx.progress("drawing poses");
        return ctx.image([&](const Document& doc) -> Result<Bytes> {
          ANIM_TRY_ASSIGN(PreviewReport report, preview(doc, options));
          for (const Warning& w : report.warnings) ctx.warn(w);
          if (report.turned)
            ctx.info(
                "the strip is seen from the other side of --view (turned about +Y) so that its poses run left "
                "to right");
          for (const std::string& note : report.notes) ctx.info(note);
          for (const int node : report.left_out)
            ctx.info("left out " + node_label(doc, node) +
                     ": its mesh encloses the rest of the scene (a sky box; --only names it to draw it)");
          ctx.info(
              "drew " + std::to_string(std::max<std::size_t>(1, report.times_s.size())) + " poses of " +
              (report.animation >= 0 ? tools::animation_named(doc, report.animation) : std::string("the rest pose")) +
              " in a " + std::to_string(report.image.width) + "x" + std::to_string(report.image.height) + " image");
          return std::move(report.png);
        });
      },
      tools::Output::kPng);
}
