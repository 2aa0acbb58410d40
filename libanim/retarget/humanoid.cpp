// Human bones from names and from the rest pose's structure.
#include "libanim/retarget/humanoid.h"

#include <algorithm>
#include <cctype>
#include <utility>

namespace anim {
namespace {

constexpr std::array<const char*, kHumanBoneCount> kVrmNames = {
    "hips",          "spine",         "chest",        "upperChest",   "neck",          "head",
    "leftShoulder",  "leftUpperArm",  "leftLowerArm", "leftHand",     "rightShoulder", "rightUpperArm",
    "rightLowerArm", "rightHand",     "leftUpperLeg", "leftLowerLeg", "leftFoot",      "leftToes",
    "rightUpperLeg", "rightLowerLeg", "rightFoot",    "rightToes"};

HumanBone bone_at(std::size_t i) { return static_cast<HumanBone>(i); }
std::size_t slot(HumanBone bone) { return static_cast<std::size_t>(bone); }

enum class Side { kNone, kLeft, kRight };

// The limb bones of one side, by their left-side name; the right side is mirrored().
struct Word {
  const char* word;
  HumanBone bone;  // left side for limbs
};
// Lower-case words without separators, as the schemes spell them.
constexpr Word kCentreWords[] = {
    {"hips", HumanBone::kHips},          {"hip", HumanBone::kHips},         {"pelvis", HumanBone::kHips},
    {"lowerback", HumanBone::kSpine},    {"abdomen", HumanBone::kSpine},    {"abdomenlower", HumanBone::kSpine},
    {"abdomenupper", HumanBone::kSpine}, {"chest", HumanBone::kSpine},      {"chestlower", HumanBone::kSpine},
    {"chestupper", HumanBone::kSpine},   {"upperchest", HumanBone::kSpine}, {"torso", HumanBone::kSpine},
    {"head", HumanBone::kHead},
};
constexpr Word kSideWords[] = {
    {"shoulder", HumanBone::kLeftShoulder},
    {"clavicle", HumanBone::kLeftShoulder},
    {"collar", HumanBone::kLeftShoulder},
    {"upperarm", HumanBone::kLeftUpperArm},
    {"arm", HumanBone::kLeftUpperArm},
    {"uparm", HumanBone::kLeftUpperArm},
    {"shldr", HumanBone::kLeftUpperArm},
    {"shldrbend", HumanBone::kLeftUpperArm},
    {"lowerarm", HumanBone::kLeftLowerArm},
    {"forearm", HumanBone::kLeftLowerArm},
    {"forearmbend", HumanBone::kLeftLowerArm},
    {"lowarm", HumanBone::kLeftLowerArm},
    {"elbow", HumanBone::kLeftLowerArm},
    {"hand", HumanBone::kLeftHand},
    {"wrist", HumanBone::kLeftHand},
    {"upperleg", HumanBone::kLeftUpperLeg},
    {"upleg", HumanBone::kLeftUpperLeg},
    {"thigh", HumanBone::kLeftUpperLeg},
    {"thighbend", HumanBone::kLeftUpperLeg},
    {"lowerleg", HumanBone::kLeftLowerLeg},
    {"leg", HumanBone::kLeftLowerLeg},
    {"lowleg", HumanBone::kLeftLowerLeg},
    {"shin", HumanBone::kLeftLowerLeg},
    {"calf", HumanBone::kLeftLowerLeg},
    {"knee", HumanBone::kLeftLowerLeg},
    {"foot", HumanBone::kLeftFoot},
    {"ankle", HumanBone::kLeftFoot},
    {"toes", HumanBone::kLeftToes},
    {"toe", HumanBone::kLeftToes},
    {"toebase", HumanBone::kLeftToes},
    {"ball", HumanBone::kLeftToes},
};

bool is_separator(char c) { return c == '_' || c == '.' || c == '-' || c == ' '; }
char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }
bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool is_lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

std::string lowered(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), lower);
  return out;
}

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }
bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

