// anim-root: move the hips' travel onto a root node (root motion), remove it, or bake it back.
#include "libanim/ops/root_motion.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-root",
      "Move the hips' travel onto a root node (root motion), remove it, or bake it back.",
      "--extract moves the hips' travel over the ground (--axes xz, the default: the up-down bobbing\n"
      "stays on the hips; xyz: all of it) and, with --yaw, their turning about the up axis onto a root\n"
      "node: the hips' parent when it is a skin joint, --root NODE when that is the hips' parent, else a\n"
      "node the tool creates (named --root, default 'root') as the hips' new parent, which becomes the\n"
      "skins' skeleton root. Every joint's world pose is unchanged at every key.\n"
      "--in-place removes the same travel instead (a treadmill clip), the first frame's position kept.\n"
      "--bake folds a root's motion back into the hips (the inverse of --extract) and leaves the root\n"
      "still at its rest transform.\n"
      "The hips are the node with a translation channel nearest a scene root (--hips NODE to name\n"
      "them). Each animation (--anim; with --anim left out: every animation) is sampled at the union of\n"
      "its root and hips keys and written as LINEAR keys there; rotations change only with --yaw or a\n"
      "rotating root, and get slerp samples where keys turn more than 34 degrees. A cycle stays a cycle:\n"
      "the root's track is the travel per cycle. -v and --report FILE.json give each animation's\n"
      "distance travelled, average speed and turn rate, and the root node used or created.",
      "anim-root --extract -v samples/walker_take.gltf | anim-info --text",
      {{"animation", "--anim"}}};
  RootOptions options;
  bool extract = false, in_place = false, bake = false, yaw = false;
  std::string report_file;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, std::string("animation name or index; ") + tools::kAnimDefaultAll);
        app.add_flag("--extract", extract, "move the hips' travel onto the root node");
        app.add_flag("--in-place", in_place, "remove the hips' travel (first frame's position kept)");
        app.add_flag("--bake", bake, "fold the root's motion back into the hips");
        app.add_option("--root", options.root,
                       "the root node: an existing parent of the hips, or the name of a new one");
        app.add_option("--hips", options.hips, "the hips node (name or index; default: found from the channels)");
        tools::add_choice(app, "--axes", options.axes, {{"xz", GroundAxes::kGround}, {"xyz", GroundAxes::kAll}},
                          "xz (over the ground) | xyz (every axis): the travel moved");
        app.add_flag("--yaw", yaw, "move the turning about the up axis too");
        app.add_option("--report", report_file, "write the figures as JSON to FILE (- for stderr)");
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (static_cast<int>(extract) + static_cast<int>(in_place) + static_cast<int>(bake) != 1)
          return usage_error("give exactly one of --extract, --in-place and --bake");
        options.mode = extract ? RootMode::kExtract : in_place ? RootMode::kInPlace : RootMode::kBake;
        options.yaw = yaw ? GroundYaw::kYes : GroundYaw::kNo;
        return ctx.transform([&](Document& doc) { return root_motion(doc, options); },
                             [&](const RootReport& report) -> Result<void> {
                               if (report.root >= 0)
                                 ctx.info(std::string(report.created ? "created" : "root") + " node '" +
                                          report.root_name + "' (#" + std::to_string(report.root) + ") above '" +
                                          report.hips_name + "'");
                               for (const RootReport::Entry& entry : report.animations)
                                 ctx.info(root_report_line(entry));
                               if (!report_file.empty())
                                 ANIM_TRY(tools::write_option_file(report_file, root_report_json(report)));
                               return {};
                             });
      });
}
