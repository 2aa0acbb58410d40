// The document-level retarget: read both rigs and their rests, map their joints, sample each source
// clip, transfer every instant, write the tracks and measure what came out.
#include "libanim/ops/retarget.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "libanim/core/format.h"
#include "libanim/core/limits.h"
#include "libanim/fk/local_to_world.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/play_info.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/gltf/skinned_primitive.h"
#include "libanim/ik/two_bone.h"
#include "libanim/ops/common.h"
#include "libanim/retarget/humanoid.h"
#include "libanim/retarget/transfer.h"
#include "libanim/sample/clip_sampler.h"
#include "libanim/track/frame_grid.h"
#include "libanim/track/rotation_spacing.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// One side of a retarget: its nodes, its joints (the rig) and their rest pose.
struct Rig {
  const Document* doc = nullptr;
  std::string label;  // "the character" or the source's file label
  NodeTree tree;
  std::vector<int> joints;            // nodes
  std::vector<int> joint_of;          // per node: its index in joints, -1
  std::vector<glm::mat4> rest_world;  // per node
  RigJoints view;                     // joints as humanoid.h sees them
  HumanRolesFound roles;              // joint indices
  std::string rest_label;
};

std::string rest_text(const RestChoice& rest) {
  switch (rest.kind) {
    case RestKind::kBind:
      return "bind";
    case RestKind::kNodes:
      return "nodes";
    case RestKind::kClip:
      break;
  }
  return rest.animation + "@" + format_quantity(rest.at_s);
}

// Bind: C * IBM_j^-1 with C = W(root) * IBM(root), the root the joint no other joint is above.
void bind_rest(const Rig& rig, const SkinBinding& binding, const std::vector<glm::mat4>& nodes_world,
               std::vector<glm::mat4>& rest) {
  std::size_t root = 0;
  for (std::size_t j = 0; j < rig.view.parents.size(); ++j)
    if (rig.view.parents[j] < 0) {
      root = j;
      break;
    }
  const glm::mat4 anchor = nodes_world[at(binding.joints[root])] * binding.inverse_binds[root];
  for (std::size_t j = 0; j < binding.joints.size(); ++j)
    rest[at(binding.joints[j])] = anchor * glm::inverse(binding.inverse_binds[j]);
}

Result<std::vector<glm::mat4>> clip_rest(const Rig& rig, const RestChoice& rest, const std::string& field) {
  ANIM_TRY_ASSIGN(const int index, find_animation(*rig.doc, rest.animation));
  ANIM_TRY_ASSIGN(const Clip clip, read_clip(*rig.doc, index));
  if (!std::isfinite(rest.at_s) || rest.at_s < 0)
    return usage_error(field + ": the instant must be a time of at least 0 s");
  Pose pose = rest_pose(rig.tree);
  apply_clip(clip, static_cast<float>(rest.at_s), pose);
  std::vector<glm::mat4> world;
  local_to_world(rig.tree.parents, pose.local, world);
  return world;
}

// The VRM humanoid table of the file, where it has one (VRMC_vrm 1.0 or VRM 0.x), as joint roles.
Result<HumanRoles> vrm_roles(const Rig& rig) {
  HumanRoles roles = kNoRoles;
  const Json& ext = rig.doc->json.contains("extensions") ? rig.doc->json["extensions"] : Json::object();
  if (!ext.is_object()) return roles;
  auto place = [&](const std::string& bone, const Json& node, const std::string& where) -> Result<void> {
    const std::optional<HumanBone> b = human_bone_from_vrm_name(bone);
    if (!b) return {};
    if (!node.is_number_integer() || node.get<long long>() < 0 ||
        node.get<long long>() >= static_cast<long long>(rig.joint_of.size()))
      return bad_input_error("a humanoid bone's node must be a node index", where);
    const int joint = rig.joint_of[at(node.get<int>())];
    if (joint >= 0) roles[static_cast<std::size_t>(*b)] = joint;
    return {};
  };
  if (ext.contains("VRMC_vrm")) {
    const Json& bones = ext["VRMC_vrm"].is_object() ? ext["VRMC_vrm"].value("humanoid", Json::object()) : Json();
    const Json& table = bones.is_object() ? bones.value("humanBones", Json::object()) : Json();
    if (!table.is_object()) return bad_input_error("humanBones must be an object", "/extensions/VRMC_vrm/humanoid");
    for (const auto& [bone, entry] : table.items())
      ANIM_TRY(place(bone, entry.is_object() ? entry.value("node", Json()) : Json(),
                     "/extensions/VRMC_vrm/humanoid/humanBones/" + bone + "/node"));
  } else if (ext.contains("VRM")) {
    const Json& humanoid = ext["VRM"].is_object() ? ext["VRM"].value("humanoid", Json::object()) : Json();
    const Json& list = humanoid.is_object() ? humanoid.value("humanBones", Json::array()) : Json();
    if (!list.is_array()) return bad_input_error("humanBones must be an array", "/extensions/VRM/humanoid");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "/extensions/VRM/humanoid/humanBones/" + std::to_string(i);
      if (!list[i].is_object() || !list[i].value("bone", Json()).is_string())
        return bad_input_error("a humanoid bone needs a bone name", where);
      ANIM_TRY(place(list[i]["bone"].get<std::string>(), list[i].value("node", Json()), where + "/node"));
    }
  }
  return roles;
}

// The rig's joints: the first skin's (every node without one), each under its nearest joint ancestor.
Result<std::optional<SkinBinding>> read_joints(Rig& rig) {
  std::optional<SkinBinding> binding;
  if (count_of(rig.doc->json, "skins") > 0) {
    ANIM_TRY_ASSIGN(binding, read_skin_binding(*rig.doc, 0));
    rig.joints = binding->joints;
  } else {
    for (std::size_t n = 0; n < rig.tree.parents.size(); ++n) rig.joints.push_back(static_cast<int>(n));
  }
  rig.joint_of.assign(rig.tree.parents.size(), -1);
  for (std::size_t j = 0; j < rig.joints.size(); ++j)
    if (rig.joint_of[at(rig.joints[j])] < 0) rig.joint_of[at(rig.joints[j])] = static_cast<int>(j);
  for (const int node : rig.joints) {
    int parent = rig.tree.parents[at(node)];
    while (parent >= 0 && rig.joint_of[at(parent)] < 0) parent = rig.tree.parents[at(parent)];
    rig.view.parents.push_back(parent >= 0 ? rig.joint_of[at(parent)] : -1);
    rig.view.names.push_back(node_name(*rig.doc, node));
  }
  return binding;
}

