// Removing channels, skins and extension names that an edit left without a user.
#include "libanim/gltf/prune.h"

#include <algorithm>

namespace anim {
namespace {

// Sets the animation's channels and keeps only the samplers they use, in order.
void keep_used_samplers(Json& animation, Json channels) {
  const Json samplers = animation.value("samplers", Json::array());
  std::vector<long long> new_index(samplers.size(), -1);
  for (const Json& c : channels)
    if (c.contains("sampler") && c["sampler"].is_number_integer() && c["sampler"].get<std::size_t>() < samplers.size())
      new_index[c["sampler"].get<std::size_t>()] = 0;
  Json kept_samplers = Json::array();
  for (std::size_t s = 0; s < samplers.size(); ++s)
    if (new_index[s] >= 0) {
      new_index[s] = static_cast<long long>(kept_samplers.size());
      kept_samplers.push_back(samplers[s]);
    }
  for (Json& c : channels)
    if (c.contains("sampler") && c["sampler"].is_number_integer() && c["sampler"].get<std::size_t>() < samplers.size())
      c["sampler"] = new_index[c["sampler"].get<std::size_t>()];
  animation["channels"] = std::move(channels);
  animation["samplers"] = std::move(kept_samplers);
}

}  // namespace

void remove_weight_channels(Json& json, const std::vector<char>& nodes) {
  if (!json.contains("animations") || !json["animations"].is_array()) return;
  Json kept_animations = Json::array();
  for (Json& animation : json["animations"]) {
    if (!animation.is_object() || !animation.contains("channels") || !animation["channels"].is_array()) {
      kept_animations.push_back(std::move(animation));
      continue;
    }
    Json channels = Json::array();
    bool removed = false;
    for (Json& c : animation["channels"]) {
      const Json& target = c.contains("target") ? c["target"] : Json();
      const bool drop = target.is_object() && target.value("path", "") == "weights" && target.contains("node") &&
                        target["node"].is_number_integer() && target["node"].get<std::size_t>() < nodes.size() &&
                        nodes[target["node"].get<std::size_t>()];
      removed = removed || drop;
      if (!drop) channels.push_back(std::move(c));
    }
    if (!removed) {
      animation["channels"] = std::move(channels);
      kept_animations.push_back(std::move(animation));
      continue;
    }
    if (channels.empty()) continue;  // glTF requires at least one channel
    keep_used_samplers(animation, std::move(channels));
    kept_animations.push_back(std::move(animation));
  }
  if (kept_animations.empty())
    json.erase("animations");
  else
    json["animations"] = std::move(kept_animations);
}

void remove_orphaned_skins(Json& json, const std::vector<char>& used_before) {
  const std::size_t n = count_of(json, "skins");
  std::vector<char> used(n, 0);
  for (std::size_t i = 0; i < count_of(json, "nodes"); ++i)
    if (json["nodes"][i].contains("skin") && json["nodes"][i]["skin"].is_number_integer() &&
        json["nodes"][i]["skin"].get<std::size_t>() < n)
      used[json["nodes"][i]["skin"].get<std::size_t>()] = 1;
  std::vector<long long> new_index(n, -1);
  Json kept = Json::array();
  for (std::size_t s = 0; s < n; ++s)
    if (used[s] || !used_before[s]) {
      new_index[s] = static_cast<long long>(kept.size());
      kept.push_back(std::move(json["skins"][s]));
    }
  if (kept.size() == n) {
    for (std::size_t s = 0; s < n; ++s) json["skins"][s] = std::move(kept[s]);
    return;
  }
  for (std::size_t i = 0; i < count_of(json, "nodes"); ++i) {
    Json& node = json["nodes"][i];
    if (node.contains("skin") && node["skin"].is_number_integer() && node["skin"].get<std::size_t>() < n)
      node["skin"] = new_index[node["skin"].get<std::size_t>()];
  }
  if (kept.empty())
    json.erase("skins");
  else
    json["skins"] = std::move(kept);
}

void set_extension_listed(Json& json, const char* list, const char* extension, bool listed) {
  auto it = json.find(list);
  const bool present = it != json.end() && it->is_array() && std::find(it->begin(), it->end(), extension) != it->end();
  if (listed == present) return;
  if (listed) {
    if (it == json.end() || !it->is_array()) json[list] = Json::array();
    json[list].push_back(extension);
    return;
  }
  Json kept = Json::array();
  for (const auto& n : *it)
    if (n != extension) kept.push_back(n);
  if (kept.empty())
    json.erase(list);
  else
    *it = std::move(kept);
}

}  // namespace anim
