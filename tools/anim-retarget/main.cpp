// anim-retarget: animations made for another skeleton, put on this character.
#include <optional>
#include <string>
#include <vector>

#include "libanim/ops/retarget.h"
#include "tools/common/flag_values.h"
#include "tools/common/json_file.h"
#include "tools/common/tool.h"

namespace {

using namespace anim;

// "bind", "nodes" or "ANIM@SECONDS".
Result<RestChoice> parse_rest(const std::string& text, const std::string& option) {
  if (text == "bind") return RestChoice{RestKind::kBind, {}, 0};
  if (text == "nodes") return RestChoice{RestKind::kNodes, {}, 0};
  const std::size_t at = text.rfind('@');
  if (at == std::string::npos || at == 0)
    return usage_error(option + " " + text + ": give bind, nodes or ANIM@SECONDS (a pose of one of the file's clips)");
  ANIM_TRY_ASSIGN(const double seconds, tools::parse_number(text.substr(at + 1), option));
  return RestChoice{RestKind::kClip, text.substr(0, at), seconds};
}

// "+x", "-z", "x" (= +x), ...: the axis a rig faces.
Result<glm::vec3> parse_axis(const std::string& text, const std::string& option) {
  std::string t = text;
  float sign = 1.0f;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1.0f : 1.0f;
    t = t.substr(1);
  }
  if (t == "x") return glm::vec3(sign, 0.0f, 0.0f);
  if (t == "y") return glm::vec3(0.0f, sign, 0.0f);
  if (t == "z") return glm::vec3(0.0f, 0.0f, sign);
  return usage_error(option + " " + text + ": give an axis, +x, -x, +y, -y, +z or -z");
}

// The --map file: {"target joint": "source joint" or node index, ...}.
Result<std::vector<std::pair<std::string, std::string>>> read_map(const std::string& path) {
  ANIM_TRY_ASSIGN(const Json json, tools::read_json_file(path, "--map"));
  if (!json.is_object())
    return usage_error(path + ": --map: the file must hold one JSON object {\"target\": \"source\"}");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& [target, source] : json.items()) {
    if (source.is_string()) {
      pairs.emplace_back(target, source.get<std::string>());
    } else if (source.is_number_unsigned()) {
      pairs.emplace_back(target, std::to_string(source.get<unsigned long long>()));
    } else {
      return usage_error(path + ": --map: /" + target + ": a source joint is a name or a node index");
    }
  }
  return pairs;
}

}  // namespace