Result<Rig> read_rig(const Document& doc, const std::string& label, const std::optional<RestChoice>& rest,
                     const std::string& rest_field) {
  Rig rig;
  rig.doc = &doc;
  rig.label = label;
  ANIM_TRY_ASSIGN(rig.tree, read_node_tree(doc));
  ANIM_TRY_ASSIGN(const std::optional<SkinBinding> binding, read_joints(rig));
  if (!rest && !binding)
    return usage_error(label + " has no skin, so no bind pose: give `" + rest_field +
                       "` (nodes, or a clip's pose as ANIM@SECONDS)");
  const RestChoice choice = rest.value_or(RestChoice{});
  if (choice.kind == RestKind::kBind && !binding)
    return usage_error(label + " has no skin, so no bind pose for `" + rest_field + "`");
  rig.rest_label = rest_text(choice);
  rig.rest_world = world_matrices(rig.tree);
  if (choice.kind == RestKind::kBind) bind_rest(rig, *binding, world_matrices(rig.tree), rig.rest_world);
  if (choice.kind == RestKind::kClip) {
    ANIM_TRY_ASSIGN(rig.rest_world, clip_rest(rig, choice, "`" + rest_field + "`"));
  }
  for (const int node : rig.joints) rig.view.rest_positions.push_back(world_position(rig.rest_world[at(node)]));
  ANIM_TRY_ASSIGN(const HumanRoles given, vrm_roles(rig));
  rig.roles = find_human_roles(rig.view, given);
  return rig;
}

// ---- the map ----

struct Mapping {
  std::vector<int> source_of;  // per target joint: the source joint, -1
  std::vector<std::string> how;
};

int role_of(const Rig& rig, int joint) {
  for (std::size_t b = 0; b < kHumanBoneCount; ++b)
    if (rig.roles.roles[b] == joint) return static_cast<int>(b);
  return -1;
}

std::string origin_word(RoleOrigin origin) {
  switch (origin) {
    case RoleOrigin::kGiven:
      return "VRM";
    case RoleOrigin::kName:
      return "scheme";
    case RoleOrigin::kStructure:
      return "structure";
    case RoleOrigin::kNone:
      break;
  }
  return "";
}

Result<int> map_joint(const Rig& rig, const std::string& text, const std::string& where) {
  auto node = find_node(*rig.doc, text, "`map`");
  if (!node) return usage_error("`map` names " + text + ", which is no node of " + rig.label, where);
  const int joint = rig.joint_of[at(*node)];
  if (joint < 0)
    return usage_error("`map` names " + node_label(*rig.doc, *node) + ", which is no joint of " + rig.label, where);
  return joint;
}

Result<Mapping> given_map(const Rig& target, const Rig& source,
                          const std::vector<std::pair<std::string, std::string>>& pairs) {
  Mapping m{std::vector<int>(target.joints.size(), -1), std::vector<std::string>(target.joints.size())};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::string where = "/" + pairs[i].first;
    ANIM_TRY_ASSIGN(const int t, map_joint(target, pairs[i].first, where));
    ANIM_TRY_ASSIGN(const int s, map_joint(source, pairs[i].second, where));
    m.source_of[at(t)] = s;
    m.how[at(t)] = "map";
  }
  return m;
}

Mapping automatic_map(const Rig& target, const Rig& source) {
  Mapping m{std::vector<int>(target.joints.size(), -1), std::vector<std::string>(target.joints.size())};
  std::vector<bool> used(source.joints.size(), false);
  std::map<std::string, int> by_name, repeats;
  for (std::size_t s = 0; s < source.view.names.size(); ++s) {
    const std::string name(strip_name_prefix(source.view.names[s]));
    if (name.empty()) continue;
    by_name.emplace(name, static_cast<int>(s));
    ++repeats[name];
  }
  for (std::size_t t = 0; t < target.view.names.size(); ++t) {
    const std::string name(strip_name_prefix(target.view.names[t]));
    const auto it = by_name.find(name);
    if (name.empty() || it == by_name.end() || repeats[name] > 1 || used[at(it->second)]) continue;
    const int rt = role_of(target, static_cast<int>(t)), rs = role_of(source, it->second);
    if (rt >= 0 && rs >= 0 && rt != rs) continue;  // the names agree, the bones do not
    m.source_of[t] = it->second;
    m.how[t] = "name";
    used[at(it->second)] = true;
  }
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    const int t = target.roles.roles[b], s = source.roles.roles[b];
    if (t < 0 || s < 0 || m.source_of[at(t)] >= 0 || used[at(s)]) continue;
    m.source_of[at(t)] = s;
    m.how[at(t)] = origin_word(target.roles.origin[b]);
    used[at(s)] = true;
  }
  return m;
}

// kUsage listing the core bones that either rig lacks or the map leaves out.
Result<void> check_core(const Rig& target, const Rig& source, const Mapping& m) {
  std::vector<std::string> missing;
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    const HumanBone bone = static_cast<HumanBone>(b);
    if (!is_core(bone)) continue;
    const int t = target.roles.roles[b];
    if (t < 0)
      missing.push_back(std::string(human_bone_name(bone)) + " (not found in " + target.label + ")");
    else if (m.source_of[at(t)] < 0)
      missing.push_back(std::string(human_bone_name(bone)) + " ('" + target.view.names[at(t)] +
                        "': " + (source.roles.roles[b] < 0 ? "not found in " + source.label : "not mapped") + ")");
  }
  if (missing.empty()) return {};
  std::string list;
  for (const std::string& s : missing) list += (list.empty() ? "" : ", ") + s;
  return usage_error("core bones cannot be mapped: " + list + "; name them with `map`");
}