// The side a name gives and the name without it (still with its case and separators).
std::pair<Side, std::string> split_side(std::string_view name) {
  const std::string low = lowered(name);
  for (const auto& [word, side] : {std::pair{"left", Side::kLeft}, std::pair{"right", Side::kRight}}) {
    const std::string_view w = word;
    if (starts_with(low, w)) return {side, std::string(name.substr(w.size()))};
    if (ends_with(low, w)) return {side, std::string(name.substr(0, name.size() - w.size()))};
  }
  if (name.size() >= 3) {
    const char first = low[0], last = low[low.size() - 1];
    if ((first == 'l' || first == 'r') && is_separator(name[1]))
      return {first == 'l' ? Side::kLeft : Side::kRight, std::string(name.substr(2))};
    if ((last == 'l' || last == 'r') && is_separator(name[name.size() - 2]))
      return {last == 'l' ? Side::kLeft : Side::kRight, std::string(name.substr(0, name.size() - 2))};
    // DAZ and Poser: "lShldr", "rThigh"; and "UpperArmL".
    if ((name[0] == 'l' || name[0] == 'r') && is_upper(name[1]))
      return {name[0] == 'l' ? Side::kLeft : Side::kRight, std::string(name.substr(1))};
    if ((name.back() == 'L' || name.back() == 'R') && is_lower(name[name.size() - 2]))
      return {name.back() == 'L' ? Side::kLeft : Side::kRight, std::string(name.substr(0, name.size() - 1))};
  }
  return {Side::kNone, std::string(name)};
}

// Lower case, separators dropped.
std::string word_of(std::string_view text) {
  std::string out;
  for (const char c : text)
    if (!is_separator(c)) out.push_back(lower(c));
  return out;
}

// "spine2" -> "spine"; "spine" -> "spine" (a trailing number numbers a chain of equal bones).
std::string without_number(const std::string& word) {
  std::size_t end = word.size();
  while (end > 0 && is_digit(word[end - 1])) --end;
  return word.substr(0, end);
}

std::optional<HumanBone> centre_bone(const std::string& word) {
  const std::string base = without_number(word);
  if (base == "spine" || base == "neck") return base == "spine" ? HumanBone::kSpine : HumanBone::kNeck;
  for (const Word& w : kCentreWords)
    if (word == w.word || (base == w.word && base != "head" && base != "hips" && base != "hip")) return w.bone;
  return std::nullopt;
}

// ---- structure ----

struct Tree {
  std::vector<std::vector<int>> children;
  std::vector<int> depth;
  std::vector<int> size;  // joints in the subtree
};

Tree tree_of(const RigJoints& rig) {
  const std::size_t n = rig.parents.size();
  Tree tree{std::vector<std::vector<int>>(n), std::vector<int>(n, 0), std::vector<int>(n, 1)};
  for (std::size_t j = 0; j < n; ++j)
    if (rig.parents[j] >= 0) tree.children[static_cast<std::size_t>(rig.parents[j])].push_back(static_cast<int>(j));
  for (std::size_t j = 0; j < n; ++j) {
    int d = 0;
    for (int p = rig.parents[j]; p >= 0 && d <= static_cast<int>(n); p = rig.parents[static_cast<std::size_t>(p)]) ++d;
    tree.depth[j] = d;
  }
  // Subtree sizes, deepest first.
  std::vector<int> order(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<int>(j);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return tree.depth[a] > tree.depth[b]; });
  for (const int j : order)
    if (rig.parents[static_cast<std::size_t>(j)] >= 0)
      tree.size[static_cast<std::size_t>(rig.parents[static_cast<std::size_t>(j)])] += tree.size[j];
  return tree;
}

std::vector<int> subtree(const Tree& tree, int root) {
  std::vector<int> out{root};
  for (std::size_t i = 0; i < out.size(); ++i)
    for (const int c : tree.children[static_cast<std::size_t>(out[i])]) out.push_back(c);
  return out;
}

// The path from `from` down to its descendant `to`, both included.
std::vector<int> path_down(const RigJoints& rig, int from, int to) {
  std::vector<int> path;
  for (int j = to; j >= 0; j = rig.parents[static_cast<std::size_t>(j)]) {
    path.push_back(j);
    if (j == from) break;
    if (path.size() > rig.parents.size()) return {};
  }
  if (path.empty() || path.back() != from) return {};
  std::reverse(path.begin(), path.end());
  return path;
}

bool is_below(const RigJoints& rig, int joint, int ancestor) { return !path_down(rig, ancestor, joint).empty(); }

float y_of(const RigJoints& rig, int j) { return rig.rest_positions[static_cast<std::size_t>(j)].y; }

