// bake-skin: skinned meshes posed at one instant written as plain meshes, or baked to vertex animation.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "libanim/core/limits.h"

#include "libanim/core/format.h"
#include "libanim/ops/bake_skin.h"
#include "libanim/track/frame_grid.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

namespace {

// --max-size: a number of bytes, or with a kB, MB or GB suffix (10^3, 10^6, 10^9; case ignored):
// "256MB", "1.5GB", "800000". Whole bytes, 1 to kMaxBakeBytes (the op checks the range too, but a
// value past it must not reach the size_t conversion).
anim::Result<std::size_t> parse_byte_size(const std::string& text) {
  std::string number = text, suffix;
  while (!number.empty() && std::isalpha(static_cast<unsigned char>(number.back()))) {
    suffix.insert(suffix.begin(), static_cast<char>(std::tolower(static_cast<unsigned char>(number.back()))));
    number.pop_back();
  }
  double scale = 0;
  for (const auto& [name, value] :
       {std::pair{"", 1.0}, std::pair{"b", 1.0}, std::pair{"kb", 1e3}, std::pair{"k", 1e3}, std::pair{"mb", 1e6},
        std::pair{"m", 1e6}, std::pair{"gb", 1e9}, std::pair{"g", 1e9}})
    if (suffix == name) scale = value;
  if (scale == 0)
    return anim::usage_error("--max-size takes bytes with an optional kB, MB or GB suffix, not '" + text + "'");
  ANIM_TRY_ASSIGN(const double value, anim::tools::parse_number(number, "--max-size"));
  const double bytes = std::floor(value * scale);
  if (!(bytes >= 1 && bytes <= static_cast<double>(anim::kMaxBakeBytes)))
    return anim::usage_error("--max-size must be 1 byte to " + std::to_string(anim::kMaxBakeBytes) +
                             " bytes (1 GiB, the most a bake may write), not '" + text + "'");
  return static_cast<std::size_t>(bytes);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "bake-skin",
      "Bake skinned meshes into static meshes (one pose) or into morph-target vertex animation.",
      "Poses the joints (the rest pose, or --anim A at --time T), skins every selected mesh with\n"
      "glTF's rule (joint matrix = inverse(mesh node global) * joint global * inverse bind matrix,\n"
      "all of JOINTS_0/1 and WEIGHTS_0/1, weights normalised, morph targets applied first) and\n"
      "writes the result as a plain mesh: POSITION, NORMAL and TANGENT transformed (normals and\n"
      "tangents renormalised, tangent w kept), JOINTS/WEIGHTS and the skin removed. The node keeps\n"
      "its transform, so the mesh renders where the skinned mesh rendered at that instant. A mesh\n"
      "shared by several skinned nodes is baked once per node. A mesh with morph targets and no\n"
      "skin is baked by its weights at that instant (base + sum of weight x target); --frames keeps\n"
      "it as it is (its weights animation already is vertex animation), with a warning.\n"
      "  --time T         outside the animation's keys: clamped, with a warning\n"
      "  --frames         bake the animation every 1/--fps s (from --from to --to, default all of it):\n"
      "                   the first frame becomes the mesh, every later frame that differs from it a\n"
      "                   morph target named in extras.targetNames (\"frame_0012_0.400s\", the names\n"
      "                   Blender and three.js show), and a LINEAR weights channel added to --anim\n"
      "                   steps from one target to the next (all zeros at a frame equal to the\n"
      "                   first), for viewers without skinning; --no-normals writes positions only.\n"
      "                   Refused with the estimate past --max-size (default 256MB), 2^22 frames or\n"
      "                   2^31 vertex updates. Progress is shown when stderr is a terminal.\n"
      "  --method dqs     dual-quaternion skinning: keeps volume at twisting joints (joint scale is\n"
      "                   blended linearly and applied first)\n"
      "  --draco          compress the baked meshes (KHR_draco_mesh_compression); a Draco input\n"
      "                   decodes either way\n"
      "Everything else (other meshes, materials, textures, the animations) passes through.",
      "bake-skin samples/walker.gltf --anim Walk --time 0.5 | anim-info",
      {{"animation", "--anim"},
       {"time_s", "--time"},
       {"from_s", "--from"},
       {"to_s", "--to"},
       {"max_size_bytes", "--max-size"}}};
  BakeSkinOptions options;
  bool frames = false, all_meshes = false, draco = false;
  std::string max_size = "256MB";
  DracoEncodeOptions draco_options;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation,
                       std::string("animation name or index (") + tools::kAnimDefaultRest + ")");
        app.add_option("--time", options.time_s, "instant to bake in seconds (default: the animation's start)");
        app.add_flag("--frames", frames, "bake the whole --anim into morph-target vertex animation");
        app.add_option("--fps", options.fps, "frames per second for --frames, in (0, 1000]")->capture_default_str();
        app.add_option("--from", options.from_s, "--frames: first instant in seconds (default: the animation's start)");
        app.add_option("--to", options.to_s, "--frames: last instant in seconds, after --from (default: its end)");
        app.add_flag("--no-normals", options.no_normals, "--frames: morph targets of positions only");
        app.add_option("--max-size", max_size,
                       "--frames: most bytes to write, with an optional kB, MB or GB suffix, at most 1 GiB")
            ->type_name("SIZE")
            ->capture_default_str();
        tools::add_choice(app, "--method", options.method,
                          {{"lbs", SkinMethod::kLinear}, {"dqs", SkinMethod::kDualQuaternion}},
                          "lbs (linear blend) or dqs (dual quaternion)");
        auto* mesh = app.add_option("--mesh", options.mesh, "bake only the skinned mesh of this name");
        app.add_flag("--all-meshes", all_meshes, "bake every skinned mesh (the default)")->excludes(mesh);
        app.add_flag("--draco", draco, "compress the baked meshes with Draco");
        app.add_option("--draco-position-bits", draco_options.position_bits,
                       "POSITION quantisation, 0 (lossless) or 1..30")
            ->capture_default_str();
        app.add_option("--draco-normal-bits", draco_options.normal_bits, "NORMAL quantisation, 0 or 1..30")
            ->capture_default_str();
        app.add_option("--draco-texcoord-bits", draco_options.texcoord_bits, "TEXCOORD quantisation, 0 or 1..30")
            ->capture_default_str();
        app.add_option("--draco-generic-bits", draco_options.generic_bits, "other attributes' quantisation, 0 or 1..30")
            ->capture_default_str();
        app.add_option("--draco-speed", draco_options.speed, "0 (smallest) .. 10 (fastest)")->capture_default_str();
        app.add_option("--threads", options.threads, "worker threads, 0 = one per core, at most 256")
            ->capture_default_str();
      },
      [&](tools::Context& ctx) -> Result<void> {
        options.mode = frames ? BakeMode::kFrames : BakeMode::kInstant;
        if (draco) options.draco = draco_options;
        ANIM_TRY_ASSIGN(options.max_size_bytes, parse_byte_size(max_size));
        options.progress = ctx.progress("baking frames");
        return ctx.transform(
            [&](Document& doc) { return bake_skin(doc, options); },
            [&](const BakeSkinReport& report) {
              // The op names the animation as the input did (--frames and --time take the only one).
              const std::string source = report.animation < 0
                                             ? std::string("the rest pose")
                                             : tools::animation_named(report.animation_label, report.animation);
              if (options.animation.empty() && report.animation >= 0) ctx.info(tools::only_animation_taken(source));
              if (options.mode == BakeMode::kFrames)
                ctx.info("baked " + source + " into morph targets: " + std::to_string(report.frame_count) +
                         " frames at " + format_quantity(options.fps) + " fps");
              else
                ctx.info("baked " + source +
                         (report.animation < 0 ? std::string() : " at " + format_seconds(report.time_s)));
              for (const auto& b : report.baked)
                ctx.info("node " + std::to_string(b.node) + ": mesh " + std::to_string(b.source_mesh) + " baked, " +
                         std::to_string(b.vertices) + " vertices" +
                         (options.mode == BakeMode::kFrames ? ", " + std::to_string(b.targets) + " morph targets"
                                                            : std::string()));
            });
      });
}