// ---- the plan ----

std::vector<std::vector<int>> children_of(const RigJoints& view) {
  std::vector<std::vector<int>> children(view.parents.size());
  for (std::size_t j = 0; j < view.parents.size(); ++j)
    if (view.parents[j] >= 0) children[at(view.parents[j])].push_back(static_cast<int>(j));
  return children;
}

bool joint_below(const RigJoints& view, int joint, int ancestor) {
  for (int j = view.parents[at(joint)], steps = 0; j >= 0 && steps <= static_cast<int>(view.parents.size());
       j = view.parents[at(j)], ++steps)
    if (j == ancestor) return true;
  return false;
}

// The one mapped joint nearest below `joint` on every path down (-1 when none, or several).
int segment_end(const std::vector<std::vector<int>>& children, const Mapping& m, int joint) {
  std::vector<int> found, stack(children[at(joint)]);
  while (!stack.empty() && found.size() < 2) {
    const int j = stack.back();
    stack.pop_back();
    if (m.source_of[at(j)] >= 0) {
      found.push_back(j);
    } else {
      stack.insert(stack.end(), children[at(j)].begin(), children[at(j)].end());
    }
  }
  return found.size() == 1 ? found.front() : -1;
}

glm::vec3 rest_position(const Rig& rig, int joint) { return rig.view.rest_positions[at(joint)]; }

Result<RigFrame> frame_of(const Rig& rig, const std::array<int, 4>& joints, const std::optional<glm::vec3>& forward,
                          const std::string& field) {
  const auto frame = rig_frame(rest_position(rig, joints[0]), rest_position(rig, joints[1]),
                               rest_position(rig, joints[2]), rest_position(rig, joints[3]), forward);
  if (!frame)
    return usage_error("cannot tell which way " + rig.label +
                       " faces from its hips, head and thighs, so the rigs have no common frame: give `" + field + "`");
  return *frame;
}

struct Plan {
  TransferSetup setup;
  RetargetReport::Source report;
  std::vector<std::string> bone_names;  // target joint names, per bone
  struct Leg {
    std::string name;
    int target_foot = -1, source_foot = -1;  // nodes
    double target_length = 0, source_length = 0;
    std::array<int, 3> nodes{-1, -1, -1};  // thigh, shin, foot in the target
    std::array<int, 3> bones{-1, -1, -1};  // the same as indices into setup.bones
    bool chain = false;                    // thigh -> shin -> foot are parent and child (IK can plant it)
  };
  std::vector<Leg> legs;
  glm::dvec3 source_up{0, 1, 0}, target_up{0, 1, 0};
  glm::dvec3 target_forward{0, 0, 1};
};

int bone_joint(const Rig& rig, HumanBone bone) { return rig.roles.roles[static_cast<std::size_t>(bone)]; }

double leg_length(const Rig& rig, const std::array<int, 3>& joints) {
  return glm::length(rest_position(rig, joints[1]) - rest_position(rig, joints[0])) +
         glm::length(rest_position(rig, joints[2]) - rest_position(rig, joints[1]));
}

// The hips' height above the lower foot, along up.
double hip_height(const Rig& rig, int hips, int left_foot, int right_foot, const glm::dvec3& up) {
  const double foot = std::min(glm::dot(glm::dvec3(rest_position(rig, left_foot)), up),
                               glm::dot(glm::dvec3(rest_position(rig, right_foot)), up));
  return glm::dot(glm::dvec3(rest_position(rig, hips)), up) - foot;
}

// Whether every mapped bone under a mapped parent is as long in both rigs (1e-4 of the target's size).
bool same_bone_lengths(const Rig& target, const Rig& source, const Mapping& m, double size) {
  for (std::size_t t = 0; t < m.source_of.size(); ++t) {
    const int parent = target.view.parents[t];
    if (m.source_of[t] < 0 || parent < 0 || m.source_of[at(parent)] < 0) continue;
    const double lt = glm::length(rest_position(target, static_cast<int>(t)) - rest_position(target, parent));
    const double ls =
        glm::length(rest_position(source, m.source_of[t]) - rest_position(source, m.source_of[at(parent)]));
    if (std::fabs(lt - ls) > 1e-4 * size) return false;
  }
  return true;
}

void describe_map(const Rig& target, const Rig& source, const Mapping& m, RetargetReport::Source& out) {
  for (std::size_t t = 0; t < m.source_of.size(); ++t) {
    if (m.source_of[t] < 0) {
      out.unmapped.push_back(target.view.names[t]);
      continue;
    }
    const int role = role_of(target, static_cast<int>(t));
    out.map.push_back({target.joints[t], source.joints[at(m.source_of[t])], target.view.names[t],
                       source.view.names[at(m.source_of[t])],
                       role >= 0 ? human_bone_name(static_cast<HumanBone>(role)) : "", m.how[t]});
  }
}

Result<void> place_frames(const Rig& target, const Rig& source, const Mapping& m, const RetargetOptions& o,
                          Plan& plan) {
  const std::array<int, 4> t_joints = {bone_joint(target, HumanBone::kHips), bone_joint(target, HumanBone::kHead),
                                       bone_joint(target, HumanBone::kLeftUpperLeg),
                                       bone_joint(target, HumanBone::kRightUpperLeg)};
  std::array<int, 4> s_joints{};
  for (std::size_t i = 0; i < 4; ++i) s_joints[i] = m.source_of[at(t_joints[i])];
  ANIM_TRY_ASSIGN(const RigFrame tf, frame_of(target, t_joints, o.target_forward, "target_forward"));
  ANIM_TRY_ASSIGN(const RigFrame sf, frame_of(source, s_joints, o.source_forward, "source_forward"));
  plan.setup.frame = tf.rotation * glm::inverse(sf.rotation);
  plan.report.target_facing_deg = tf.snap_deg;
  plan.report.source_facing_deg = sf.snap_deg;
  plan.target_up = tf.rotation * glm::dvec3(0, 1, 0);
  plan.target_forward = tf.rotation * glm::dvec3(0, 0, 1);
  plan.source_up = sf.rotation * glm::dvec3(0, 1, 0);
  return {};
}