int main(int argc, char** argv) {
  static const tools::ToolInfo info{
      "anim-retarget",
      "Put animations made for another skeleton on this character.",
      "The input is the character; each --from FILE[:ANIM] (repeatable) adds that file's animation\n"
      "ANIM, or every animation of the file, retargeted: named as in the source (--name for one clip;\n"
      "a name the character has already needs --replace), cycle or action as in the source.\n"
      "Joints are mapped by --map FILE.json ({\"target joint\": \"source joint\"}), else by equal names,\n"
      "then by the humanoid naming schemes (Mixamo with any prefix such as mixamorig:, VRM and its\n"
      "extension tables, Unreal's mannequins, Godot's humanoid set, CMU and DAZ motion capture), then\n"
      "by structure (the chains from the hips to the head, hands and feet; left and right by side).\n"
      "The hips, spine, head, arms, hands, legs and feet must all map; other joints keep their pose.\n"
      "Each bone's world rotation change from its rest is carried over, through a common frame (each\n"
      "rig's facing from its hips, head and thighs; --source-forward/--target-forward where that is\n"
      "ambiguous), so rigs with other bone axes and units match; with --align-rest swing (the default)\n"
      "each limb bone's source rest is first turned onto the target's rest direction, so A-pose motion\n"
      "fits a T-pose character. Rests: --source-rest/--target-rest bind (the skin's, the default), nodes\n"
      "or ANIM@SECONDS. The hips' travel is scaled by the hip heights' ratio (--hips-scale). Keys at the\n"
      "source's key times (or --fps). -v prints the map and each clip's figures; --report FILE.json\n"
      "holds them with the per-bone direction differences and the feet's slide during contacts (the\n"
      "source's foot low and slow); a slide above 1% of the leg length is a warning. --fix-feet plants\n"
      "the feet during those contacts with two-bone IK on each leg, easing in and out over 0.15 s.",
      "anim-retarget --from samples/walker.gltf:Walk -v samples/mannequin.gltf -o walking-mannequin.glb",
      {{"source_rest", "--source-rest"},
       {"target_rest", "--target-rest"},
       {"source_forward", "--source-forward"},
       {"target_forward", "--target-forward"},
       {"hips_scale", "--hips-scale"},
       {"map", "--map"},
       {"replace", "--replace"},
       {"name", "--name"},
       {"fps", "--fps"},
       {"fix_feet", "--fix-feet"},
       {"sources", "--from"}}};
  RetargetOptions options;
  std::vector<std::string> from;
  std::string map_file, source_rest, target_rest, source_forward, target_forward, hips_scale = "auto", report_file;
  std::optional<double> fps;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--from", from, "FILE[:ANIM]: the motion's file, and one animation of it (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--name", options.name, "the new animation's name (one clip only)");
        app.add_flag("--replace", options.replace, "replace an animation of the same name");
        app.add_option("--map", map_file, "FILE.json: {\"target joint\": \"source joint\"}");
        app.add_option("--source-rest", source_rest, "bind | nodes | ANIM@SECONDS: the motion's rest pose");
        app.add_option("--target-rest", target_rest, "bind | nodes | ANIM@SECONDS: the character's rest pose");
        app.add_option("--source-forward", source_forward, "+x|-x|+z|-z...: the axis the motion's rig faces");
        app.add_option("--target-forward", target_forward, "+x|-x|+z|-z...: the axis the character faces");
        tools::add_choice(app, "--align-rest", options.align_rest,
                          {{"swing", RestAlign::kSwing}, {"none", RestAlign::kNone}},
                          "swing (turn each source rest bone onto the target's) | none");
        app.add_option("--hips-scale", hips_scale, "auto (the hip heights' ratio) or a number");
        app.add_option("--fps", fps, "keys per second (default: the source's key times)");
        app.add_flag("--fix-feet", options.fix_feet, "plant the feet during the source's contacts (IK on the legs)");
        app.add_option("--report", report_file, "write the map and figures as JSON to FILE (- for stderr)");
      },
      [&](tools::Context& ctx) -> Result<void> {
        if (from.empty()) return usage_error("give the motion with --from FILE[:ANIM]");
        if (!map_file.empty()) {
          ANIM_TRY_ASSIGN(options.map, read_map(map_file));
        }
        if (!source_rest.empty()) {
          ANIM_TRY_ASSIGN(options.source_rest, parse_rest(source_rest, "--source-rest"));
        }
        if (!target_rest.empty()) {
          ANIM_TRY_ASSIGN(options.target_rest, parse_rest(target_rest, "--target-rest"));
        }
        if (!source_forward.empty()) {
          ANIM_TRY_ASSIGN(options.source_forward, parse_axis(source_forward, "--source-forward"));
        }
        if (!target_forward.empty()) {
          ANIM_TRY_ASSIGN(options.target_forward, parse_axis(target_forward, "--target-forward"));
        }
        if (hips_scale != "auto") {
          ANIM_TRY_ASSIGN(const double scale, tools::parse_number(hips_scale, "--hips-scale"));
          if (!(scale > 0)) return usage_error("--hips-scale " + hips_scale + ": give auto or a number above 0");
          options.hips_scale = scale;
        }
        options.fps = fps;
        options.sources.clear();  // a batch worker runs this once per input
        std::vector<Document> documents;
        documents.reserve(from.size());
        for (const std::string& text : from) {
          const tools::FileAnimation source = tools::parse_file_animation(text);
          ANIM_TRY_ASSIGN(Document doc, ctx.read_other(source.path));
          documents.push_back(std::move(doc));
          options.sources.push_back({&documents.back(), "'" + source.path + "'", source.animation});
        }
        return ctx.transform([&](Document& doc) { return retarget(doc, options); },
                             [&](const RetargetReport& report) -> Result<void> {
                               for (const std::string& line : retarget_report_lines(report)) ctx.info(line);
                               if (!report_file.empty())
                                 ANIM_TRY(tools::write_option_file(report_file, retarget_report_json(report)));
                               return {};
                             });
      });
}
