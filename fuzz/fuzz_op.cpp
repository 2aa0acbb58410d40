// libFuzzer driver for one op of libanim/ops (chosen by the ANIM_FUZZ_OP_<op> compile definition):
// parse the fuzzed document, run the op with options taken from the input's header (the first
// animation, joint, skin ... so that the op does real work), then write the result and read it back.
// A Result error is a normal outcome; only a sanitizer report, a crash or an abort is a finding.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "libanim/ops/bake_skin.h"
#include "libanim/ops/clip.h"
#include "libanim/ops/compress.h"
#include "libanim/ops/concat.h"
#include "libanim/ops/copy.h"
#include "libanim/ops/fk_rotate.h"
#include "libanim/ops/ik_solve.h"
#include "libanim/ops/import.h"
#include "libanim/ops/info.h"
#include "libanim/ops/mirror.h"
#include "libanim/ops/mix.h"
#include "libanim/ops/offset.h"
#include "libanim/ops/preview.h"
#include "libanim/ops/prune.h"
#include "libanim/ops/retarget.h"
#include "libanim/ops/retime.h"
#include "libanim/ops/root_motion.h"

namespace anim::fuzz {
namespace {

// Each op target uses only some of these helpers (one driver, the op chosen at compile time):
// hence [[maybe_unused]].

// How an option names node `index`: its name when it has one, else the index (accepted by the tools
// when no node has that name).
[[maybe_unused]] std::string node_ref(const Document& doc, std::size_t index) {
  const Json* nodes = doc.json.contains("nodes") ? &doc.json["nodes"] : nullptr;
  if (nodes && nodes->is_array() && index < nodes->size()) {
    const Json& node = (*nodes)[index];
    if (node.is_object() && node.contains("name") && node["name"].is_string() &&
        !node["name"].get_ref<const std::string&>().empty())
      return node["name"].get<std::string>();
  }
  return std::to_string(index);
}

// A joint to act on: mostly the last joint of the first skin (a limb end, so chains are long),
// otherwise any node.
[[maybe_unused]] std::size_t pick_joint(const Document& doc, Params& p) {
  const std::uint8_t how = p.byte();
  const Json& j = doc.json;
  if (how < 160 && j.contains("skins") && j["skins"].is_array() && !j["skins"].empty()) {
    const Json& skin = j["skins"][0];
    if (skin.is_object() && skin.contains("joints") && skin["joints"].is_array() && !skin["joints"].empty()) {
      const Json& joints = skin["joints"];
      const Json& joint = how < 96 ? joints.back() : joints[how % joints.size()];
      if (joint.is_number_unsigned()) return joint.get<std::size_t>();
    }
  }
  return p.pick(count_of(j, "nodes"));
}

// An animation option: the first animation, the second, one by name, or "" (every / the only one).
[[maybe_unused]] std::string pick_animation(const Document& doc, Params& p) {
  const std::size_t n = count_of(doc.json, "animations");
  switch (p.pick(4)) {
    case 0:
      return "";
    case 1:
      return n > 1 ? "1" : "0";
    case 2: {
      const Json& a = doc.json["animations"];
      if (n > 0 && a[0].is_object() && a[0].contains("name") && a[0]["name"].is_string())
        return a[0]["name"].get<std::string>();
      return "0";
    }
    default:
      return "0";
  }
}

[[maybe_unused]] PlayInfo pick_play(Params& p) {
  PlayInfo play;
  play.mode = p.flag() ? PlayMode::kCycle : PlayMode::kAction;
  play.weight = p.number(1.0);
  return play;
}

[[maybe_unused]] glm::vec3 pick_vec3(Params& p, double typical) {
  return glm::vec3(static_cast<float>(p.number(typical)), static_cast<float>(p.number(typical)) - 1.0f,
                   static_cast<float>(p.number(typical)) * (p.flag() ? -1.0f : 1.0f));
}

// Runs the op; true when it succeeded (and the document is worth writing). (Unused by the import
// target, whose input is not a document: see LLVMFuzzerTestOneInput.)
[[maybe_unused]] bool run_op(Document& doc, Params& p) {
#if defined(ANIM_FUZZ_OP_retime)
  RetimeOptions o;
  o.animation = pick_animation(doc, p);
  switch (p.pick(5)) {
    case 0:
      o.scale = p.number(1.0);
      break;
    case 1:
      o.duration_s = p.number(2.0);
      break;
    case 2:
      o.fps = p.number(30.0);
      break;
    case 3:
      o.trim_from_s = p.number(0.25);
      o.trim_to_s = p.number(1.0);
      break;
    default:
      o.scale = p.number(1.0);
      o.fps = p.number(24.0);
      break;
  }
  return retime(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_offset)
  OffsetOptions o;
  o.animation = pick_animation(doc, p);
  o.by_s = p.number(0.5);
  if (p.flag()) o.joints.push_back({node_ref(doc, pick_joint(doc, p)), p.number(0.25)});
  if (p.flag()) o.joints.push_back({p.flag() ? "*" : "*[LR]*", p.number(0.1)});
  return offset(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_concat)
  ConcatOptions o;
  o.animation = "0";
  o.then.push_back({count_of(doc.json, "animations") > 1 ? "1" : "0", nullptr, ""});
  if (p.flag()) o.then.push_back({"0", nullptr, ""});
  o.mode = p.flag() ? ConcatMode::kInterleave : ConcatMode::kAppend;
  if (o.mode == ConcatMode::kAppend && p.flag()) o.gap_s = p.number(0.25);
  o.prefer = p.flag() ? Prefer::kFirst : Prefer::kLater;
  if (p.flag()) o.name = "joined";
  if (p.flag()) o.play = pick_play(p);
  return concat(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_mirror)
  MirrorOptions o;
  o.animation = pick_animation(doc, p);
  o.mode = static_cast<MirrorMode>(p.pick(3));
  o.close_s = p.number(0.5);
  o.plane = static_cast<MirrorPlane>(p.pick(3));
  if (p.flag()) o.joints.push_back(p.flag() ? "*" : node_ref(doc, pick_joint(doc, p)));
  if (p.flag()) o.name = "mirrored";
  return mirror(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_copy)
  CopyOptions o;
  o.from = {count_of(doc.json, "animations") > 1 ? "1" : "0", nullptr, ""};
  if (p.flag()) o.joints = {node_ref(doc, pick_joint(doc, p))};
  if (p.flag())
    o.to = "0";
  else
    o.name = "copied";
  if (p.flag()) o.play = pick_play(p);
  return copy_tracks(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_fk_rotate)
  FkRotateOptions o;
  o.joint = node_ref(doc, pick_joint(doc, p));
  o.axis = pick_vec3(p, 1.0);
  o.angle_deg = p.number(45.0);
  o.space = static_cast<RotationSpace>(p.pick(4));
  if (p.flag()) {
    o.animation = "0";
    if (p.flag()) o.at_s = p.number(0.5);
  }
  if (p.flag()) o.duration_s = p.number(1.0);
  if (p.flag()) o.keys = static_cast<int>(p.byte());
  o.play = pick_play(p);
  return fk_rotate(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_ik_solve)
  IkSolveOptions o;
  o.effector = node_ref(doc, pick_joint(doc, p));
  switch (p.pick(3)) {
    case 0:
      o.target = pick_vec3(p, 1.0);
      break;
    case 1: {
      TargetTrack track;
      const int n = 1 + static_cast<int>(p.pick(4));
      for (int i = 0; i < n; ++i) {
        track.times.push_back(static_cast<float>(i) * static_cast<float>(p.number(0.25)));
        track.positions.push_back(pick_vec3(p, 1.0));
      }
      o.target_track = track;
      break;
    }
    default:
      o.target_node = node_ref(doc, p.pick(count_of(doc.json, "nodes")));
      break;
  }
  o.target_space = p.flag() ? TargetSpace::kModel : TargetSpace::kWorld;
  o.order = p.flag() ? CcdOrder::kOldestFirst : CcdOrder::kTipFirst;
  if (p.flag()) o.clamp_deg = p.number(15.0);
  o.chain = static_cast<int>(p.pick(6));
  o.max_iterations = static_cast<int>(p.pick(4)) * 8;
  if (p.flag()) o.tolerance = p.number(1e-3);
  if (p.flag()) o.animation = "0";
  o.keys = 2 + static_cast<int>(p.pick(4));
  if (p.flag()) o.fps = p.number(30.0);
  return ik_solve(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_mix)
  MixSpec spec;
  LayerSpec base;
  base.animation = "0";
  base.mode = PlayMode::kCycle;
  if (p.flag()) base.speed = p.number(1.0);
  spec.layers.push_back(base);
  if (p.flag()) {
    LayerSpec action;
    action.animation = count_of(doc.json, "animations") > 1 ? "1" : "0";
    action.mode = PlayMode::kAction;
    action.weight = p.number(2.0);
    action.start_s = p.number(0.25);
    action.fade_in_s = p.number(0.1);
    action.fade_out_s = p.number(0.1);
    action.additive = p.flag();
    if (p.flag()) action.joints = {node_ref(doc, pick_joint(doc, p))};
    spec.layers.push_back(action);
  }
  spec.duration_s = p.number(1.0);
  spec.fps = p.number(30.0);
  return mix(doc, spec, pick_play(p)).has_value();
#elif defined(ANIM_FUZZ_OP_bake_skin)
  BakeSkinOptions o;
  if (p.flag()) o.animation = "0";
  if (!o.animation.empty() && p.flag()) o.time_s = p.number(0.5);
  o.mode = !o.animation.empty() && p.flag() ? BakeMode::kFrames : BakeMode::kInstant;
  o.fps = p.number(10.0);
  if (o.mode == BakeMode::kFrames && p.flag()) o.from_s = p.number(0.25);
  if (o.mode == BakeMode::kFrames && p.flag()) o.to_s = p.number(1.0);
  if (o.mode == BakeMode::kFrames) o.no_normals = p.flag();
  o.method = p.flag() ? SkinMethod::kDualQuaternion : SkinMethod::kLinear;
  if (o.mode == BakeMode::kInstant && p.byte() > 224) o.draco = DracoEncodeOptions{};
  o.threads = 1;  // deterministic and cheap: the fuzzer runs one input at a time
  return bake_skin(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_prune)
  PruneOptions o;
  if (p.flag()) o.keep_anim.push_back(p.flag() ? "*" : pick_animation(doc, p));
  if (p.flag()) o.drop_anim.push_back(p.flag() ? "1" : "*[LR]*");
  if (p.flag()) o.rename_anim.push_back({p.flag() ? "0" : pick_animation(doc, p), "renamed"});
  if (p.flag()) o.rename_node.push_back({node_ref(doc, pick_joint(doc, p)), "renamed_node"});
  o.drop_skins = p.flag();
  o.drop_unused = p.flag();
  return prune(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_compress)
  CompressOptions o;
  if (p.flag()) o.animation = pick_animation(doc, p);
  if (p.flag()) o.tolerance = p.number(0.01);
  if (p.flag()) o.distance = p.number(0.1);
  if (p.flag()) o.angle_tolerance_deg = p.number(1.0);
  o.quantize = p.flag();
  return compress(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_preview)
  PreviewOptions o;
  if (p.flag()) o.animation = pick_animation(doc, p);
  o.frames = 1 + p.byte() % 4;
  o.width = 16 + p.byte() % 48;
  o.height = 16 + p.byte() % 48;
  o.columns = 1 + p.byte() % 3;
  o.draw = static_cast<PreviewDraw>(p.byte() % 3);
  o.layout = static_cast<PreviewLayout>(p.byte() % 3);
  if (p.flag()) o.view_direction = glm::vec3(p.number(1.0), p.number(1.0), p.number(1.0));
  (void)preview(doc, o);
  return false;  // preview does not edit the document
#elif defined(ANIM_FUZZ_OP_info)
  (void)p;
  auto summary = summarize(doc);
  if (!summary) return false;
  (void)summary_text(*summary);
  (void)summary->dump();
  return false;  // info does not edit: nothing new to write
#elif defined(ANIM_FUZZ_OP_root_motion)
  RootOptions o;
  if (p.flag()) o.animation = pick_animation(doc, p);
  o.mode = static_cast<RootMode>(p.byte() % 3);
  o.axes = p.flag() ? GroundAxes::kAll : GroundAxes::kGround;
  o.yaw = p.flag() ? GroundYaw::kYes : GroundYaw::kNo;
  if (p.flag()) o.hips = node_ref(doc, pick_joint(doc, p));
  return root_motion(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_clip)
  ClipOptions o;
  o.animation = pick_animation(doc, p);
  o.clips.push_back({"a", p.number(0.25), p.number(1.0), p.flag() ? PlayMode::kCycle : PlayMode::kAction});
  if (p.flag()) o.clips.push_back({"b", p.number(0.0), p.number(0.5), PlayMode::kAction});
  if (p.flag()) {
    o.find_loop = ClipSpec{"loop", p.number(0.0), p.number(2.0), PlayMode::kCycle};
    o.loop_fps = p.number(10.0);
    o.min_loop_s = p.number(0.3);
  }
  o.keep_take = p.flag();
  return cut_clips(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_retarget)
  // The document's own motion onto itself (its copy is the source), with every option varied.
  const Document source = doc;
  RetargetOptions o;
  o.sources.push_back({&source, "'source'", p.flag() ? std::string() : pick_animation(doc, p)});
  o.name = p.flag() ? std::string() : std::string("retargeted");
  o.replace = p.flag();
  if (p.flag()) o.source_rest = RestChoice{p.flag() ? RestKind::kNodes : RestKind::kBind, {}, 0};
  if (p.flag()) o.target_rest = RestChoice{RestKind::kClip, pick_animation(doc, p), p.number(0.5)};
  if (p.flag()) o.target_forward = glm::vec3(p.number(1.0), p.number(0.0), p.number(1.0));
  o.align_rest = p.flag() ? RestAlign::kSwing : RestAlign::kNone;
  if (p.flag()) o.hips_scale = p.number(1.0);
  if (p.flag()) o.fps = p.number(10.0);
  return retarget(doc, o).has_value();
#elif defined(ANIM_FUZZ_OP_import)
  (void)doc;
  (void)p;
  return false;  // anim-import makes a document from BVH bytes: import_input below
#else
#error "define ANIM_FUZZ_OP_<op>"
#endif
}

}  // namespace
}  // namespace anim::fuzz

#if defined(ANIM_FUZZ_OP_import)
namespace anim::fuzz {
namespace {
// The import op: the bytes after the header are the motion file (BVH), the header its options.
void import_input(const Input& in) {
  Params p(in.header);
  ImportOptions o;
  if (p.flag()) o.fps = p.number(30.0);
  if (p.flag()) o.scale = p.number(0.01);
  if (p.flag()) o.name = "fuzz";
  Document doc;
  if (!import_motion(doc, in.document, o)) return;
  write_and_reread(std::move(doc), FileFormat::kGlb, "import output");
}
}  // namespace
}  // namespace anim::fuzz
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace anim;
  const fuzz::Input in = fuzz::split_input(data, size);
#if defined(ANIM_FUZZ_OP_import)
  fuzz::import_input(in);
  return 0;
#endif
  auto doc = parse_document(in.document, fuzz::uri_reader(in.header[0]));
  if (!doc) return 0;
  fuzz::Params params(std::span<const std::uint8_t>(in.header).subspan(1));
  if (!fuzz::run_op(*doc, params)) return 0;
  fuzz::write_and_reread(std::move(*doc), FileFormat::kGlb, "op output");
  return 0;
}
