// The paper's CCD inverse-kinematics solver (oldest bone first, per-iteration clamp, joint limits),
// classic tip-first CCD for comparison, and the paper's estimates of chain length and iterations.
//
// A chain is the path of joints from the effector's parent upward: joint i+1 is a child of joint i
// (index 0 is the oldest, the chain's base). Only rotations change; translations and scales stay.
// One step turns joint j about its own origin so that, in its parent's frame, the direction to the
// effector lines up with the direction to the target; the step is clamped to clamp_rad and then
// projected into the joint's limit. Because parent frames map lines to lines, the alignment holds in
// world space too, also under non-uniform scale.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "libanim/ik/limits.h"
#include "libanim/math/transform.h"

namespace anim {

enum class CcdOrder {
  kOldestFirst,  // the paper's variant: each iteration from the base toward the effector
  kTipFirst,     // classic CCD: each iteration from the effector's parent toward the base
};

struct IkChain {
  glm::mat4 base_parent{1.0f};   // world matrix of the oldest joint's parent (identity for a root)
  std::vector<Transform> local;  // the turning joints, oldest first; scales must be non-zero
  glm::vec3 effector{0.0f};      // the effector's origin in the youngest joint's frame
};

// An iteration whose largest turn is below this changes no rotation, and the solver stops.
inline constexpr float kNoChangeRad = 1e-6f;
inline constexpr float kDefaultClampRad = 15.0f * 3.14159265358979f / 180.0f;

// What happens when max_iterations run out before the target is reached.
enum class IkBudget {
  kFixed,              // stop
  kExtendWhileNearer,  // grant another max_iterations while the last ones shrank the distance by
                       // kMinProgress at least, up to kIterationCap in all
};
inline constexpr float kMinProgress = 0.002f;
inline constexpr int kIterationCap = 1000;

struct IkOptions {
  CcdOrder order = CcdOrder::kOldestFirst;
  float clamp_rad = kDefaultClampRad;  // > 0: the largest turn of one joint in one iteration
  int max_iterations = 1;              // >= 1
  IkBudget budget = IkBudget::kFixed;
  float tolerance = 1e-3f;  // world units: reached when the effector is this near
  // Empty, or one entry per joint of the chain (nullopt: unlimited).
  std::vector<std::optional<JointLimit>> limits;
};

enum class IkStop {
  kReached,     // within tolerance
  kNoChange,    // an iteration changed no rotation (stuck at a limit, or as near as it gets)
  kIterations,  // max_iterations ran out
};

struct IkResult {
  bool reached = false;
  IkStop stop = IkStop::kIterations;
  float start_distance = 0;  // world units, before the first iteration
  float distance = 0;        // world units, after the last
  int iterations = 0;        // iterations run (0 when the effector started within tolerance)
  float max_step_rad = 0;    // the largest turn of any joint in any one iteration (<= clamp_rad)
};

// World position of the effector for the chain's current pose.
glm::vec3 effector_position(const IkChain& chain);
// World matrix of every joint of the chain (oldest first), then of the effector's frame origin.
std::vector<glm::vec3> joint_positions(const IkChain& chain);

// The chain of the `bones` joints above node `effector` in a node hierarchy given as parents
// (-1 for roots, any order) and local transforms; `nodes` lists the chain's node indices, oldest first.
struct NodeChain {
  std::vector<int> nodes;
  IkChain chain;
};
// Precondition: 1 <= bones <= ancestor_count(parents, effector).
NodeChain chain_above(const std::vector<int>& parents, const std::vector<Transform>& local, int effector, int bones);
// How many ancestors node `node` has.
int ancestor_count(const std::vector<int>& parents, int node);

// Runs CCD until the effector is within tolerance, an iteration changes no rotation, or
// max_iterations pass; chain.local rotations hold the result. Joints that start outside their
// limits are first projected into them. An unreachable target is not an error: the chain ends
// stretched toward it and the result says reached = false.
// Preconditions (asserted in debug builds): a non-empty chain, clamp_rad > 0, max_iterations >= 1,
// limits empty or of the chain's size, a finite target.
IkResult solve_ccd(IkChain& chain, const glm::vec3& target, const IkOptions& options);

// The paper's chain-length estimate. `path` holds world positions: path[0] the effector, path[k] its
// k-th ancestor (as far up as the chain may go). The fewest bones N >= 1 whose summed length
// |path[0]-path[1]| + ... + |path[N-1]-path[N]| exceeds |target - path[N]|; path.size() - 1 (the
// whole path) when no N does. Precondition: path.size() >= 2.
int estimate_chain_length(std::span<const glm::vec3> path, const glm::vec3& target);

// The paper's iteration estimate: the angle the oldest joint must turn to point the effector at the
// target (the angle at `base` between effector and target), divided by the clamp, rounded up, times
// 2; at least 2 so that a target straight ahead but nearer still gets iterations to bend toward.
int estimate_iterations(const glm::vec3& base, const glm::vec3& effector, const glm::vec3& target, float clamp_rad);

}  // namespace anim