Result<void> place_hips(const Rig& target, const Rig& source, const Mapping& m, const RetargetOptions& o, Plan& plan) {
  const int th = bone_joint(target, HumanBone::kHips);
  const int tl = bone_joint(target, HumanBone::kLeftFoot), tr = bone_joint(target, HumanBone::kRightFoot);
  plan.report.target_hip_height = hip_height(target, th, tl, tr, plan.target_up);
  plan.report.source_hip_height =
      hip_height(source, m.source_of[at(th)], m.source_of[at(tl)], m.source_of[at(tr)], plan.source_up);
  if (o.hips_scale) {
    plan.report.hips_scale = *o.hips_scale;
  } else {
    if (!(plan.report.target_hip_height > 0) || !(plan.report.source_hip_height > 0))
      return usage_error("the hips are not above the feet in the rest of " +
                         (plan.report.target_hip_height > 0 ? source.label : target.label) + ": give `hips_scale`");
    plan.report.hips_scale = plan.report.target_hip_height / plan.report.source_hip_height;
  }
  plan.setup.hips_scale = plan.report.hips_scale;
  plan.setup.target_hips = target.joints[at(th)];
  plan.setup.source_hips = source.joints[at(m.source_of[at(th)])];
  for (const auto& [name, legs] :
       {std::pair{"left", std::array{HumanBone::kLeftUpperLeg, HumanBone::kLeftLowerLeg, HumanBone::kLeftFoot}},
        std::pair{"right", std::array{HumanBone::kRightUpperLeg, HumanBone::kRightLowerLeg, HumanBone::kRightFoot}}}) {
    std::array<int, 3> tj{}, sj{};
    for (std::size_t i = 0; i < 3; ++i) {
      tj[i] = bone_joint(target, legs[i]);
      sj[i] = m.source_of[at(tj[i])];
    }
    Plan::Leg leg{std::string(name) + " foot", target.joints[at(tj[2])], source.joints[at(sj[2])],
                  leg_length(target, tj), leg_length(source, sj)};
    for (std::size_t i = 0; i < 3; ++i) leg.nodes[i] = target.joints[at(tj[i])];
    plan.legs.push_back(leg);
  }
  return {};
}

Result<Plan> make_plan(const Rig& target, const Rig& source, const Mapping& m, const RetargetOptions& o,
                       std::vector<Warning>& warnings) {
  Plan plan;
  plan.report.file = source.label;
  plan.report.source_rest = source.rest_label;
  plan.report.target_rest = target.rest_label;
  describe_map(target, source, m, plan.report);
  ANIM_TRY(place_frames(target, source, m, o, plan));
  ANIM_TRY(place_hips(target, source, m, o, plan));
  for (const auto& [deg, label] :
       {std::pair{plan.report.target_facing_deg, target.label}, std::pair{plan.report.source_facing_deg, source.label}})
    if (deg > kFrameSnap_deg)
      warnings.push_back(make_warning(label + " faces " + format_quantity(deg, 3) +
                                      " degrees off every axis: its measured facing is used as it is"));
  const std::vector<std::vector<int>> children = children_of(target.view);
  for (std::size_t t = 0; t < m.source_of.size(); ++t) {
    if (m.source_of[t] < 0) continue;
    ANIM_TRY(check_animatable(*target.doc, target.joints[t]));
    RetargetBone bone{target.joints[t], source.joints[at(m.source_of[t])], -1, -1};
    const int end = segment_end(children, m, static_cast<int>(t));
    if (end >= 0 && joint_below(source.view, m.source_of[at(end)], m.source_of[t])) {
      bone.target_end = target.joints[at(end)];
      bone.source_end = source.joints[at(m.source_of[at(end)])];
    }
    plan.setup.bones.push_back(bone);
    plan.bone_names.push_back(target.view.names[t]);
  }
  plan.setup.target_parents = target.tree.parents;
  for (Plan::Leg& leg : plan.legs) {
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t b = 0; b < plan.setup.bones.size(); ++b)
        if (plan.setup.bones[b].target == leg.nodes[i]) leg.bones[i] = static_cast<int>(b);
    leg.chain =
        target.tree.parents[at(leg.nodes[1])] == leg.nodes[0] && target.tree.parents[at(leg.nodes[2])] == leg.nodes[1];
  }
  plan.setup.target_local = target.tree.local;
  plan.setup.target_rest_world = target.rest_world;
  plan.setup.source_rest_world = source.rest_world;
  plan.setup.align_rest = o.align_rest == RestAlign::kSwing;
  plan.setup.all_translations = same_bone_lengths(target, source, m, model_size(*target.doc, target.tree));
  plan.report.all_translations = plan.setup.all_translations;
  if (!plan.report.unmapped.empty()) {
    std::string list;
    for (const std::string& name : plan.report.unmapped) list += (list.empty() ? "'" : ", '") + name + "'";
    warnings.push_back(make_warning(std::to_string(plan.report.unmapped.size()) + " joints of " + target.label +
                                    " have no bone in " + source.label + " and keep their pose: " + list));
  }
  return plan;
}

// ---- one clip ----

Error in_file(const std::string& label, const Error& e) {
  return make_error(e.code, label + ": " + (e.pointer.empty() ? "" : e.pointer + ": ") + e.message);
}

bool is_transform(TrackPath path) {
  return path == TrackPath::kTranslation || path == TrackPath::kRotation || path == TrackPath::kScale;
}

// Keys a clip with STEP or CUBICSPLINE tracks is resampled at besides its own key times, so that
// the LINEAR result follows its curves.
constexpr double kCurveFps = 30.0;

