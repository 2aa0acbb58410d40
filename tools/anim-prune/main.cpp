// anim-prune: keep, drop and rename animations, rename nodes, drop skins and what nothing uses.
#include "libanim/ops/prune.h"
#include "tools/common/tool.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-prune", "Keep, drop or rename animations and nodes; drop skins and what nothing uses.",
      "--keep-anim GLOB keeps only the animations whose name matches (repeatable), then --drop-anim\n"
      "GLOB drops matching ones; a GLOB is a name, a shell glob ('Run*') or an index when no animation\n"
      "has that name. --rename-anim OLD=NEW and --rename-node OLD=NEW (repeatable, split at the first\n"
      "'=') change names only; OLD is a name or an index, resolved in the input; NEW may not be the\n"
      "name of another animation that stays. Everything that pointed at a node still does.\n"
      "--drop-skins removes every skin, the nodes' skin, the JOINTS_n/WEIGHTS_n attributes, and the\n"
      "channels of nodes with nothing visible at or under them (no mesh, camera or extension): after\n"
      "bake-skin --frames those are the former joints, whose channels move nothing any more. An\n"
      "animation left with no channel is removed (with a warning).\n"
      "--drop-unused removes nodes nothing references (a channel, a skin) that no scene shows or that\n"
      "hold nothing (no mesh, camera, extension or kept child), then skins, meshes, materials,\n"
      "textures, samplers, images, accessors and bufferViews nothing uses. Indices are renumbered\n"
      "everywhere, known extensions included; a file whose extensions might hold an index of a removed\n"
      "kind is refused (exit 4). -v names what was removed and renamed.",
      "bake-skin --frames --anim Walk samples/walker.gltf | anim-prune --drop-skins --drop-unused -o walker-baked.glb"};
  PruneOptions options;
  std::vector<std::string> anim_renames, node_renames;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--keep-anim", options.keep_anim, "GLOB: keep only matching animations (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--drop-anim", options.drop_anim, "GLOB: drop matching animations (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--rename-anim", anim_renames, "OLD=NEW: rename an animation (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--rename-node", node_renames, "OLD=NEW: rename a node (repeatable)")->allow_extra_args(false);
        app.add_flag("--drop-skins", options.drop_skins, "remove skins, skin attributes and the joints' channels");
        app.add_flag("--drop-unused", options.drop_unused, "remove nodes, meshes, materials, images... nothing uses");
      },
      [&](tools::Context& ctx) -> Result<void> {
        const auto split = [](const std::vector<std::string>& texts, const char* flag,
                              std::vector<NameChange>& out) -> Result<void> {
          for (const std::string& text : texts) {
            ANIM_TRY_ASSIGN(const auto rename, tools::parse_rename(text, flag));
            out.push_back({rename.first, rename.second});
          }
          return {};
        };
        options.rename_anim.clear();  // a batch worker runs this once per input
        options.rename_node.clear();
        ANIM_TRY(split(anim_renames, "--rename-anim", options.rename_anim));
        ANIM_TRY(split(node_renames, "--rename-node", options.rename_node));
        return ctx.transform([&](Document& doc) { return prune(doc, options); },
                             [&](const PruneReport& r) {
                               for (const std::string& line : r.changes) ctx.info(line);
                               const std::pair<const char*, std::size_t> counts[] = {
                                   {"animations", r.animations},
                                   {"channels", r.channels},
                                   {"nodes", r.nodes},
                                   {"skins", r.skins},
                                   {"meshes", r.meshes},
                                   {"materials", r.materials},
                                   {"textures", r.textures},
                                   {"samplers", r.samplers},
                                   {"images", r.images},
                                   {"accessors", r.accessors},
                                   {"bufferViews", r.buffer_views},
                                   {"JOINTS_n/WEIGHTS_n attributes", r.attributes}};
                               for (const auto& [what, n] : counts)
                                 if (n != 0) ctx.info("removed " + std::to_string(n) + " " + what);
                             });
      });
}
