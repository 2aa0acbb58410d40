// Left/right partners by name and by structure, and the reflection of local transforms across a plane.
#include "libanim/track/left_right.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <optional>
#include <set>

#include "libanim/core/glob.h"

namespace anim {
namespace {

// `to` with each '*' replaced by what the matching '*' of `from` matched in `name` (both sides have
// as many stars: the rule's parser checks), or nullopt when `from` does not match `name`. Linear in
// the name (star_spans: no backtracking, no copy per candidate).
std::optional<std::string> partner_name(const std::string& from, const std::string& to, const std::string& name) {
  const auto spans = star_spans(from, name);
  if (!spans) return std::nullopt;
  std::string out;
  std::size_t k = 0;
  for (const char c : to) {
    if (c != '*') {
      out += c;
    } else if (k < spans->size()) {
      out.append(name, (*spans)[k].start, (*spans)[k].length);
      ++k;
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
    case MirrorPlane::kX:
      return glm::quat(0.0f, 1.0f, 0.0f, 0.0f);
    case MirrorPlane::kY:
      return glm::quat(0.0f, 0.0f, 1.0f, 0.0f);
    case MirrorPlane::kZ:
      return glm::quat(0.0f, 0.0f, 0.0f, 1.0f);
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

int axis_of(MirrorPlane plane) { return plane == MirrorPlane::kX ? 0 : plane == MirrorPlane::kY ? 1 : 2; }

glm::vec3 reflected(glm::vec3 v, int axis) {
  v[axis] = -v[axis];
  return v;
}

std::string fixed(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

constexpr int kUndecided = -2;

std::string node_pointer(int node) { return "/nodes/" + std::to_string(node); }

// The pairing of one family: the children of a joint without a partner (a == b, or -1 for the scene
// roots), or the children of partners a and b.
struct Family {
  int a = -1;
  int b = -1;
};

class Pairer {
 public:
  Pairer(const PairingInput& in, const std::function<std::string(int)>& label) : in_(in), label_(label) {}

  Result<Pairing> run() {
    const std::size_t n = in_.parents.size();
    children_.assign(n, {});
    std::vector<int> roots;
    for (std::size_t i = 0; i < n; ++i) {
      if (in_.parents[i] < 0) {
        roots.push_back(static_cast<int>(i));
      } else {
        children_[in_.parents[i]].push_back(static_cast<int>(i));
      }
    }
    compute_shapes(roots);
    glm::vec3 lo(0.0f), hi(0.0f);
    for (std::size_t i = 0; i < n; ++i) {
      lo = i ? glm::min(lo, in_.rest_position[i]) : in_.rest_position[i];
      hi = i ? glm::max(hi, in_.rest_position[i]) : in_.rest_position[i];
    }
    out_.size = n ? glm::length(hi - lo) : 0.0f;
    out_.tolerance = kPartnerTolerance * out_.size;
    length_.resize(n);
    for (std::size_t i = 0; i < n; ++i) length_[i] = glm::length(in_.rest_position[i] - origin(in_.parents[i]));
    out_.pair.assign(n, kUndecided);
    forced_.assign(n, 0);
    for (const auto& [x, y] : in_.forced) {
      if (x < 0 || y < 0 || static_cast<std::size_t>(x) >= n || static_cast<std::size_t>(y) >= n)
        return make_error(ErrorCode::kUsage, "`pair` names a node that does not exist", "/nodes");
      if (x == y || forced_[x] || forced_[y]) {
        const int twice = forced_[x] || x == y ? x : y;
        return make_error(ErrorCode::kUsage, "`pair` names " + label_(twice) + " twice", node_pointer(twice));
      }
      forced_[x] = forced_[y] = 1;
      out_.pair[x] = y;
      out_.pair[y] = x;
    }
    // Families in breadth-first order, so a family's parents are decided before it is paired.
    std::deque<Family> queue{{-1, -1}};
    std::set<std::pair<int, int>> queued;
    while (!queue.empty()) {
      const Family f = queue.front();
      queue.pop_front();
      std::vector<int> members = f.a < 0 ? roots : children_[f.a];
      if (f.b != f.a) members.insert(members.end(), children_[f.b].begin(), children_[f.b].end());
      ANIM_TRY(pair_family(f, members));
      for (const int x : members) {
        const int y = out_.pair[x];
        if (queued.insert({std::min(x, y), std::max(x, y)}).second) queue.push_back({std::min(x, y), std::max(x, y)});
      }
    }
    ANIM_TRY(check_names());
    return std::move(out_);
  }

 private:
  glm::vec3 origin(int node) const { return node >= 0 ? in_.rest_position[node] : glm::vec3(0.0f); }

  // Equal integers for isomorphic subtrees (children as an unordered multiset), bottom up.
  void compute_shapes(const std::vector<int>& roots) {
    std::vector<int> order(roots);
    for (std::size_t k = 0; k < order.size(); ++k)
      for (const int c : children_[order[k]]) order.push_back(c);
    shape_.assign(in_.parents.size(), 0);
    std::map<std::vector<int>, int> ids;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      std::vector<int> key;
      for (const int c : children_[*it]) key.push_back(shape_[c]);
      std::sort(key.begin(), key.end());
      shape_[*it] = ids.emplace(std::move(key), static_cast<int>(ids.size())).first->second;
    }
  }

  // One family being paired: its joints still undecided and what the evidence has found so far.
  struct FamilyState {
    Family f;
    bool central = false;                      // the children of one joint (or the roots)
    std::vector<int> open;                     // the undecided nodes
    std::vector<std::vector<int>> candidates;  // per open node: the indices into open it may pair with
    std::vector<char> on_plane;                // per open node: its rest offset lies in the plane
    std::vector<int> choice;                   // per open node: an index into open, or its own for none
  };

  Result<void> pair_family(const Family& f, const std::vector<int>& members) {
    FamilyState st;
    st.f = f;
    st.central = f.a == f.b;
    for (const int x : members)
      if (out_.pair[x] == kUndecided) st.open.push_back(x);
    if (st.open.empty()) return {};
    ANIM_TRY(charge_comparisons(f, st.open.size()));
    find_candidates(st);
    weigh_evidence(st);
    ANIM_TRY(refuse_undecided(st));
    for (std::size_t i = 0; i < st.open.size(); ++i) {
      out_.pair[st.open[i]] = st.open[st.choice[i]];
      if (!st.central && st.choice[i] == static_cast<int>(i)) out_.unmatched.push_back(st.open[i]);
    }
    return {};
  }

  // Pairing m look-alikes compares m^2 of them; the total is bounded by kMaxPairComparisons.
  Result<void> charge_comparisons(const Family& f, std::size_t m) {
    comparisons_ += m * m;
    if (comparisons_ <= kMaxPairComparisons) return {};
    return make_error(ErrorCode::kUsage,
                      "too many look-alike joints to pair by structure (" + std::to_string(m) + " under " +
                          (f.a < 0 ? std::string("the scene roots") : label_(f.a)) +
                          "): name the partners with `pair` A=B",
                      f.a < 0 ? "/nodes" : node_pointer(f.a));
  }

  int side(const FamilyState& st, int x) const { return st.central || in_.parents[x] == st.f.a ? 0 : 1; }
  glm::vec3 offset(const FamilyState& st, int x) const {
    return in_.rest_position[x] - origin(side(st, x) == 0 ? st.f.a : st.f.b);
  }

  // Candidates: nodes that may be partners (across the parents, or among siblings), bones of equal
  // length; and which nodes lie in the plane.
  void find_candidates(FamilyState& st) const {
    const std::size_t m = st.open.size();
    const int axis = axis_of(in_.plane);
    st.candidates.assign(m, {});
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j) {
        if (i == j) continue;
        const int x = st.open[i], y = st.open[j];
        if (!st.central && side(st, x) == side(st, y)) continue;
        if (std::fabs(length_[x] - length_[y]) <= out_.tolerance) st.candidates[i].push_back(static_cast<int>(j));
      }
    st.on_plane.assign(m, 0);
    for (std::size_t i = 0; i < m; ++i)
      st.on_plane[i] = st.central && std::fabs(offset(st, st.open[i])[axis]) <= out_.tolerance;
    st.choice.assign(m, kUndecided);
  }

  // The candidates of open node i not decided yet.
  static std::vector<int> open_candidates(const FamilyState& st, std::size_t i) {
    std::vector<int> o;
    for (const int j : st.candidates[i])
      if (st.choice[j] == kUndecided) o.push_back(j);
    return o;
  }

  // One step of evidence: options(i) lists what it leaves for open node i; a node with one option
  // that is mutual is decided, repeated until nothing changes.
  static void settle(FamilyState& st, const std::function<std::vector<int>(std::size_t)>& options) {
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t i = 0; i < st.open.size(); ++i) {
        if (st.choice[i] != kUndecided) continue;
        const std::vector<int> o = options(i);
        if (o.size() != 1) continue;
        const int j = o[0];
        const bool mutual =
            j == static_cast<int>(i) || options(static_cast<std::size_t>(j)) == std::vector<int>{static_cast<int>(i)};
        if (!mutual) continue;
        st.choice[i] = j;
        st.choice[j] = static_cast<int>(i);
        changed = true;
      }
    }
  }

  // The evidence in its order: mirror-image offsets, subtree shape, the only candidate, names.
  void weigh_evidence(FamilyState& st) const {
    const int axis = axis_of(in_.plane);
    // 1. Mirror-image offsets: the nearest option within the tolerance, when it is clearly nearer
    // (half the distance) than the next.
    settle(st, [&](std::size_t i) {
      std::vector<std::pair<float, int>> near;
      if (st.on_plane[i]) near.emplace_back(std::fabs(offset(st, st.open[i])[axis]), static_cast<int>(i));
      for (const int j : open_candidates(st, i)) {
        const float e = glm::length(reflected(offset(st, st.open[i]), axis) - offset(st, st.open[j]));
        if (e <= out_.tolerance) near.emplace_back(e, j);
      }
      std::sort(near.begin(), near.end());
      if (near.size() > 1 && !(2.0f * near[0].first < near[1].first)) return std::vector<int>{};
      return near.empty() ? std::vector<int>{} : std::vector<int>{near[0].second};
    });
    // 2. The only candidate of the same subtree shape.
    settle(st, [&](std::size_t i) {
      std::vector<int> o;
      for (const int j : open_candidates(st, i))
        if (shape_[st.open[i]] == shape_[st.open[j]]) o.push_back(j);
      return o;
    });
    // 3. The only candidate of equal length; none: no partner. A node on the plane is its own.
    settle(st, [&](std::size_t i) {
      if (st.on_plane[i]) return std::vector<int>{static_cast<int>(i)};
      std::vector<int> o = open_candidates(st, i);
      return o.empty() ? std::vector<int>{static_cast<int>(i)} : o;
    });
    // 4. Names, among the candidates.
    settle(st, [&](std::size_t i) {
      for (const int j : open_candidates(st, i))
        if (in_.by_name[st.open[i]] == st.open[j]) return std::vector<int>{j};
      return std::vector<int>{};
    });
  }

  // A node the evidence left undecided: the refusal that asks for --pair.
  Result<void> refuse_undecided(const FamilyState& st) const {
    for (std::size_t i = 0; i < st.open.size(); ++i) {
      if (st.choice[i] != kUndecided) continue;
      std::string names;
      for (const int j : open_candidates(st, i)) names += (names.empty() ? "" : ", ") + label_(st.open[j]);
      return make_error(
          ErrorCode::kUsage,
          "cannot tell the left/right partner of " + label_(st.open[i]) +
              " by structure or names (candidates: " + names +
              "; bones of equal length, rest offsets that do not decide): name the partners with `pair` A=B "
              "(repeatable; node names or indices)",
          node_pointer(st.open[i]));
    }
    return {};
  }

  // Names that propose partners the structure rejects, with the reason when the structure left
  // both without any.
  Result<void> check_names() {
    const char axis = "xyz"[axis_of(in_.plane)];
    for (std::size_t x = 0; x < out_.pair.size(); ++x) {
      const int y = in_.by_name[x];
      if (y == static_cast<int>(x) || out_.pair[x] == y || static_cast<int>(x) > y) continue;
      std::string why;
      if (out_.pair[x] == static_cast<int>(x) && out_.pair[y] == y) {
        const int px = in_.parents[x], py = in_.parents[y];
        const bool parents_ok = (px < 0 && py < 0) || (px >= 0 && py >= 0 && (out_.pair[px] == py || px == py));
        why = !parents_ok ? "their parents are not partners"
              : std::fabs(length_[x] - length_[y]) > out_.tolerance
                  ? "their bones differ in length (" + fixed(length_[x]) + " and " + fixed(length_[y]) +
                        ", tolerance " + fixed(out_.tolerance) + ": 1% of the rig's size " + fixed(out_.size) +
                        ", in the file's units)"
                  : std::string("their rest offsets are not mirror images across the ") + axis +
                        " plane (they lie in it: check `plane`)";
      }
      out_.name_overrides.push_back({static_cast<int>(x), y, why});
    }
    return {};
  }

  const PairingInput& in_;
  const std::function<std::string(int)>& label_;
  std::vector<std::vector<int>> children_;
  std::vector<int> shape_;
  std::vector<float> length_;
  std::vector<char> forced_;
  std::size_t comparisons_ = 0;
  Pairing out_;
};

}  // namespace

Result<Pairing> pair_joints(const PairingInput& input, const std::function<std::string(int)>& label) {
  return Pairer(input, label).run();
}

RestAsymmetry rest_asymmetry(const std::vector<glm::vec3>& rest_position, const std::vector<int>& pair,
                             MirrorPlane plane, const std::vector<int>& nodes) {
  RestAsymmetry r;
  if (nodes.empty()) return r;
  const int axis = axis_of(plane);
  std::vector<float> mid;
  mid.reserve(nodes.size());
  for (const int n : nodes) mid.push_back(0.5f * (rest_position[n][axis] + rest_position[pair[n]][axis]));
  std::nth_element(mid.begin(), mid.begin() + mid.size() / 2, mid.end());
  r.plane_offset = mid[mid.size() / 2];
  for (const int n : nodes) {
    glm::vec3 p = rest_position[pair[n]];
    p[axis] = 2.0f * r.plane_offset - p[axis];
    const float off = glm::length(p - rest_position[n]);
    if (off > r.largest) {
      r.largest = off;
      r.node = n;
    }
  }
  return r;
}

std::vector<PairRule> default_pair_rules() {
  return {{"*Left*", "*Right*"}, {"*left*", "*right*"}, {"*LEFT*", "*RIGHT*"}, {"*_L", "*_R"}, {"*_l", "*_r"},
          {"*.L", "*.R"},        {"*.l", "*.r"},        {"L_*", "R_*"},        {"l_*", "r_*"}, {"*_L_*", "*_R_*"}};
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
    if (auto it = by_base.find(without_index(name)); it != by_base.end() && it->second.size() == 1)
      return it->second[0];
    return -1;
  };
  std::vector<int> pair(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    pair[i] = i;
    if (names[i].empty()) continue;
    for (const PairRule& rule : rules) {
      std::optional<std::string> partner = partner_name(rule.left, rule.right, names[i]);
      if (!partner) partner = partner_name(rule.right, rule.left, names[i]);
      if (!partner) continue;
      const int j = find(*partner);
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
