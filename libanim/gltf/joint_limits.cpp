// Reading and writing the joint-limits schema of node extras and of --limits files.
#include "libanim/gltf/joint_limits.h"

#include <cmath>

#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/play_info.h"

namespace anim {
namespace {

constexpr float kDegToRad = 3.14159265358979f / 180.0f;

// Parses one limits object; on failure returns the problem and sets `where` (relative pointer).
std::optional<std::string> parse_limit(const Json& j, const glm::quat& rest, JointLimit& out, std::string& where) {
  if (!j.is_object()) return "a limit must be an object with min_deg and max_deg";
  for (const auto& [key, value] : j.items())
    if (key != "min_deg" && key != "max_deg") {
      where = "/" + key;
      return "unknown key (a limit has min_deg and max_deg)";
    }
  glm::vec3 range[2];
  const char* keys[2] = {"min_deg", "max_deg"};
  for (int r = 0; r < 2; ++r) {
    where = std::string("/") + keys[r];
    if (!j.contains(keys[r])) return "missing (a limit has min_deg and max_deg)";
    const Json& a = j[keys[r]];
    if (!a.is_array() || a.size() != 3) return "must be an array of 3 numbers (degrees about X, Y, Z)";
    for (int i = 0; i < 3; ++i) {
      if (!a[i].is_number() || !std::isfinite(a[i].get<double>())) {
        where += "/" + std::to_string(i);
        return "must be a finite number of degrees";
      }
      range[r][i] = a[i].get<float>();
    }
  }
  for (int i = 0; i < 3; ++i) {
    const float bound = i == 1 ? 90.0f : 180.0f;
    const char* axis = i == 0 ? "X" : i == 1 ? "Y" : "Z";
    if (range[0][i] > range[1][i]) {
      where = "/min_deg/" + std::to_string(i);
      return std::string("min_deg exceeds max_deg about ") + axis;
    }
    for (int r = 0; r < 2; ++r)
      if (std::fabs(range[r][i]) > bound) {
        where = std::string("/") + keys[r] + "/" + std::to_string(i);
        return std::string("the range about ") + axis + " must lie in [-" + std::to_string(static_cast<int>(bound)) +
               ", " + std::to_string(static_cast<int>(bound)) + "] degrees";
      }
  }
  where.clear();
  out.rest = rest;
  out.min_rad = range[0] * kDegToRad;
  out.max_rad = range[1] * kDegToRad;
  return std::nullopt;
}

std::string pointer_token(const std::string& name) {
  std::string out;
  for (const char c : name) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

}  // namespace

Result<std::vector<std::optional<JointLimit>>> read_joint_limits(const Document& doc, const NodeTree& tree) {
  std::vector<std::optional<JointLimit>> limits(tree.parents.size());
  for (std::size_t n = 0; n < limits.size(); ++n) {
    const Json& node = doc.json["nodes"][n];
    if (!node.contains("extras") || !node["extras"].is_object()) continue;
    const Json& extras = node["extras"];
    if (!extras.contains(kPlayInfoKey) || !extras[kPlayInfoKey].is_object()) continue;
    const Json& ours = extras[kPlayInfoKey];
    if (!ours.contains(kLimitsKey)) continue;
    JointLimit limit;
    std::string where;
    if (auto problem = parse_limit(ours[kLimitsKey], tree.local[n].rotation, limit, where))
      return make_error(ErrorCode::kBadInput, *problem,
                        pointer_to("nodes", n) + "/extras/" + kPlayInfoKey + "/" + kLimitsKey + where);
    limits[n] = limit;
  }
  return limits;
}

Result<void> apply_limits_file(const Document& doc, const NodeTree& tree, std::string_view text,
                               const std::string& file_name, std::vector<std::optional<JointLimit>>& limits) {
  const std::string prefix = "`limits` " + file_name + ": ";
  auto parsed = parse_json_text(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  if (!parsed) {
    const std::string reason = parsed.error().message.substr(parsed.error().message.find(": ") + 2);
    return make_error(ErrorCode::kUsage, prefix + "not valid JSON (" + reason + ")");
  }
  const Json j = std::move(*parsed);
  if (!j.is_object() || !j.contains("joints") || !j["joints"].is_object())
    return make_error(ErrorCode::kUsage, prefix + "expected an object { \"joints\": { NAME: LIMIT, ... } }");
  for (const auto& [name, value] : j.items())
    if (name != "joints")
      return make_error(ErrorCode::kUsage, prefix + "/" + name + ": unknown key (the file has \"joints\")");
  for (const auto& [name, value] : j["joints"].items()) {
    // A joint is named by its node name, or by its index when no node has that name.
    // No pointer: it would point into the input, and the fault is in the limits file.
    auto found = find_node(doc, name, prefix + "/joints/" + pointer_token(name));
    if (!found) return make_error(ErrorCode::kUsage, found.error().message);
    const int node = *found;
    JointLimit limit;
    std::string where;
    if (auto problem = parse_limit(value, tree.local[node].rotation, limit, where))
      return make_error(ErrorCode::kUsage, prefix + "/joints/" + pointer_token(name) + where + ": " + *problem);
    limits[node] = limit;
  }
  return {};
}

void write_joint_limit(Document& doc, int node, const glm::vec3& min_deg, const glm::vec3& max_deg) {
  Json& extras = doc.json["nodes"][node]["extras"];
  if (!extras.is_object()) extras = Json::object();
  Json& ours = extras[kPlayInfoKey];
  if (!ours.is_object()) ours = Json::object();
  ours[kLimitsKey] = {{"min_deg", {min_deg.x, min_deg.y, min_deg.z}}, {"max_deg", {max_deg.x, max_deg.y, max_deg.z}}};
}

}  // namespace anim
