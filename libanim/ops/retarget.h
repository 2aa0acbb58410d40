// anim-retarget's operation: animations made for another skeleton (other names, bone axes, units,
// proportions and rest pose), added to this document's character.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// Which pose is a rig's rest. glTF stores none.
enum class RestKind {
  kBind,   // the skin's inverse bind matrices, anchored so that its root joint keeps its node world transform
  kNodes,  // the nodes' own transforms
  kClip,   // a pose of one of the file's animations (a T-pose clip, say)
};
struct RestChoice {
  RestKind kind = RestKind::kBind;
  std::string animation;  // kClip: name or index
  double at_s = 0;        // kClip: the instant
};

enum class RestAlign {
  kSwing,  // each mapped limb bone's source rest is swung onto the target's rest direction first
  kNone,   // the plain world-delta transfer
};

// Motion to put on the character: one animation of another document, or every one of it.
struct RetargetSource {
  const Document* document = nullptr;
  std::string label;      // the file, as messages name it ("'walk.glb'")
  std::string animation;  // name or index; empty: every animation
};

struct RetargetOptions {
  std::vector<RetargetSource> sources;
  std::string name;      // the new animation's name (one clip only); empty: the source animation's
  bool replace = false;  // a name the character has already is replaced, not refused
  // Target joint -> source joint (names or node indices); nullopt: found from names and structure.
  std::optional<std::vector<std::pair<std::string, std::string>>> map;
  std::optional<RestChoice> source_rest;  // nullopt: kBind where the rig has a skin
  std::optional<RestChoice> target_rest;
  std::optional<glm::vec3> source_forward;  // unit world axis the rig faces; nullopt: measured
  std::optional<glm::vec3> target_forward;
  RestAlign align_rest = RestAlign::kSwing;
  std::optional<double> hips_scale;  // nullopt: the ratio of the hip heights above the feet
  std::optional<double> fps;         // nullopt: the source's key times
  bool fix_feet = false;             // plant the target's feet during the source's contacts (two-bone IK)
};

struct RetargetReport {
  struct Pair {
    int target = -1, source = -1;  // nodes
    std::string target_name, source_name;
    std::string bone;  // the human bone both hold ("leftUpperArm"), "" for none
    std::string how;   // "map", "name", "VRM", "scheme" or "structure"
  };
  struct Bone {
    std::string target_name;
    double swing_deg = 0;           // the rest alignment applied
    double max_direction_deg = -1;  // largest segment direction difference over the keys (-1: no segment)
  };
  struct Foot {
    std::string name;
    std::size_t contact_keys = 0;    // keys where the source's foot is planted (low and slow)
    double source_slide = 0;         // the largest travel during one contact, source, over its leg length
    double target_slide = 0;         // the same on the target as retargeted, over the target's leg length
    double fixed_slide = 0;          // the same after `fix_feet` (target_slide without it)
    std::size_t unreached_keys = 0;  // `fix_feet`: keys where the leg could not reach its planted place
  };
  struct Animation {
    std::string name;
    int index = -1;  // in the output
    std::string source_file, source_name;
    std::size_t keys = 0;
    double duration_s = 0;
    double max_direction_deg = 0;  // over every bone with a segment
    std::vector<Bone> bones;
    std::vector<Foot> feet;
  };
  struct Source {
    std::string file;
    std::vector<Pair> map;
    std::vector<std::string> unmapped;  // target joints that keep their rest pose
    std::string source_rest, target_rest;
    double source_facing_deg = 0, target_facing_deg = 0;  // measured frame to the axis frame used
    double hips_scale = 1, source_hip_height = 0, target_hip_height = 0;
    bool all_translations = false;  // the rigs' bone lengths are equal: every translation carried over
  };
  std::vector<Source> sources;
  std::vector<Animation> animations;
  std::vector<Warning> warnings;
};

// Adds each source's animations to `doc`, retargeted (libanim/retarget/transfer.h), as LINEAR keys at
// the source clip's key times (or on the `fps` grid), rotations spaced for lerping players; the play
// info (cycle or action) carries over. Rigs are the first skin's joints (every node without a skin).
// Errors (kUsage): no sources; a name several clips would get or the document has (without
// `replace`); `name` with several clips; core bones unmapped (listed); a map naming no joint; a rest
// clip or source animation that does not exist; a rig without a skin and no rest given; rigs whose
// facing cannot be told (no common frame); hips not above the feet with `hips_scale` left out.
// kUnsupported: a mapped joint with a matrix. kBadInput: malformed skins, animations or VRM tables.
Result<RetargetReport> retarget(Document& doc, const RetargetOptions& options);

std::string retarget_report_json(const RetargetReport& report);
// -v lines: the map of each source, then a line per animation.
std::vector<std::string> retarget_report_lines(const RetargetReport& report);

}  // namespace anim
