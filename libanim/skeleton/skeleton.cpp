// Skeleton construction (validation and parent-before-child ordering), model matrices and rest bone lengths.
#include "libanim/skeleton/skeleton.h"

#include <cassert>
#include <functional>
#include <queue>
#include <string>
#include <utility>

#include "libanim/fk/local_to_world.h"

namespace anim {

namespace {

std::string bone_label(int index, const std::vector<std::string>& names) {
  std::string label = "bone " + std::to_string(index);
  if (!names[index].empty()) label += " ('" + names[index] + "')";
  return label;
}

std::string size_mismatch(const char* what, std::size_t got, std::size_t expected) {
  return std::string("skeleton: ") + what + " has " + std::to_string(got) + " entries, parents has " +
         std::to_string(expected);
}

// Called once Kahn's sort has stalled: every bone left unemitted has an unemitted parent, so
// walking up from any of them must end up going round a cycle. Describes that cycle.
std::string describe_cycle(const std::vector<int>& parents, const std::vector<char>& emitted,
                           const std::vector<std::string>& names) {
  int start = 0;
  while (emitted[start]) ++start;
  // Walking n steps from anywhere in a functional graph is certain to land on the cycle itself.
  int on_cycle = start;
  for (std::size_t step = 0; step < parents.size(); ++step) on_cycle = parents[on_cycle];
  std::string path = std::to_string(on_cycle);
  for (int b = parents[on_cycle]; b != on_cycle; b = parents[b]) path += " -> " + std::to_string(b);
  path += " -> " + std::to_string(on_cycle);
  return "skeleton: " + bone_label(on_cycle, names) + " is its own ancestor (parent cycle " + path + ")";
}

}  // namespace

int Skeleton::find(const std::string& name) const {
  if (name.empty()) return -1;  // an empty name means "unnamed", not a name to look up
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

Result<Skeleton> make_skeleton(std::vector<int> parents, std::vector<std::string> names,
                               std::vector<Transform> rest_local, std::vector<int> nodes) {
  const std::size_t n = parents.size();
  if (names.size() != n) return make_error(ErrorCode::kBadInput, size_mismatch("names", names.size(), n));
  if (rest_local.size() != n)
    return make_error(ErrorCode::kBadInput, size_mismatch("rest_local", rest_local.size(), n));
  if (nodes.empty()) nodes.assign(n, -1);
  if (nodes.size() != n) return make_error(ErrorCode::kBadInput, size_mismatch("nodes", nodes.size(), n));

  for (std::size_t i = 0; i < n; ++i) {
    const int p = parents[i];
    if (p == static_cast<int>(i))
      return make_error(ErrorCode::kBadInput, "skeleton: " + bone_label(p, names) + " is its own parent");
    if (p < -1 || p >= static_cast<int>(n))
      return make_error(ErrorCode::kBadInput, "skeleton: " + bone_label(static_cast<int>(i), names) + " has parent " +
                                                  std::to_string(p) + ", outside [-1, " + std::to_string(n) + ")");
  }

  // Children lists in compressed form: children of b are child_list[child_begin[b] .. child_begin[b+1]).
  std::vector<int> child_begin(n + 1, 0);
  for (int p : parents)
    if (p >= 0) ++child_begin[p + 1];
  for (std::size_t b = 0; b < n; ++b) child_begin[b + 1] += child_begin[b];
  std::vector<int> child_list(child_begin[n]);
  {
    std::vector<int> fill(child_begin.begin(), child_begin.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (parents[i] >= 0) child_list[fill[parents[i]]++] = static_cast<int>(i);
  }

  // Kahn's sort always taking the lowest original index that is ready: the lexicographically
  // smallest parent-before-child order, so input that is already sorted comes back unchanged and
  // otherwise bones move only as far as their parents force them to.
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (std::size_t i = 0; i < n; ++i)
    if (parents[i] < 0) ready.push(static_cast<int>(i));
  std::vector<int> order;
  order.reserve(n);
  std::vector<char> emitted(n, 0);
  while (!ready.empty()) {
    const int b = ready.top();
    ready.pop();
    order.push_back(b);
    emitted[b] = 1;
    for (int c = child_begin[b]; c < child_begin[b + 1]; ++c) ready.push(child_list[c]);
  }
  if (order.size() != n) return make_error(ErrorCode::kBadInput, describe_cycle(parents, emitted, names));

  std::vector<int> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<int>(k);

  Skeleton s;
  s.parents.resize(n);
  s.names.resize(n);
  s.nodes.resize(n);
  s.rest_local.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int old = order[k];
    s.parents[k] = parents[old] < 0 ? -1 : new_index[parents[old]];
    s.names[k] = std::move(names[old]);
    s.nodes[k] = nodes[old];
    s.rest_local[k] = rest_local[old];
  }
  return s;
}

void local_to_model(const Skeleton& skeleton, const std::vector<Transform>& local, std::vector<glm::mat4>& model) {
  assert(local.size() == skeleton.size() && "one local transform per bone");
  // Bones are stored parent before child, so this allocates nothing when `model` is reused.
  local_to_world(skeleton.parents, local, model);
}

std::vector<float> bone_lengths(const Skeleton& skeleton) {
  std::vector<glm::mat4> model;
  local_to_model(skeleton, skeleton.rest_local, model);
  std::vector<float> lengths(skeleton.size(), 0.0f);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    const int p = skeleton.parents[i];
    if (p >= 0) lengths[i] = glm::length(glm::vec3(model[i][3]) - glm::vec3(model[p][3]));
  }
  return lengths;
}

}  // namespace anim
