// Left/right partner names and the reflection of local transforms across a plane.
#include "libanim/track/left_right.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace anim {
namespace {

// Matches a pattern whose only special character is '*', capturing what each '*' matched (the
// leftmost, shortest match for each in turn).
bool star_match(const std::string& p, std::size_t pi, const std::string& s, std::size_t si,
                std::vector<std::string>& captures) {
  if (pi == p.size()) return si == s.size();
  if (p[pi] != '*') return si < s.size() && p[pi] == s[si] && star_match(p, pi + 1, s, si + 1, captures);
  for (std::size_t len = 0; si + len <= s.size(); ++len) {
    captures.push_back(s.substr(si, len));
    if (star_match(p, pi + 1, s, si + len, captures)) return true;
    captures.pop_back();
  }
  return false;
}

std::string fill_stars(const std::string& p, const std::vector<std::string>& captures) {
  std::string out;
  std::size_t k = 0;
  for (const char c : p) {
    if (c == '*') {
      out += captures[k++];
    } else {
      out += c;
    }
  }
  return out;
}

// The name without a trailing index: "b_LeftArm_09" -> "b_LeftArm", "Bone.001" -> "Bone".
std::string without_index(const std::string& name) {
  std::size_t end = name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(name[end - 1]))) --end;
  if (end == name.size() || end == 0 || (name[end - 1] != '_' && name[end - 1] != '.')) return name;
  return name.substr(0, end - 1);
}

glm::quat plane_turn(MirrorPlane plane) {
  // -Reflect is the half turn about the plane's normal: det(-R) = +1 in 3D.
  switch (plane) {
    case MirrorPlane::kX: return glm::quat(0.0f, 1.0f, 0.0f, 0.0f);
    case MirrorPlane::kY: return glm::quat(0.0f, 0.0f, 1.0f, 0.0f);
    case MirrorPlane::kZ: return glm::quat(0.0f, 0.0f, 0.0f, 1.0f);
  }
  return glm::quat(0.0f, 1.0f, 0.0f, 0.0f);
}

glm::quat rest_of(const std::vector<glm::quat>& world_rotation, int node) {
  return node >= 0 ? world_rotation[node] : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
}

// q in glTF order (x, y, z, w), mapped to left * q * right.
void map_quat(const JointMirror& m, float* q) {
  const glm::quat r = m.left * glm::quat(q[3], q[0], q[1], q[2]) * m.right;
  q[0] = r.x;
  q[1] = r.y;
  q[2] = r.z;
  q[3] = r.w;
}

void map_vec3(const JointMirror& m, float* v) {
  const glm::vec3 r = m.translation * glm::vec3(v[0], v[1], v[2]);
  v[0] = r.x;
  v[1] = r.y;
  v[2] = r.z;
}

}  // namespace

Result<PairRule> parse_pair_rule(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size() || text.find('=', eq + 1) != std::string::npos)
    return make_error(ErrorCode::kUsage, "--pair takes LEFT=RIGHT (for example 'L_*=R_*'), not '" + text + "'");
  PairRule rule{text.substr(0, eq), text.substr(eq + 1)};
  if (std::count(rule.left.begin(), rule.left.end(), '*') != std::count(rule.right.begin(), rule.right.end(), '*'))
    return make_error(ErrorCode::kUsage, "--pair '" + text + "': both sides need the same number of '*'");
  if (rule.left == rule.right) return make_error(ErrorCode::kUsage, "--pair '" + text + "': the sides are equal");
  return rule;
}

std::vector<PairRule> default_pair_rules() {
  return {{"*Left*", "*Right*"}, {"*left*", "*right*"}, {"*LEFT*", "*RIGHT*"}, {"*_L", "*_R"},
          {"*_l", "*_r"},        {"*.L", "*.R"},        {"*.l", "*.r"},        {"L_*", "R_*"},
          {"l_*", "r_*"},        {"*_L_*", "*_R_*"}};
}

std::vector<int> pair_by_name(const std::vector<std::string>& names, const std::vector<PairRule>& rules) {
  const int n = static_cast<int>(names.size());
  std::map<std::string, int> exact;
  std::map<std::string, std::vector<int>> by_base;
  for (int i = 0; i < n; ++i) {
    if (names[i].empty()) continue;
    exact.emplace(names[i], i);  // the first of repeated names
    by_base[without_index(names[i])].push_back(i);
  }
  auto find = [&](const std::string& name) -> int {
    if (auto it = exact.find(name); it != exact.end()) return it->second;
    if (auto it = by_base.find(without_index(name)); it != by_base.end() && it->second.size() == 1) return it->second[0];
    return -1;
  };
  std::vector<int> pair(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    pair[i] = i;
    if (names[i].empty()) continue;
    for (const PairRule& rule : rules) {
      std::vector<std::string> captures;
      std::string partner;
      if (star_match(rule.left, 0, names[i], 0, captures)) {
        partner = fill_stars(rule.right, captures);
      } else if (captures.clear(), star_match(rule.right, 0, names[i], 0, captures)) {
        partner = fill_stars(rule.left, captures);
      } else {
        continue;
      }
      const int j = find(partner);
      if (j >= 0 && j != i) pair[i] = j;
      break;
    }
  }
  for (int i = 0; i < n; ++i)
    if (pair[pair[i]] != i) pair[i] = i;
  // A second pass: undoing one half of a non-mutual pair can leave its other half dangling.
  for (int i = 0; i < n; ++i)
    if (pair[pair[i]] != i) pair[i] = i;
  return pair;
}

JointMirror joint_mirror(const std::vector<int>& parents, const std::vector<glm::quat>& world_rotation,
                         const std::vector<int>& pair, MirrorPlane plane, int node) {
  const glm::quat turn = plane_turn(plane);
  const int partner = pair[node];
  const int parent = parents[node];
  const int partner_parent = parents[partner];
  // -C_i and -C_parent as rotations; the two minus signs cancel in C_parent^-1 * L * C_i.
  const glm::quat c_node = glm::conjugate(rest_of(world_rotation, partner)) * turn * rest_of(world_rotation, node);
  const glm::quat c_parent =
      glm::conjugate(rest_of(world_rotation, partner_parent)) * turn * rest_of(world_rotation, parent);
  JointMirror m;
  m.left = glm::conjugate(c_parent);
  m.right = c_node;
  m.translation = -glm::mat3_cast(glm::conjugate(c_parent));
  return m;
}

void mirror_track_values(const JointMirror& mirror, TrackPath path, Track& track) {
  if (path != TrackPath::kRotation && path != TrackPath::kTranslation) return;
  const std::size_t w = static_cast<std::size_t>(track.width);
  // Values and tangents alike: the map is linear.
  for (std::size_t i = 0; i + w <= track.values.size(); i += w) {
    if (path == TrackPath::kRotation && w == 4) map_quat(mirror, track.values.data() + i);
    if (path == TrackPath::kTranslation && w == 3) map_vec3(mirror, track.values.data() + i);
  }
}

Transform mirror_local(const JointMirror& mirror, const Transform& partner_local) {
  Transform t = partner_local;
  t.rotation = glm::normalize(mirror.left * partner_local.rotation * mirror.right);
  t.translation = mirror.translation * partner_local.translation;
  return t;
}

}  // namespace anim
