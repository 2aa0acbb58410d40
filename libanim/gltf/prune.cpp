// Removing channels, skins and extension names that an edit left without a user (objects through
// the reference engine, gltf/object_refs.h).
#include "libanim/gltf/prune.h"

#include <algorithm>

#include "libanim/gltf/object_refs.h"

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

namespace {

// Removes the animation's channels that animate the weights of a node flagged in `nodes`, and the
// samplers they leave unused; true when no channel is left (the animation must go: glTF requires
// one).
bool remove_weight_channels_of(Json& animation, const std::vector<char>& nodes) {
  if (!animation.is_object() || !animation.contains("channels") || !animation["channels"].is_array()) return false;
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
    return false;
  }
  if (channels.empty()) return true;
  keep_used_samplers(animation, std::move(channels));
  return false;
}

}  // namespace

Result<void> remove_weight_channels(Json& json, const std::vector<char>& nodes) {
  if (!json.contains("animations") || !json["animations"].is_array()) return {};
  std::vector<bool> drop;
  for (Json& animation : json["animations"]) drop.push_back(remove_weight_channels_of(animation, nodes));
  ANIM_TRY(remove_objects(json, ObjectKind::kAnimation, drop));
  if (json.contains("animations") && json["animations"].empty()) json.erase("animations");
  return {};
}

Result<void> remove_orphaned_skins(Json& json, const std::vector<char>& used_before) {
  std::vector<bool> drop = referenced_objects(json, ObjectKind::kSkin);
  for (std::size_t s = 0; s < drop.size(); ++s) drop[s] = !drop[s] && s < used_before.size() && used_before[s];
  ANIM_TRY(remove_objects(json, ObjectKind::kSkin, drop));
  return {};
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
