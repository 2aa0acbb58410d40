// anim-offset: shift glTF animations, or the tracks of some joints, in time.
#include "libanim/ops/offset.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-offset",
      "Shift glTF animations, or some joints' tracks, in time.",
      "--by S shifts every track of the animation named by --anim (with --anim left out: every\n"
      "animation) by S seconds.\n"
      "--offset JOINT=S (repeatable) shifts only the tracks of the joints whose node name matches\n"
      "JOINT, a name or a glob such as 'Arm_*', or a node index when no node has that name (the\n"
      "first matching --offset wins), on top of --by:\n"
      "the per-track time offsets that make, for example, a wave ripple down a tail.\n"
      "Before its first key and after its last a track holds its first and last values (the\n"
      "glTF rule), so a joint shifted later keeps its first pose until its keys begin.\n"
      "Key times cannot become negative: trim first (anim-retime --trim) to shift earlier; nor leave\n"
      "float range, nor become so large that keys merge.",
      "anim-offset --offset 'UpperArm_*=0.1' --offset 'Hand_*=0.2' samples/walker.gltf | anim-info --text",
      {{"animation", "--anim"}, {"by_s", "--by"}, {"joints", "--offset"}}};
  OffsetOptions options;
  std::vector<std::string> offsets;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, std::string("animation name or index; ") + tools::kAnimDefaultAll);
        app.add_option("--by", options.by_s, "shift of the whole animation in seconds (may be negative)")
            ->capture_default_str();
        app.add_option("--offset", offsets, "JOINT=S: shift the tracks of matching joints by S seconds (repeatable)")
            ->allow_extra_args(false);
      },
      [&](tools::Context& ctx) -> Result<void> {
        options.joints.clear();  // a batch worker runs this once per input
        for (const std::string& text : offsets) {
          ANIM_TRY_ASSIGN(const auto joint, tools::parse_joint_seconds(text, "--offset"));
          options.joints.push_back({joint.joint, joint.seconds});
        }
        // -v: every edited animation's key span before and after (they are edited in place).
        std::vector<std::string> lines;
        return ctx.transform(
            [&](Document& doc) -> Result<OffsetReport> {
              const auto before = ctx.verbose() ? tools::key_spans(doc) : std::vector<std::optional<tools::KeySpan>>();
              ANIM_TRY_ASSIGN(OffsetReport report, offset(doc, options));
              const auto after = ctx.verbose() ? tools::key_spans(doc) : std::vector<std::optional<tools::KeySpan>>();
              if (!ctx.verbose()) return report;
              ANIM_TRY_ASSIGN(const std::vector<int> edited, select_animations(doc, options.animation));
              for (const int index : edited) {
                const auto i = static_cast<std::size_t>(index);
                if (i >= before.size() || i >= after.size() || !before[i] || !after[i]) continue;
                lines.push_back("shifted " + tools::animation_named(doc, index) + ": " + tools::span_text(*before[i]) +
                                " -> " + tools::span_text(*after[i]));
              }
              return report;
            },
            [&](const OffsetReport&) {
              for (const std::string& line : lines) ctx.info(line);
            });
      });
}
