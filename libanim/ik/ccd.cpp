// CCD over a chain held as local TRS transforms; each sweep is O(joints) with no matrices.
#include "libanim/ik/ccd.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "libanim/math/quat.h"

namespace anim {
namespace {

inline glm::vec3 apply(const Transform& t, const glm::vec3& p) { return t.translation + t.rotation * (t.scale * p); }

inline glm::vec3 apply_inverse(const Transform& t, const glm::vec3& p) {
  return (glm::conjugate(t.rotation) * (p - t.translation)) / t.scale;
}

glm::vec3 any_perpendicular(const glm::vec3& v) {
  const glm::vec3 a = std::fabs(v.x) < 0.9f * glm::length(v) ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::cross(v, a);
}

// A turn's size as a key that orders like the angle over [0, pi] but needs no trigonometry: sin for
// angles up to 90 degrees, 2 - sin beyond. Accurate for the tiny turns the no-change test looks at.
inline float angle_key(float s, float c) { return c >= 0 ? s : 2.0f - s; }
inline float key_to_angle(float k) {
  return k <= 1.0f ? std::asin(std::max(k, 0.0f)) : 3.14159265358979f - std::asin(std::max(2.0f - k, 0.0f));
}
inline float angle_to_key(float a) { return angle_key(std::sin(a), std::cos(a)); }

struct Clamp {
  float angle_rad;
  float key;                 // angle_key of angle_rad
  float cos_half, sin_half;  // of angle_rad / 2, for the clamped quaternion without trigonometry per step
};

// One CCD step on joint `t`: u is the direction to the effector and w to the target, both in the
// joint's parent frame from its origin. Returns the angle_key of the turn made.
float step(Transform& t, const glm::vec3& u, const glm::vec3& w, const Clamp& clamp,
           const std::optional<JointLimit>* limit) {
  const float luw = std::sqrt(glm::dot(u, u) * glm::dot(w, w));
  if (!(luw > 0)) return 0;
  const float c = glm::dot(u, w) / luw;
  glm::vec3 axis = glm::cross(u, w) / luw;  // |axis| = sin(angle)
  const float s = glm::length(axis);
  float key = angle_key(s, c);
  if (key <= 0) return 0;
  glm::quat turn;
  if (s <= 1e-7f) {
    if (c > 0) return 0;                          // already aligned
    axis = glm::normalize(any_perpendicular(u));  // opposite: any axis turns toward it
    turn = glm::quat(clamp.cos_half, axis * clamp.sin_half);
    key = clamp.key;
  } else if (key <= clamp.key) {
    // The half-way quaternion: (1 + cos, sin * axis), normalised, is the rotation by the angle; the
    // product below is normalised anyway.
    turn = glm::quat(1.0f + c, axis);
  } else {
    turn = glm::quat(clamp.cos_half, axis * (clamp.sin_half / s));
    key = clamp.key;
  }
  const glm::quat old = t.rotation;
  glm::quat next = glm::normalize(turn * old);
  if (limit && *limit) {
    next = project_to_limit(**limit, next);
    // The box projection can move a rotation farther than the step did; then take the largest part
    // of the way toward it that stays inside the box and within the clamp.
    float angle = static_cast<float>(quat_angle_rad(old, next));
    if (angle > clamp.angle_rad) {
      const glm::quat far = next;
      const float far_angle = angle;
      next = old;
      angle = 0;
      for (float f = clamp.angle_rad / far_angle; f > 1e-3f; f *= 0.5f) {
        const glm::quat q = slerp_shortest(old, far, f);
        const float a = static_cast<float>(quat_angle_rad(old, q));
        if (within_limit(**limit, q, 0.0f) && a <= clamp.angle_rad) {
          next = q;
          angle = a;
          break;
        }
      }
    }
    key = angle_to_key(angle);
  }
  t.rotation = next;
  return key;
}

}  // namespace

glm::vec3 effector_position(const IkChain& chain) {
  glm::vec3 p = chain.effector;
  for (std::size_t j = chain.local.size(); j-- > 0;) p = apply(chain.local[j], p);
  return glm::vec3(chain.base_parent * glm::vec4(p, 1.0f));
}

std::vector<glm::vec3> joint_positions(const IkChain& chain) {
  std::vector<glm::vec3> out;
  glm::mat4 m = chain.base_parent;
  for (const Transform& t : chain.local) {
    m = m * to_matrix(t);
    out.emplace_back(m[3]);
  }
  out.emplace_back(m * glm::vec4(chain.effector, 1.0f));
  return out;
}

int ancestor_count(const std::vector<int>& parents, int node) {
  int count = 0;
  for (int p = parents[node]; p >= 0; p = parents[p]) ++count;
  return count;
}

NodeChain chain_above(const std::vector<int>& parents, const std::vector<Transform>& local, int effector, int bones) {
  assert(bones >= 1 && bones <= ancestor_count(parents, effector));
  NodeChain out;
  out.nodes.resize(static_cast<std::size_t>(bones));
  int node = effector;
  for (int k = bones; k-- > 0;) out.nodes[k] = node = parents[node];
  for (const int j : out.nodes) out.chain.local.push_back(local[j]);
  out.chain.effector = local[effector].translation;
  glm::mat4 base(1.0f);
  for (int p = parents[out.nodes[0]]; p >= 0; p = parents[p]) base = to_matrix(local[p]) * base;
  out.chain.base_parent = base;
  return out;
}

IkResult solve_ccd(IkChain& chain, const glm::vec3& target, const IkOptions& options) {
  const std::size_t n = chain.local.size();
  assert(n > 0 && options.clamp_rad > 0 && options.max_iterations >= 1);
  assert(options.limits.empty() || options.limits.size() == n);
  const auto limit_of = [&](std::size_t j) { return options.limits.empty() ? nullptr : &options.limits[j]; };
  for (std::size_t j = 0; j < options.limits.size(); ++j)
    if (options.limits[j]) chain.local[j].rotation = project_to_limit(*options.limits[j], chain.local[j].rotation);

  const glm::vec3 target_base = glm::vec3(glm::inverse(chain.base_parent) * glm::vec4(target, 1.0f));
  // s[j]: the effector in joint j's frame; tp[j]: the target in joint j's parent frame.
  // Chains of up to kInline joints need no allocation.
  constexpr std::size_t kInline = 32;
  std::array<glm::vec3, kInline> s_inline, tp_inline;
  std::vector<glm::vec3> s_heap, tp_heap;
  if (n > kInline) {
    s_heap.resize(n);
    tp_heap.resize(n);
  }
  glm::vec3* s = n > kInline ? s_heap.data() : s_inline.data();
  glm::vec3* tp = n > kInline ? tp_heap.data() : tp_inline.data();
  const Clamp clamp{options.clamp_rad, angle_to_key(options.clamp_rad), std::cos(0.5f * options.clamp_rad),
                    std::sin(0.5f * options.clamp_rad)};
  IkResult result;
  result.start_distance = result.distance = glm::length(effector_position(chain) - target);
  int budget = options.max_iterations;
  float window_start_distance = result.distance;
  while (true) {
    if (result.distance <= options.tolerance) {
      result.reached = true;
      result.stop = IkStop::kReached;
      break;
    }
    if (result.iterations >= budget) {
      const bool nearer = result.distance < (1.0f - kMinProgress) * window_start_distance;
      if (options.budget == IkBudget::kFixed || !nearer || budget >= kIterationCap) {
        result.stop = IkStop::kIterations;
        break;
      }
      budget = std::min(kIterationCap, budget + options.max_iterations);
      window_start_distance = result.distance;
    }
    ++result.iterations;
    float largest = 0;
    if (options.order == CcdOrder::kOldestFirst) {
      // Younger joints have not moved yet when joint j turns, so s can be computed up front.
      s[n - 1] = chain.effector;
      for (std::size_t j = n - 1; j-- > 0;) s[j] = apply(chain.local[j + 1], s[j + 1]);
      glm::vec3 t = target_base;
      for (std::size_t j = 0; j < n; ++j) {
        Transform& joint = chain.local[j];
        largest = std::max(
            largest, step(joint, apply(joint, s[j]) - joint.translation, t - joint.translation, clamp, limit_of(j)));
        t = apply_inverse(joint, t);
      }
    } else {
      // Older joints have not moved yet when joint j turns, so tp can be computed up front.
      tp[0] = target_base;
      for (std::size_t j = 0; j + 1 < n; ++j) tp[j + 1] = apply_inverse(chain.local[j], tp[j]);
      glm::vec3 e = chain.effector;
      for (std::size_t j = n; j-- > 0;) {
        Transform& joint = chain.local[j];
        largest = std::max(
            largest, step(joint, apply(joint, e) - joint.translation, tp[j] - joint.translation, clamp, limit_of(j)));
        e = apply(joint, e);
      }
    }
    result.max_step_rad = std::max(result.max_step_rad, key_to_angle(largest));
    result.distance = glm::length(effector_position(chain) - target);
    if (largest < kNoChangeRad) {  // sin(x) = x at this size
      result.reached = result.distance <= options.tolerance;
      result.stop = result.reached ? IkStop::kReached : IkStop::kNoChange;
      break;
    }
  }
  return result;
}

int estimate_chain_length(std::span<const glm::vec3> path, const glm::vec3& target) {
  assert(path.size() >= 2);
  float sum = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    sum += glm::length(path[k - 1] - path[k]);
    if (sum > glm::length(target - path[k])) return static_cast<int>(k);
  }
  return static_cast<int>(path.size() - 1);
}

int estimate_iterations(const glm::vec3& base, const glm::vec3& effector, const glm::vec3& target, float clamp_rad) {
  const glm::vec3 a = effector - base, b = target - base;
  const float angle = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
  const int passes = std::max(1, static_cast<int>(std::ceil(angle / clamp_rad - 1e-6f)));
  return 2 * passes;
}

}  // namespace anim