// Every T/R/S track's key times merged, or the `fps` grid over the clip. Where a track is not LINEAR,
// the kCurveFps grid is added (a cubic curve is followed between its keys) and, before each STEP
// key but the first, the float time just before it (the step stays a step).
Result<std::vector<float>> key_times(const Clip& clip, const std::optional<double>& fps, const std::string& request) {
  if (fps) {
    if (!std::isfinite(*fps) || !(*fps > 0)) return usage_error("`fps` must be a positive number");
    ANIM_TRY(bounded_grid_keys(clip.duration_s(), *fps, request, ErrorCode::kUsage));
    return frame_key_times(clip.start_s(), clip.end_s(), *fps);
  }
  std::vector<float> times;
  bool curves = false;
  for (const Channel& c : clip.channels) {
    if (c.track < 0 || c.node < 0 || !is_transform(c.path)) continue;
    const Track& track = clip.tracks[at(c.track)];
    times.insert(times.end(), track.times.begin(), track.times.end());
    curves = curves || track.interpolation != Interpolation::kLinear;
    if (track.interpolation == Interpolation::kStep)
      for (std::size_t k = 1; k < track.times.size(); ++k)
        times.push_back(std::nextafter(track.times[k], -std::numeric_limits<float>::infinity()));
  }
  if (curves) {
    ANIM_TRY(bounded_grid_keys(clip.duration_s(), kCurveFps, request, ErrorCode::kUnsupported));
    const std::vector<float> grid = frame_key_times(clip.start_s(), clip.end_s(), kCurveFps);
    times.insert(times.end(), grid.begin(), grid.end());
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  if (times.empty()) times.push_back(0.0f);
  return times;
}

struct Samples {
  std::vector<std::vector<glm::quat>> rotations;  // per bone, per key
  std::vector<std::vector<glm::vec3>> translations;
  std::vector<double> max_direction_deg;                          // per bone
  std::vector<std::vector<glm::dvec3>> source_feet, target_feet;  // per leg, per key
};

Samples sample_clip(const Rig& source, Transfer& transfer, const Plan& plan, const Clip& clip,
                    const std::vector<float>& times) {
  const std::size_t bones = plan.setup.bones.size();
  Samples out{std::vector<std::vector<glm::quat>>(bones), std::vector<std::vector<glm::vec3>>(bones),
              std::vector<double>(bones, -1.0), std::vector<std::vector<glm::dvec3>>(plan.legs.size()),
              std::vector<std::vector<glm::dvec3>>(plan.legs.size())};
  ClipSampler sampler(clip);
  Pose pose = rest_pose(source.tree);
  std::vector<glm::mat4> source_world;
  std::vector<Transform> local;
  for (const float t : times) {
    sampler.sample(t, pose);
    local_to_world(source.tree.parents, pose.local, source_world);
    transfer.pose(source_world, local);
    for (std::size_t b = 0; b < bones; ++b) {
      const Transform& x = local[at(plan.setup.bones[b].target)];
      out.rotations[b].push_back(x.rotation);
      out.translations[b].push_back(x.translation);
      out.max_direction_deg[b] = std::max(out.max_direction_deg[b], transfer.direction_difference_deg(b, source_world));
    }
    for (std::size_t l = 0; l < plan.legs.size(); ++l) {
      out.source_feet[l].push_back(glm::dvec3(world_position(source_world[at(plan.legs[l].source_foot)])));
      out.target_feet[l].push_back(glm::dvec3(world_position(transfer.target_world()[at(plan.legs[l].target_foot)])));
    }
  }
  return out;
}

glm::dvec3 horizontal(const glm::dvec3& v, const glm::dvec3& up) { return v - glm::dot(v, up) * up; }

// Contacts: runs of keys (first, last) where the source's foot is within 5% of its leg length of its
// lowest and moves less than a quarter of its leg length per second.
using Run = std::pair<std::size_t, std::size_t>;
std::vector<Run> contact_runs(const Plan::Leg& leg, const std::vector<float>& times, const std::vector<glm::dvec3>& src,
                              const glm::dvec3& up) {
  const std::size_t n = times.size();
  std::vector<Run> runs;
  if (n < 2 || !(leg.source_length > 0)) return runs;
  double lowest = glm::dot(src[0], up);
  for (const glm::dvec3& p : src) lowest = std::min(lowest, glm::dot(p, up));
  std::vector<bool> contact(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k + 1 < n ? k : k - 1;
    const double dt = static_cast<double>(times[a + 1]) - times[a];
    const double speed = glm::length(horizontal(src[a + 1] - src[a], up)) / dt;
    contact[k] = glm::dot(src[k], up) - lowest <= 0.05 * leg.source_length && speed <= 0.25 * leg.source_length;
  }
  for (std::size_t k = 0; k < n;) {
    if (!contact[k]) {
      ++k;
      continue;
    }
    const std::size_t first = k;
    while (k < n && contact[k]) ++k;
    runs.emplace_back(first, k - 1);
  }
  return runs;
}

// The largest horizontal travel from a contact's first key, over the leg's length.
double largest_slide(const std::vector<Run>& runs, const std::vector<glm::dvec3>& feet, const glm::dvec3& up,
                     double length) {
  double slide = 0;
  for (const auto& [first, last] : runs)
    for (std::size_t k = first; k <= last; ++k)
      slide = std::max(slide, glm::length(horizontal(feet[k] - feet[first], up)));
  return length > 0 ? slide / length : 0.0;
}

// --fix-feet: how long before and after a contact the foot eases to and from its planted place.
constexpr double kPlantEase_s = 0.15;

// Where one leg's ankle is planted at key k and how much: the target's ankle at the first key of the
// contact nearest, weight 1 during it, easing (smoothstep) to 0 within kPlantEase_s of it.
std::pair<double, glm::dvec3> plant_at(const std::vector<Run>& runs, const std::vector<float>& times,
                                       const std::vector<glm::dvec3>& feet, std::size_t k) {
  double best = 0;
  glm::dvec3 place(0.0);
  for (const auto& [first, last] : runs) {
    double w = 1;
    if (k < first || k > last) {
      const double gap =
          k < first ? static_cast<double>(times[first]) - times[k] : static_cast<double>(times[k]) - times[last];
      const double u = 1.0 - gap / kPlantEase_s;
      w = u > 0 ? u * u * (3.0 - 2.0 * u) : 0.0;
    }
    if (w > best) {
      best = w;
      place = feet[first];
    }
  }
  return {best, place};
}

// Turns the leg's thigh and shin (two-bone IK, knees bending forward) so that its ankle moves to
// `goal`, the foot keeping its world rotation; returns the ankle's new position. `local` and `world`
// are one instant's target pose (world as the transfer left it).
glm::dvec3 plant_leg(const Plan& plan, const Plan::Leg& leg, const glm::dvec3& goal, std::vector<Transform>& local,
                     const std::vector<glm::mat4>& world) {
  const std::size_t thigh = at(leg.nodes[0]), shin = at(leg.nodes[1]), foot = at(leg.nodes[2]);
  const int above = plan.setup.target_parents[thigh];
  const glm::mat4 parent = above >= 0 ? world[at(above)] : glm::mat4(1.0f);
  const TwoBoneSolution ik =
      solve_two_bone(glm::dvec3(world_position(world[thigh])), glm::dvec3(world_position(world[shin])),
                     glm::dvec3(world_position(world[foot])), goal, -plan.target_forward);
  const glm::dquat g_thigh = world_rotation(world[thigh]), g_shin = world_rotation(world[shin]);
  const glm::dquat g_foot = world_rotation(world[foot]);
  local[thigh].rotation = glm::quat(glm::normalize(glm::inverse(world_rotation(parent)) * ik.upper * g_thigh));
  const glm::mat4 w_thigh = parent * to_matrix(local[thigh]);
  local[shin].rotation =
      glm::quat(glm::normalize(glm::inverse(world_rotation(w_thigh)) * ik.upper * ik.lower * g_shin));
  const glm::mat4 w_shin = w_thigh * to_matrix(local[shin]);
  local[foot].rotation = glm::quat(glm::normalize(glm::inverse(world_rotation(w_shin)) * g_foot));
  return glm::dvec3(world_position(w_shin * to_matrix(local[foot])));
}

// --fix-feet's second pass: every key posed again, each leg near a contact planted by plant_leg; its
// thigh, shin and foot rotations and its ankle positions replaced in `s`. Returns, per leg, the keys
// where the ankle stayed more than 1e-3 of the leg's length from its goal (out of reach).
std::vector<std::size_t> fix_feet(const Rig& source, Transfer& transfer, const Plan& plan, const Clip& clip,
                                  const std::vector<float>& times, const std::vector<std::vector<Run>>& runs,
                                  Samples& s) {
  std::vector<std::size_t> missed(plan.legs.size(), 0);
  const std::vector<std::vector<glm::dvec3>> planted_from = s.target_feet;
  ClipSampler sampler(clip);
  Pose pose = rest_pose(source.tree);
  std::vector<glm::mat4> source_world;
  std::vector<Transform> local;
  for (std::size_t k = 0; k < times.size(); ++k) {
    sampler.sample(times[k], pose);
    local_to_world(source.tree.parents, pose.local, source_world);
    transfer.pose(source_world, local);
    for (std::size_t l = 0; l < plan.legs.size(); ++l) {
      const Plan::Leg& leg = plan.legs[l];
      if (!leg.chain || leg.bones[0] < 0 || leg.bones[1] < 0 || leg.bones[2] < 0) continue;
      const auto [weight, place] = plant_at(runs[l], times, planted_from[l], k);
      if (!(weight > 0)) continue;
      const glm::dvec3 ankle(world_position(transfer.target_world()[at(leg.nodes[2])]));
      const glm::dvec3 goal = ankle + weight * (place - ankle);
      s.target_feet[l][k] = plant_leg(plan, leg, goal, local, transfer.target_world());
      if (glm::length(s.target_feet[l][k] - goal) > 1e-3 * leg.target_length) ++missed[l];
      for (std::size_t i = 0; i < 3; ++i) s.rotations[at(leg.bones[i])][k] = local[at(leg.nodes[i])].rotation;
    }
  }
  return missed;
}

bool any_rotation_differs(const std::vector<glm::quat>& keys, const glm::quat& from) {
  return std::any_of(keys.begin(), keys.end(), [&](const glm::quat& q) {
    return 1.0 - std::fabs(glm::dot(glm::dquat(q), glm::dquat(from))) > 1e-12;
  });
}

bool any_translation_differs(const std::vector<glm::vec3>& keys, const glm::vec3& from, double tolerance) {
  return std::any_of(keys.begin(), keys.end(), [&](const glm::vec3& v) { return glm::length(v - from) > tolerance; });
}

// The tracks of the mapped bones whose keys differ from their node's transform; a track whose keys
// are all equal has one key.
Result<Clip> write_tracks(const Plan& plan, const Samples& s, const std::vector<float>& times,
                          const std::string& request) {
  Clip clip;
  const double tolerance = 1e-7 * std::max(plan.report.target_hip_height, 1e-3);
  auto add = [&](Track track, int node, TrackPath path) {
    clip.tracks.push_back(std::move(track));
    clip.channels.push_back(Channel{static_cast<int>(clip.tracks.size() - 1), node, path, -1});
  };
  for (std::size_t b = 0; b < plan.setup.bones.size(); ++b) {
    const int node = plan.setup.bones[b].target;
    const Transform& rest = plan.setup.target_local[at(node)];
    const std::vector<glm::quat>& r = s.rotations[b];
    if (any_rotation_differs(r, rest.rotation)) {
      const bool still = !any_rotation_differs(r, r.front());
      Track track = still ? rotation_track({times.front()}, {r.front()}) : rotation_track(times, r);
      ANIM_TRY(space_rotation_keys(track, request));
      add(std::move(track), node, TrackPath::kRotation);
    }
    const bool moves = node == plan.setup.target_hips || plan.setup.all_translations;
    const std::vector<glm::vec3>& v = s.translations[b];
    if (moves && any_translation_differs(v, rest.translation, tolerance)) {
      const bool still = !any_translation_differs(v, v.front(), tolerance);
      add(still ? translation_track({times.front()}, {v.front()}) : translation_track(times, v), node,
          TrackPath::kTranslation);
    }
  }
  for (const Track& track : clip.tracks)
    if (auto valid = validate_track(track); !valid)
      return bad_input_error("the retargeted keys are not valid glTF: " + valid.error().message);
  return clip;
}

// ---- sources ----

struct NewClip {
  Clip clip;
  std::optional<PlayInfo> play;
  RetargetReport::Animation entry;
};

// An error of the other file names it; errors that name it already pass as they are.
template <class T>
Result<T> from_file(const std::string& label, Result<T> result) {
  if (!result && !result.error().pointer.empty()) return in_file(label, result.error());
  return result;
}

// The feet's contacts and slide (and with `fix_feet`, the legs planted): the entry's figures and the
// warnings of a slide above 1% of the leg length.
void feet(const Rig& source, Transfer& transfer, const Plan& plan, const Clip& clip, const std::vector<float>& times,
          const RetargetOptions& o, Samples& s, RetargetReport::Animation& e, std::vector<Warning>& warnings) {
  std::vector<std::vector<Run>> runs;
  for (std::size_t l = 0; l < plan.legs.size(); ++l) {
    const Plan::Leg& leg = plan.legs[l];
    runs.push_back(contact_runs(leg, times, s.source_feet[l], plan.source_up));
    RetargetReport::Foot f;
    f.name = leg.name;
    f.source_slide = largest_slide(runs[l], s.source_feet[l], plan.source_up, leg.source_length);
    f.target_slide = largest_slide(runs[l], s.target_feet[l], plan.target_up, leg.target_length);
    for (const auto& [first, last] : runs[l]) f.contact_keys += last - first + 1;
    e.feet.push_back(f);
  }
  const bool planted = std::any_of(runs.begin(), runs.end(), [](const std::vector<Run>& r) { return !r.empty(); });
  std::vector<std::size_t> missed(plan.legs.size(), 0);
  if (o.fix_feet && planted) missed = fix_feet(source, transfer, plan, clip, times, runs, s);
  if (o.fix_feet && !planted)
    warnings.push_back(make_warning(
        "'" + e.name + "': no planted foot found (an in-place clip has none): `fix_feet` changed nothing"));
  for (std::size_t l = 0; l < plan.legs.size(); ++l) {
    RetargetReport::Foot& f = e.feet[l];
    f.fixed_slide = o.fix_feet ? largest_slide(runs[l], s.target_feet[l], plan.target_up, plan.legs[l].target_length)
                               : f.target_slide;
    f.unreached_keys = missed[l];
    if (missed[l] > 0)
      warnings.push_back(make_warning("'" + e.name + "': the " + f.name + " could not reach its planted place at " +
                                      std::to_string(missed[l]) + " keys (the leg is too short there)"));
    if (f.fixed_slide > 0.01)
      warnings.push_back(make_warning("'" + e.name + "': the " + f.name + " slides " +
                                      format_quantity(100 * f.fixed_slide, 3) + "% of the leg length while planted (" +
                                      format_quantity(100 * f.source_slide, 3) + "% in the source)" +
                                      (o.fix_feet ? "" : ": `fix_feet` plants it")));
  }
}

Result<NewClip> retarget_clip(const Rig& source, Transfer& transfer, const Plan& plan, int index,
                              const RetargetOptions& o, std::vector<Warning>& warnings) {
  NewClip out;
  ANIM_TRY_ASSIGN(const Clip clip, from_file(source.label, read_clip(*source.doc, index)));
  ANIM_TRY_ASSIGN(out.play, from_file(source.label, read_play_info(*source.doc, index)));
  RetargetReport::Animation& e = out.entry;
  e.source_file = source.label;
  e.source_name = animation_label(*source.doc, index);
  e.name = o.name.empty() ? clip.name : o.name;
  const std::string request = "the retarget of " + e.source_name + " of " + source.label;
  ANIM_TRY_ASSIGN(const std::vector<float> times, key_times(clip, o.fps, request));
  ANIM_TRY(check_key_budget(static_cast<double>(times.size()),
                            static_cast<double>(times.size()) * 2.0 * static_cast<double>(plan.setup.bones.size()),
                            request, ErrorCode::kUnsupported));
  Samples samples = sample_clip(source, transfer, plan, clip, times);
  feet(source, transfer, plan, clip, times, o, samples, e, warnings);
  ANIM_TRY_ASSIGN(out.clip, write_tracks(plan, samples, times, request));
  out.clip.name = e.name;
  e.keys = times.size();
  e.duration_s = static_cast<double>(times.back()) - times.front();
  for (std::size_t b = 0; b < plan.setup.bones.size(); ++b) {
    e.bones.push_back({plan.bone_names[b], transfer.swing_deg(b), samples.max_direction_deg[b]});
    e.max_direction_deg = std::max(e.max_direction_deg, samples.max_direction_deg[b]);
  }
  return out;
}

Result<void> retarget_source(const Rig& target, const RetargetSource& src, const RetargetOptions& o,
                             RetargetReport& report, std::vector<NewClip>& clips) {
  if (!src.document) return usage_error("`sources`: a source without a document");
  ANIM_TRY_ASSIGN(const Rig source,
                  from_file(src.label, read_rig(*src.document, src.label, o.source_rest, "source_rest")));
  Mapping m;
  if (o.map) {
    ANIM_TRY_ASSIGN(m, given_map(target, source, *o.map));
  } else {
    m = automatic_map(target, source);
  }
  ANIM_TRY(check_core(target, source, m));
  ANIM_TRY_ASSIGN(Plan plan, make_plan(target, source, m, o, report.warnings));
  Transfer transfer(plan.setup);
  auto selected = select_animations(*src.document, src.animation);
  if (!selected) return in_file(src.label, selected.error());
  if (selected->empty()) return usage_error(src.label + " has no animations to retarget");
  for (const int index : *selected) {
    ANIM_TRY_ASSIGN(NewClip clip, retarget_clip(source, transfer, plan, index, o, report.warnings));
    clips.push_back(std::move(clip));
  }
  report.sources.push_back(std::move(plan.report));
  return {};
}

// Where each new clip goes: a new animation, or (with `replace`) the one of its name.
Result<std::vector<int>> destinations(const Document& doc, const std::vector<NewClip>& clips,
                                      const RetargetOptions& o) {
  if (!o.name.empty() && clips.size() > 1)
    return usage_error("`name` names one clip, and the sources give " + std::to_string(clips.size()) +
                       ": leave it out to keep the source animations' names");
  std::set<std::string> seen;
  std::vector<int> out;
  for (const NewClip& c : clips) {
    const std::string& name = c.clip.name;
    if (!name.empty() && !seen.insert(name).second)
      return usage_error("two retargeted clips would be named '" + name +
                         "': retarget them in separate runs with `name`");
    int existing = -1;
    for (std::size_t a = 0; a < count_of(doc.json, "animations"); ++a)
      if (!name.empty() && doc.json["animations"][a].value("name", std::string()) == name)
        existing = static_cast<int>(a);
    if (existing >= 0 && !o.replace)
      return usage_error("the character has an animation named '" + name + "' already: give `replace` to replace it",
                         pointer_to("animations", at(existing)));
    out.push_back(existing);
  }
  return out;
}

}  // namespace