int structural_hips(const Tree& tree) {
  int best = -1;
  for (int need = 2; need >= 1 && best < 0; --need)
    for (std::size_t j = 0; j < tree.children.size(); ++j) {
      const auto branches = std::count_if(tree.children[j].begin(), tree.children[j].end(),
                                          [&](int c) { return tree.size[static_cast<std::size_t>(c)] >= need; });
      if (branches >= 3 && (best < 0 || tree.depth[j] < tree.depth[static_cast<std::size_t>(best)]))
        best = static_cast<int>(j);
    }
  return best;
}

// The chain of a limb from its branch: the path to the branch's deepest joint (the lowest of equals).
std::vector<int> limb_chain(const RigJoints& rig, const Tree& tree, int branch) {
  int end = branch;
  for (const int j : subtree(tree, branch)) {
    const int dj = tree.depth[static_cast<std::size_t>(j)], de = tree.depth[static_cast<std::size_t>(end)];
    if (dj > de || (dj == de && y_of(rig, j) < y_of(rig, end))) end = j;
  }
  return path_down(rig, branch, end);
}

// The index in `chain` of the upper bone: the start of the longest pair of consecutive segments.
std::size_t upper_bone_index(const RigJoints& rig, const std::vector<int>& chain) {
  auto segment = [&](std::size_t i) {
    return glm::length(rig.rest_positions[static_cast<std::size_t>(chain[i + 1])] -
                       rig.rest_positions[static_cast<std::size_t>(chain[i])]);
  };
  std::size_t best = 0;
  float best_length = -1.0f;
  for (std::size_t i = 0; i + 2 < chain.size(); ++i)
    if (const float l = segment(i) + segment(i + 1); l > best_length) {
      best_length = l;
      best = i;
    }
  return best;
}

class RoleFinder {
 public:
  RoleFinder(const RigJoints& rig, const HumanRoles& given)
      : rig_(rig), tree_(tree_of(rig)), used_(rig.parents.size()) {
    for (std::size_t b = 0; b < kHumanBoneCount; ++b)
      if (given[b] >= 0 && given[b] < static_cast<int>(rig.parents.size()))
        set(bone_at(b), given[b], RoleOrigin::kGiven);
  }

  HumanRolesFound find() {
    from_names();
    from_structure();
    return found_;
  }

 private:
  int role(HumanBone bone) const { return found_.roles[slot(bone)]; }
  void set(HumanBone bone, int joint, RoleOrigin origin) {
    if (role(bone) >= 0 || joint < 0 || used_[static_cast<std::size_t>(joint)]) return;
    found_.roles[slot(bone)] = joint;
    found_.origin[slot(bone)] = origin;
    used_[static_cast<std::size_t>(joint)] = true;
  }

  void from_names() {
    std::array<int, kHumanBoneCount> pick = kNoRoles;
    for (std::size_t j = 0; j < rig_.names.size(); ++j) {
      const std::optional<HumanBone> bone = human_bone_from_name(rig_.names[j]);
      if (!bone || *bone == HumanBone::kSpine) continue;  // the chain places spine bones (from_structure)
      int& p = pick[slot(*bone)];
      if (p < 0 || tree_.depth[j] < tree_.depth[static_cast<std::size_t>(p)]) p = static_cast<int>(j);
    }
    for (std::size_t b = 0; b < kHumanBoneCount; ++b) set(bone_at(b), pick[b], RoleOrigin::kName);
  }

  glm::vec3 position(int j) const { return rig_.rest_positions[static_cast<std::size_t>(j)]; }

  // The child of `hips` whose subtree holds `joint`; -1 when none does.
  int branch_holding(int hips, int joint) const {
    if (joint < 0) return -1;
    for (const int c : tree_.children[static_cast<std::size_t>(hips)])
      if (is_below(rig_, joint, c)) return c;
    return -1;
  }

  float extreme_y(int branch, bool highest) const {
    float y = y_of(rig_, branch);
    for (const int j : subtree(tree_, branch)) y = highest ? std::max(y, y_of(rig_, j)) : std::min(y, y_of(rig_, j));
    return y;
  }

