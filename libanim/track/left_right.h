// Left/right mirroring of a pose: which joints are mirror partners (by name and by the skeleton's
// structure), and how a partner's
// local transform becomes a joint's local transform in the pose reflected across a plane.
// Invariants: the pairing is symmetric (pair[pair[i]] == i) and a joint without a partner is its
// own; the mapping is linear in each key's values and tangents, so it is applied key by key and
// keeps every interpolation exact; mirroring twice is the identity.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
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

// The usual conventions, tried in this order: *Left*=*Right*, *left*=*right*, *LEFT*=*RIGHT*,
// *_L=*_R, *_l=*_r, *.L=*.R, *.l=*.r, L_*=R_*, l_*=r_*, *_L_*=*_R_*.
std::vector<PairRule> default_pair_rules();

// Partner of every name: the first rule whose one side matches gives the partner's name; the
// partner is the node with exactly that name, or else the only node whose name equals it once a
// trailing index ("_06", ".001", "_12") is ignored on both (exporters number joints in node order,
// so b_LeftArm_09 pairs with b_RightArm_06). Unnamed, unmatched or non-mutual names pair with
// themselves.
std::vector<int> pair_by_name(const std::vector<std::string>& names, const std::vector<PairRule>& rules);

// Partners' bone lengths and mirrored rest offsets must agree within this fraction of the rig's
// size (the diagonal of the bounding box of every node's rest origin, in the file's units): 1%.
inline constexpr float kPartnerTolerance = 0.01f;

// A rest pose whose partners are mirror images within this fraction of the rig's size counts as
// symmetric: 1e-4 (float noise in world origins is about 1e-6 of the size).
inline constexpr float kSymmetricRest = 1e-4f;

// Look-alike sibling comparisons one pairing may make (bounded work on a hostile file of 10^5
// siblings); past it the pairing refuses and asks for --pair.
inline constexpr std::size_t kMaxPairComparisons = std::size_t{1} << 24;

struct PairingInput {
  std::vector<int> parents;                 // -1 for scene roots; a forest (no cycles)
  std::vector<glm::vec3> rest_position;     // world rest origin of every node
  std::vector<int> by_name;                 // pair_by_name's answer (or every node its own)
  std::vector<std::pair<int, int>> forced;  // --pair A=B: partners no evidence overrides
  MirrorPlane plane = MirrorPlane::kX;
};

struct Pairing {
  std::vector<int> pair;   // symmetric, pair[i] == i for a joint without a partner
  float size = 0.0f;       // the rig's size (see kPartnerTolerance)
  float tolerance = 0.0f;  // kPartnerTolerance * size
  // Pairs the names proposed and the structure replaced: the joint, its partner by name, and why
  // the structure left both without a partner (empty when it paired them with others).
  struct NameOverride {
    int node = -1;
    int by_name = -1;
    std::string why;
  };
  std::vector<NameOverride> name_overrides;
  // Joints under partner parents that have no look-alike under the other parent.
  std::vector<int> unmatched;
};

// Partners by structure: the children of a joint without a partner pair among themselves (or have
// none), the children of partners pair across them; partners have bone lengths (distance to the
// parent's rest origin) equal within the tolerance. Among the candidates that leaves, the evidence
// is taken in this order, each step deciding the joints it leaves with one choice: mirror-image rest
// offsets from the parents (the plane's normal is the world axis; a joint whose offset lies in the
// plane is its own partner), equal subtree shape, the only candidate of equal length, the name
// pairing. So when names and structure disagree, structure wins (name_overrides lists them, also
// when the structure gives them no partner: bones of other lengths, offsets in the plane, parents
// not partners). A joint on the plane pairs only with a look-alike of the same subtree shape.
// Forced pairs are taken as given. `label` names a node in messages.
// Errors (kUsage, they ask for --pair): joints with several candidates that no evidence separates;
// more than kMaxPairComparisons comparisons; a forced pair naming one node twice.
Result<Pairing> pair_joints(const PairingInput& input, const std::function<std::string(int)>& label);

// How far a rest pose is from symmetric for the given nodes: the plane the rig is symmetric about
// (the median of partners' midpoints along the normal), and the largest distance between a node's
// rest origin and its partner's reflected across that plane.
struct RestAsymmetry {
  float plane_offset = 0.0f;  // along the normal, from the world origin
  float largest = 0.0f;
  int node = -1;  // where the largest is (-1: no node)
};
RestAsymmetry rest_asymmetry(const std::vector<glm::vec3>& rest_position, const std::vector<int>& pair,
                             MirrorPlane plane, const std::vector<int>& nodes);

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