Result<RetargetReport> retarget(Document& doc, const RetargetOptions& options) {
  if (options.sources.empty()) return usage_error("`sources`: no motion to retarget");
  ANIM_TRY_ASSIGN(const Rig target, read_rig(doc, "the character", options.target_rest, "target_rest"));
  RetargetReport report;
  std::vector<NewClip> clips;
  for (const RetargetSource& source : options.sources)
    ANIM_TRY(retarget_source(target, source, options, report, clips));
  ANIM_TRY_ASSIGN(const std::vector<int> where, destinations(doc, clips, options));
  for (std::size_t i = 0; i < clips.size(); ++i) {
    int index = where[i];
    if (index >= 0) {
      write_clip(doc, index, clips[i].clip);
    } else {
      index = append_clip(doc, clips[i].clip);
    }
    if (clips[i].play) write_play_info(doc, index, *clips[i].play);
    clips[i].entry.index = index;
    report.animations.push_back(std::move(clips[i].entry));
  }
  return report;
}

std::string retarget_report_json(const RetargetReport& report) {
  Json json = Json::object();
  Json sources = Json::array();
  for (const RetargetReport::Source& s : report.sources) {
    Json map = Json::array();
    for (const RetargetReport::Pair& p : s.map)
      map.push_back(Json::object({{"target", p.target_name},
                                  {"target_node", p.target},
                                  {"source", p.source_name},
                                  {"source_node", p.source},
                                  {"bone", p.bone},
                                  {"by", p.how}}));
    sources.push_back(Json::object({{"file", s.file},
                                    {"map", std::move(map)},
                                    {"unmapped", s.unmapped},
                                    {"source_rest", s.source_rest},
                                    {"target_rest", s.target_rest},
                                    {"source_facing_off_axis_deg", s.source_facing_deg},
                                    {"target_facing_off_axis_deg", s.target_facing_deg},
                                    {"hips_scale", s.hips_scale},
                                    {"source_hip_height", s.source_hip_height},
                                    {"target_hip_height", s.target_hip_height},
                                    {"translations", s.all_translations ? "every bone" : "hips"}}));
  }
  json["sources"] = std::move(sources);
  Json animations = Json::array();
  for (const RetargetReport::Animation& a : report.animations) {
    Json bones = Json::array();
    for (const RetargetReport::Bone& b : a.bones)
      bones.push_back(Json::object(
          {{"joint", b.target_name},
           {"rest_swing_deg", b.swing_deg},
           {"max_direction_difference_deg", b.max_direction_deg < 0 ? Json(nullptr) : Json(b.max_direction_deg)}}));
    Json feet = Json::array();
    for (const RetargetReport::Foot& f : a.feet)
      feet.push_back(Json::object({{"foot", f.name},
                                   {"contact_keys", f.contact_keys},
                                   {"source_slide_of_leg", f.source_slide},
                                   {"target_slide_of_leg", f.target_slide},
                                   {"fixed_slide_of_leg", f.fixed_slide},
                                   {"unreached_keys", f.unreached_keys}}));
    animations.push_back(Json::object({{"name", a.name},
                                       {"index", a.index},
                                       {"source_file", a.source_file},
                                       {"source_animation", a.source_name},
                                       {"keys", a.keys},
                                       {"duration_s", a.duration_s},
                                       {"max_direction_difference_deg", a.max_direction_deg},
                                       {"bones", std::move(bones)},
                                       {"feet", std::move(feet)}}));
  }
  json["animations"] = std::move(animations);
  return json.dump(2) + "\n";
}