  void from_structure() {
    set(HumanBone::kHips, structural_hips(tree_), RoleOrigin::kStructure);
    const int hips = role(HumanBone::kHips);
    if (hips < 0) return;
    const std::vector<int>& kids = tree_.children[static_cast<std::size_t>(hips)];
    int spine = branch_holding(hips, role(HumanBone::kHead));
    if (spine < 0)
      for (const int c : kids)
        if (spine < 0 || extreme_y(c, true) > extreme_y(spine, true)) spine = c;
    if (spine < 0) return;
    std::vector<int> legs;
    for (const int c : kids)
      if (c != spine) legs.push_back(c);
    std::stable_sort(legs.begin(), legs.end(), [&](int a, int b) { return extreme_y(a, false) < extreme_y(b, false); });
    if (legs.size() > 2) legs.resize(2);
    const glm::vec3 left = left_axis(legs);
    place_limbs(legs, left, true);
    const std::vector<int> path = spine_path(hips, spine);
    place_limbs(arm_branches(path), left, false);
    place_head_and_spine(path);
  }

  // Left: up x forward, forward from the legs' toes (glTF's +Z where there are none).
  glm::vec3 left_axis(const std::vector<int>& legs) const {
    glm::vec3 forward(0.0f);
    for (const int leg : legs) {
      const std::vector<int> chain = limb_chain(rig_, tree_, leg);
      const std::size_t u = upper_bone_index(rig_, chain);
      if (u + 3 < chain.size()) forward += position(chain[u + 3]) - position(chain[u + 2]);
    }
    forward.y = 0.0f;
    if (glm::length(forward) < 1e-6f) forward = glm::vec3(0.0f, 0.0f, 1.0f);
    return glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), glm::normalize(forward)));
  }

  void place_limbs(std::vector<int> branches, const glm::vec3& left, bool legs) {
    if (branches.size() != 2) return;
    const glm::vec3 origin = position(role(HumanBone::kHips));
    if (glm::dot(position(branches[0]) - origin, left) < glm::dot(position(branches[1]) - origin, left))
      std::swap(branches[0], branches[1]);
    for (int side = 0; side < 2; ++side) {
      const std::vector<int> chain = limb_chain(rig_, tree_, branches[static_cast<std::size_t>(side)]);
      if (chain.size() < 3) continue;
      const std::size_t u = upper_bone_index(rig_, chain);
      auto bone = [&](HumanBone b) { return side == 0 ? b : mirrored(b); };
      auto at = [&](std::size_t i) { return i < chain.size() ? chain[i] : -1; };
      if (legs) {
        set(bone(HumanBone::kLeftUpperLeg), at(u), RoleOrigin::kStructure);
        set(bone(HumanBone::kLeftLowerLeg), at(u + 1), RoleOrigin::kStructure);
        set(bone(HumanBone::kLeftFoot), at(u + 2), RoleOrigin::kStructure);
        set(bone(HumanBone::kLeftToes), at(u + 3), RoleOrigin::kStructure);
      } else {
        if (u > 0) set(bone(HumanBone::kLeftShoulder), at(u - 1), RoleOrigin::kStructure);
        set(bone(HumanBone::kLeftUpperArm), at(u), RoleOrigin::kStructure);
        set(bone(HumanBone::kLeftLowerArm), at(u + 1), RoleOrigin::kStructure);
        set(bone(HumanBone::kLeftHand), at(u + 2), RoleOrigin::kStructure);
      }
    }
  }

  // From the hips to the head (named), else to the highest joint of the spine branch.
  std::vector<int> spine_path(int hips, int spine) const {
    int top = role(HumanBone::kHead);
    if (top < 0 || !is_below(rig_, top, spine)) {
      top = spine;
      for (const int j : subtree(tree_, spine))
        if (y_of(rig_, j) > y_of(rig_, top)) top = j;
    }
    return path_down(rig_, hips, top);
  }

  // The two largest branches off the spine path (not the path itself), in path order.
  std::vector<int> arm_branches(const std::vector<int>& path) const {
    std::vector<int> branches;
    for (std::size_t i = 1; i < path.size(); ++i)
      for (const int c : tree_.children[static_cast<std::size_t>(path[i])])
        if (i + 1 >= path.size() || c != path[i + 1]) branches.push_back(c);
    std::stable_sort(branches.begin(), branches.end(), [&](int a, int b) {
      return tree_.size[static_cast<std::size_t>(a)] > tree_.size[static_cast<std::size_t>(b)];
    });
    if (branches.size() > 2) branches.resize(2);
    return branches;
  }

  void place_head_and_spine(const std::vector<int>& path) {
    if (path.size() < 2) return;
    // Where the arms leave the path (its highest joint with an arm under it).
    std::size_t fork = 0;
    for (std::size_t i = 1; i < path.size(); ++i)
      for (const HumanBone arm : {HumanBone::kLeftUpperArm, HumanBone::kRightUpperArm})
        if (role(arm) >= 0 && is_below(rig_, role(arm), path[i]) &&
            (i + 1 >= path.size() || !is_below(rig_, role(arm), path[i + 1])))
          fork = std::max(fork, i);
    const std::size_t above = path.size() - 1 - fork;
    if (fork > 0 && above >= 1) {
      if (above >= 3) {
        set(HumanBone::kNeck, path[fork + 1], RoleOrigin::kStructure);
        set(HumanBone::kHead, path[path.size() - 2], RoleOrigin::kStructure);
      } else {
        if (above == 2) set(HumanBone::kNeck, path[fork + 1], RoleOrigin::kStructure);
        set(HumanBone::kHead, path.back(), RoleOrigin::kStructure);
      }
    }
    // The spine bones: between the hips and the neck (or the head).
    const int top = role(HumanBone::kNeck) >= 0 ? role(HumanBone::kNeck) : role(HumanBone::kHead);
    const std::vector<int> chain = top >= 0 ? path_down(rig_, role(HumanBone::kHips), top) : std::vector<int>{};
    if (chain.size() < 3) return;
    const std::size_t k = chain.size() - 2;  // joints strictly between
    set(HumanBone::kSpine, chain[1], RoleOrigin::kStructure);
    if (k == 2) set(HumanBone::kChest, chain[2], RoleOrigin::kStructure);
    if (k >= 3) {
      set(HumanBone::kChest, chain[k - 1], RoleOrigin::kStructure);
      set(HumanBone::kUpperChest, chain[k], RoleOrigin::kStructure);
    }
  }

  const RigJoints& rig_;
  Tree tree_;
  std::vector<bool> used_;
  HumanRolesFound found_;
};

}  // namespace

