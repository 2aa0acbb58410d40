// The local-to-world pass over a forest in any order (see local_to_world.h).
#include "libanim/fk/local_to_world.h"

#include <cassert>

namespace anim {
namespace {

// The indices 0 .. n-1 as a range (std::views::iota does not compile with clang 14 and libstdc++ 12,
// the checking build's pair).
struct Indices {
  struct Iterator {
    std::size_t k;
    std::size_t operator*() const { return k; }
    Iterator& operator++() {
      ++k;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return k != other.k; }
  };
  std::size_t n;
  Iterator begin() const { return {0}; }
  Iterator end() const { return {n}; }
};

bool sorted(const std::vector<int>& parents) {
  for (std::size_t k = 0; k < parents.size(); ++k)
    if (parents[k] >= static_cast<int>(k)) return false;
  return true;
}

// Parents before children without building the order when they already are (a skeleton), so that
// a reused `world` costs no allocation; else parents_first's. Nodes a cycle would leave unplaced
// read the identity as their parent (as a root), never an unset matrix.
template <class Local>
void pass(const std::vector<int>& parents, Local local, std::vector<glm::mat4>& world) {
  const std::size_t n = parents.size();
  if (sorted(parents)) {
    world.resize(n);
    local_to_world(parents, Indices{n}, local, world);
    return;
  }
  world.assign(n, glm::mat4(1.0f));
  local_to_world(parents, parents_first(parents), local, world);
}

}  // namespace

std::vector<int> parents_first(const std::vector<int>& parents) {
  const std::size_t n = parents.size();
  std::vector<int> order;
  order.reserve(n);
  std::vector<char> placed(n, 0);
  std::vector<int> chain;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = static_cast<int>(i); k >= 0 && !placed[k] && chain.size() <= n; k = parents[k]) chain.push_back(k);
    while (!chain.empty()) {
      order.push_back(chain.back());
      placed[chain.back()] = 1;
      chain.pop_back();
    }
  }
  return order;
}

void local_to_world(const std::vector<int>& parents, const std::vector<Transform>& local,
                    std::vector<glm::mat4>& world) {
  assert(local.size() == parents.size());
  pass(
      parents, [&](std::size_t k) { return to_matrix(local[k]); }, world);
}

void local_to_world(const std::vector<int>& parents, const std::vector<glm::mat4>& local,
                    std::vector<glm::mat4>& world) {
  assert(local.size() == parents.size());
  pass(
      parents, [&](std::size_t k) -> const glm::mat4& { return local[k]; }, world);
}

}  // namespace anim
