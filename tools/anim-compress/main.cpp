// anim-compress: the fewest keyframes (and optionally 16-bit rotations, 8- or 16-bit weights) within a
// world-space error bound.
#include <cstdio>
#include <optional>
#include <string>

#include "libanim/ops/compress.h"
#include "tools/common/tool.h"
#include "tools/common/vocabulary.h"

namespace {

std::string kilobytes(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f KB", static_cast<double>(bytes) / 1000.0);
  return text;
}

// The -v line of one animation: keys, bytes, and the largest errors against the tolerance.
std::string summary(const anim::CompressReport& report, const anim::CompressedAnimation& a) {
  const auto share = [&](double e) { return report.tolerance > 0 ? e / report.tolerance : 0.0; };
  char error[160];
  std::snprintf(error, sizeof error, "largest error %.3g (%.2f of the tolerance %.3g)", a.max_error, share(a.max_error),
                report.tolerance);
  std::string text = error;
  if (a.morph_weights) {
    std::snprintf(error, sizeof error, ", largest morph-weight error %.3g (%.2f)", a.max_morph_error,
                  share(a.max_morph_error));
    text += error;
  }
  return "compressed " +
         (a.name.empty() ? "#" + std::to_string(a.index) : "'" + a.name + "' (#" + std::to_string(a.index) + ")") +
         ": " + std::to_string(a.keys_before) + " -> " + std::to_string(a.keys_after) + " keys, " +
         kilobytes(a.bytes_before) + " -> " + kilobytes(a.bytes_after) + ", " + text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace anim;
  static const tools::ToolInfo info{
      "anim-compress",
      "Remove keyframes (and quantise) within a world-space error bound.",
      "Removes the keyframes of the animation named by --anim (with --anim left out: every animation)\n"
      "that interpolation can rebuild, so that every node's world position, and a point --distance\n"
      "away from it in any direction (the far end of a bone), stays within --tolerance of the\n"
      "original at every instant: a hip's error moves the hand at the end of its chain, so the\n"
      "tolerance is shared along each chain, then the whole result is sampled against the original\n"
      "(every key time, 240 Hz, and the middles between) and the sharing is widened while the error\n"
      "measured stays within the bound. Defaults relative to the model's size (the diagonal of the\n"
      "box around its nodes and meshes): --tolerance 1e-4 of it, --distance 0.1 of it.\n"
      "  --quantize          store rotations and morph weights as normalised 16-bit integers (core\n"
      "                      glTF), morph weights as bytes where that holds the bound (0 and 1 are\n"
      "                      exact): half or a quarter of their bytes, within the same bound\n"
      "  --angle-tolerance   also keep every node's world rotation within DEG degrees\n"
      "Kept exactly: the first and last instant of the animation, STEP jumps, seams (two keys less\n"
      "than 1 ms apart, as anim-mix writes them). Constant tracks equal to the node's rest value go,\n"
      "other constant tracks keep one key. CUBICSPLINE tracks become LINEAR where that is smaller.\n"
      "Where keys were removed, rotation keys stay at most 34 degrees apart (slerp samples added), so\n"
      "players that lerp quaternion components (Blender's importer) stay within 0.05 degrees of the\n"
      "slerp (docs/players.md); --slerp-only drops that rule for slerping players.\n"
      "KHR_animation_pointer channels and everything else in the file pass through unchanged.\n"
      "-v prints keys and bytes before and after and the largest errors (node positions and far points,\n"
      "and the vertex displacement of changed morph weights), then the file's bytes before and after;\n"
      "--report writes them as JSON. A --tolerance larger than the model itself is a warning.\n"
      "docs/compress.md has the method and a comparison with glTF-Transform and gltfpack.",
      "ik-solve --effector Hand_L --target 0.4,1.3,0.3 --name reach samples/walker.gltf | anim-mix --layer Walk:cycle "
      "--layer reach:action,start=0.5 --duration 3 | anim-compress --quantize --report compress.json | bake-skin "
      "--anim mix --time 1 -o posed.glb",
      {{"animation", "--anim"}, {"angle_tolerance_deg", "--angle-tolerance"}}};
  CompressOptions options;
  std::string report_file;
  return tools::run_tool(
      argc, argv, info,
      [&](CLI::App& app) {
        app.add_option("--anim", options.animation, std::string("animation name or index; ") + tools::kAnimDefaultAll);
        app.add_option("--tolerance", options.tolerance,
                       "largest world-space error in the file's units (> 0); default 1e-4 of the model's size")
            ->default_str("auto");
        app.add_option("--distance", options.distance,
                       "distance of the far point whose error is bounded too (>= 0); default 0.1 of the model's size")
            ->default_str("auto");
        app.add_option("--angle-tolerance", options.angle_tolerance_deg,
                       "largest world rotation error of any node, degrees in (0, 180] (default: not bounded)");
        app.add_flag("--quantize", options.quantize,
                     "store rotations and morph weights as normalised 16-bit (weights: or 8-bit) integers");
        app.add_flag("--slerp-only{false}", options.lerp_players,
                     "let kept rotation keys be any angle apart (smaller; for players that slerp, as glTF says)");
        app.add_option("--report", report_file, "write keys, bytes and errors as JSON to FILE (- for stderr)");
      },
      [&](tools::Context& ctx) -> Result<void> {
        // Once the output is serialised: the file sizes go into the report and the -v lines.
        const auto after = [&](CompressReport& report, const tools::FileBytes& file) -> Result<void> {
          report.input_file_bytes = file.input;
          report.output_file_bytes = file.output;
          std::size_t before = 0, now = 0;
          for (const CompressedAnimation& a : report.animations) {
            ctx.info(summary(report, a));
            before += a.bytes_before;
            now += a.bytes_after;
          }
          ctx.info("file " + std::to_string(file.input) + " -> " + std::to_string(file.output) +
                   " bytes (animation data " + std::to_string(before) + " -> " + std::to_string(now) + ")");
          if (!report_file.empty()) ANIM_TRY(tools::write_option_file(report_file, compress_report_json(report)));
          return {};
        };
        return ctx.transform_measured([&](Document& doc) { return compress(doc, options); }, after);
      });
}