std::vector<std::string> retarget_report_lines(const RetargetReport& report) {
  std::vector<std::string> lines;
  for (const RetargetReport::Source& s : report.sources) {
    lines.push_back("from " + s.file + ": rests " + s.source_rest + " -> " + s.target_rest + ", hips scale " +
                    format_quantity(s.hips_scale, 4) + " (hip heights " + format_quantity(s.source_hip_height, 4) +
                    " -> " + format_quantity(s.target_hip_height, 4) +
                    "), translations: " + (s.all_translations ? "every bone (equal bone lengths)" : "hips only"));
    for (const RetargetReport::Pair& p : s.map)
      lines.push_back("  " + p.target_name + " <- " + p.source_name + (p.bone.empty() ? "" : " (" + p.bone + ")") +
                      " by " + p.how);
  }
  for (const RetargetReport::Animation& a : report.animations) {
    std::string feet;
    for (const RetargetReport::Foot& f : a.feet)
      feet += ", " + f.name + " slide " + format_quantity(100 * f.fixed_slide, 3) + "% of the leg";
    lines.push_back("'" + a.name + "' (#" + std::to_string(a.index) + ") from " + a.source_name + " of " +
                    a.source_file + ": " + std::to_string(a.keys) + " keys over " + format_seconds(a.duration_s) +
                    ", segment directions within " + format_quantity(a.max_direction_deg, 3) + " deg" + feet);
  }
  return lines;
}

}  // namespace anim
