// Left/right mirroring of a pose: which joints are mirror partners (by name), and how a partner's
// local transform becomes a joint's local transform in the pose reflected across a plane.
// Invariants: the pairing is symmetric (pair[pair[i]] == i) and a joint without a partner is its
// own; the mapping is linear in each key's values and tangents, so it is applied key by key and
// keeps every interpolation exact; mirroring twice is the identity.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "libanim/core/result.h"
#include "libanim/math/transform.h"
#include "libanim/track/track.h"

namespace anim {

// The plane of reflection, through the origin of world (scene) space, named by its normal axis.
enum class MirrorPlane { kX, kY, kZ };

// "L_*=R_*": a name matching `left` pairs with the name `right` where each '*' takes the text the
// matching '*' of `left` matched (and the other way round). Only '*' is special.
struct PairRule {
  std::string left;
  std::string right;
};

// Parses "LEFT=RIGHT". kUsage when there is no '=', a side is empty, the sides differ in their
// number of '*', or the sides are equal.
Result<PairRule> parse_pair_rule(const std::string& text);

// The usual conventions, tried in this order: *Left*=*Right*, *left*=*right*, *LEFT*=*RIGHT*,
// *_L=*_R, *_l=*_r, *.L=*.R, *.l=*.r, L_*=R_*, l_*=r_*, *_L_*=*_R_*.
std::vector<PairRule> default_pair_rules();

// Partner of every name: the first rule whose one side matches gives the partner's name; the
// partner is the node with exactly that name, or else the only node whose name equals it once a
// trailing index ("_06", ".001", "_12") is ignored on both (exporters number joints in node order,
// so b_LeftArm_09 pairs with b_RightArm_06). Unnamed, unmatched or non-mutual names pair with
// themselves.
std::vector<int> pair_by_name(const std::vector<std::string>& names, const std::vector<PairRule>& rules);

// How one joint's local transform is made from its partner's in the mirrored pose:
//   rotation'    = left * rotation_partner * right
//   translation' = translation * translation_partner
//   scale' = scale_partner, weights' = weights_partner.
// With C_i = Rot(W_partner)^T * Reflect * Rot(W_i) built from world rest rotations (a reflection
// expressed in the joint's own frame), local'_i = C_parent^-1 * local_partner * C_i: the partner's
// motion relative to its rest, reflected, applied to this joint's rest. Exact when the rest pose is
// symmetric across the plane and partners' parents are partners; scale is kept as it is, which is
// exact for uniform scale and for planes aligned with the joint's axes.
struct JointMirror {
  glm::quat left{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat right{1.0f, 0.0f, 0.0f, 0.0f};
  glm::mat3 translation{1.0f};
};

// The mirror of joint `node`: parents (-1 for roots), world rest rotation of every node, pair as
// pair_by_name returns it.
JointMirror joint_mirror(const std::vector<int>& parents, const std::vector<glm::quat>& world_rotation,
                         const std::vector<int>& pair, MirrorPlane plane, int node);

// Maps every value and tangent of a partner's track of `path` into this joint's (translations and
// rotations; scale and weights unchanged).
void mirror_track_values(const JointMirror& mirror, TrackPath path, Track& track);

// The same map on one local transform.
Transform mirror_local(const JointMirror& mirror, const Transform& partner_local);

}  // namespace anim
