// bake-skin: skinned meshes posed at one instant written as plain meshes, or baked to vertex animation.
#include <cstdio>

#include "libanim/ops/bake_skin.h"
#include "tools/common/tool.h"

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
      "  --frames         bake the whole animation every 1/--fps s: frame 0 becomes the mesh, frame\n"
      "                   k the morph target k, and a LINEAR weights channel added to --anim steps\n"
      "                   from one target to the next (for viewers without skinning); refused\n"
      "                   with the estimate past 2^22 frames, 2^31 vertex updates or 1 GiB written\n"
      "  --method dqs     dual-quaternion skinning: keeps volume at twisting joints (joint scale is\n"
      "                   blended linearly and applied first)\n"
      "  --draco          compress the baked meshes (KHR_draco_mesh_compression); a Draco input\n"
      "                   decodes either way\n"
      "Everything else (other meshes, materials, textures, the animations) passes through.",
      "bake-skin CesiumMan.glb --anim 0 --time 0.5 | anim-info",
      {{"animation", "--anim"}, {"time_s", "--time"}}};
  BakeSkinOptions options;
  bool frames = false, all_meshes = false, draco = false;
  DracoEncodeOptions draco_options;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, "animation name or index (default: the rest pose)");
        app.add_option("--time", options.time_s, "instant to bake in seconds (default: the animation's start)");
        app.add_flag("--frames", frames, "bake the whole --anim into morph-target vertex animation");
        app.add_option("--fps", options.fps, "frames per second for --frames, in (0, 1000]")->capture_default_str();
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
        return ctx.transform([&](Document& doc) { return bake_skin(doc, options); },
                             [&](const BakeSkinReport& report) {
                               for (const auto& b : report.baked)
                                 ctx.info("node " + std::to_string(b.node) + ": mesh " + std::to_string(b.source_mesh) +
                                          " baked, " + std::to_string(b.vertices) + " vertices");
                               if (options.mode == BakeMode::kFrames)
                                 ctx.info(std::to_string(report.frame_count) + " frames");
                             });
      });
}