const char* human_bone_name(HumanBone bone) { return kVrmNames[slot(bone)]; }

std::optional<HumanBone> human_bone_from_vrm_name(std::string_view name) {
  for (std::size_t b = 0; b < kHumanBoneCount; ++b)
    if (name == kVrmNames[b]) return bone_at(b);
  return std::nullopt;
}

bool is_core(HumanBone bone) {
  switch (bone) {
    case HumanBone::kChest:
    case HumanBone::kUpperChest:
    case HumanBone::kNeck:
    case HumanBone::kLeftShoulder:
    case HumanBone::kRightShoulder:
    case HumanBone::kLeftToes:
    case HumanBone::kRightToes:
      return false;
    default:
      return true;
  }
}

HumanBone mirrored(HumanBone bone) {
  const std::size_t b = slot(bone);
  const std::size_t left_arm = slot(HumanBone::kLeftShoulder), right_arm = slot(HumanBone::kRightShoulder);
  const std::size_t left_leg = slot(HumanBone::kLeftUpperLeg), right_leg = slot(HumanBone::kRightUpperLeg);
  if (b >= left_arm && b < right_arm) return bone_at(b + 4);
  if (b >= right_arm && b < left_leg) return bone_at(b - 4);
  if (b >= left_leg && b < right_leg) return bone_at(b + 4);
  if (b >= right_leg) return bone_at(b - 4);
  return bone;
}

std::string_view strip_name_prefix(std::string_view name) {
  const std::size_t cut = name.find_last_of(":|");
  return cut == std::string_view::npos ? name : name.substr(cut + 1);
}

std::optional<HumanBone> human_bone_from_name(std::string_view name) {
  const std::string_view stripped = strip_name_prefix(name);
  if (stripped.empty()) return std::nullopt;
  const auto [side, rest] = split_side(stripped);
  const std::string word = word_of(rest);
  if (side == Side::kNone) return centre_bone(word_of(stripped));
  for (const Word& w : kSideWords)
    if (word == w.word) return side == Side::kLeft ? w.bone : mirrored(w.bone);
  return std::nullopt;
}

HumanRolesFound find_human_roles(const RigJoints& rig, const HumanRoles& given) {
  return RoleFinder(rig, given).find();
}

}  // namespace anim
