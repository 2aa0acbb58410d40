// Reading and writing the cycle/action schema in animation extras.
#include "libanim/gltf/play_info.h"

#include <cmath>

namespace anim {

const char* play_mode_name(PlayMode mode) { return mode == PlayMode::kCycle ? "cycle" : "action"; }

std::optional<PlayMode> parse_play_mode(const std::string& text) {
  if (text == "cycle") return PlayMode::kCycle;
  if (text == "action") return PlayMode::kAction;
  return std::nullopt;
}

Result<std::optional<PlayInfo>> read_play_info(const Document& doc, int index) {
  const Json& animation = doc.json["animations"][index];
  const std::string where = pointer_to("animations", index) + "/extras/" + kPlayInfoKey;
  if (!animation.contains("extras") || !animation["extras"].is_object() || !animation["extras"].contains(kPlayInfoKey))
    return std::optional<PlayInfo>{};
  const Json& j = animation["extras"][kPlayInfoKey];
  if (!j.is_object()) return make_error(ErrorCode::kBadInput, "must be an object", where);
  PlayInfo info;
  if (j.contains("mode")) {
    const auto mode = j["mode"].is_string() ? parse_play_mode(j["mode"].get<std::string>()) : std::nullopt;
    if (!mode) return make_error(ErrorCode::kBadInput, "mode must be \"cycle\" or \"action\"", where + "/mode");
    info.mode = *mode;
  }
  info.weight = default_weight(info.mode);
  if (j.contains("weight")) {
    if (!j["weight"].is_number() || !std::isfinite(j["weight"].get<double>()) || j["weight"].get<double>() <= 0)
      return make_error(ErrorCode::kBadInput, "weight must be a positive number", where + "/weight");
    info.weight = j["weight"].get<double>();
  }
  return std::optional<PlayInfo>(info);
}

void write_play_info(Document& doc, int index, const PlayInfo& info) {
  Json& animation = doc.json["animations"][index];
  if (!animation.contains("extras") || !animation["extras"].is_object()) animation["extras"] = Json::object();
  Json& j = animation["extras"][kPlayInfoKey];
  if (!j.is_object()) j = Json::object();
  j["mode"] = play_mode_name(info.mode);
  j["weight"] = info.weight;
}

}  // namespace anim
