// Joint limits (the paper's bend limits) as glTF files carry them: one schema in node extras, and the
// same per-joint object in a separate JSON file (ik-solve --limits FILE) that overrides them.
//
// In a node's extras (next to other anim_tools keys, which are kept):
//   "extras": { "anim_tools": { "limits": { "min_deg": [X, Y, Z], "max_deg": [X, Y, Z] } } }
// In a limits file:
//   { "joints": { "UpperArm_L": { "min_deg": [X, Y, Z], "max_deg": [X, Y, Z] }, ... } }
// The angles, in degrees, are Euler angles of the joint's local rotation relative to its rotation in
// the file's node (its rest rotation): local = rest * Rx(X) * Ry(Y) * Rz(Z). Each range must satisfy
// min <= max, with X and Z in [-180, 180] and Y in [-90, 90]. A flat range (min = max = 0) locks the
// axis: [0, 0, 0]..[150, 0, 0] is a hinge about the joint's X axis. No other keys are allowed in a
// limits object, so a misspelt key is an error rather than a limit silently ignored.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"
#include "libanim/gltf/scene_io.h"
#include "libanim/ik/limits.h"

namespace anim {

inline constexpr const char* kLimitsKey = "limits";

// One entry per node: the limit in its extras, or nullopt. kBadInput naming the node's extras when the
// schema is present but malformed.
Result<std::vector<std::optional<JointLimit>>> read_joint_limits(const Document& doc, const NodeTree& tree);

// Parses a limits file and sets the limits of the joints it names (by node name) in `limits`.
// Errors (kUsage, the message naming the file and the JSON pointer inside it): not JSON, a wrong
// shape, a range out of bounds, a joint name no node has.
Result<void> apply_limits_file(const Document& doc, const NodeTree& tree, std::string_view text,
                               const std::string& file_name, std::vector<std::optional<JointLimit>>& limits);

// Writes a limit into node `node`'s extras (the schema above).
void write_joint_limit(Document& doc, int node, const glm::vec3& min_deg, const glm::vec3& max_deg);

}  // namespace anim
