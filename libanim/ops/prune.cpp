// anim-prune's operation: renames, animation selection, skin removal, removal of what nothing uses.
#include "libanim/ops/prune.h"

#include <algorithm>
#include <map>

#include "libanim/core/glob.h"
#include "libanim/gltf/animation_io.h"
#include "libanim/gltf/node_names.h"
#include "libanim/gltf/object_refs.h"
#include "libanim/gltf/references.h"
#include "libanim/ops/common.h"

namespace anim {
namespace {

// The edit in progress: the JSON is a copy, so that an error leaves the document as it was.
struct Work {
  Json json;
  std::vector<int> input_animation;  // input index of each current animation
  std::vector<bool> removed_images;  // per input image
};

std::string string_member(const Json& object, const char* key) {
  if (!object.is_object()) return {};
  auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::size_t count_true(const std::vector<bool>& flags) {
  return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), true));
}

Error removal_unsupported(std::string_view extension, ObjectKind kind, const char* option) {
  return unsupported_error(std::string("`") + option + "` would remove " + collection_of(kind) +
                               ", and the file uses " + std::string(extension) + ", whose references to " +
                               collection_of(kind) + " libanim does not know (it could leave an index dangling)",
                           "/extensionsUsed");
}

// Removes the flagged objects after checking that no extension may hold an index of them.
Result<std::size_t> remove_checked(Json& json, ObjectKind kind, const std::vector<bool>& drop, const char* option) {
  if (count_true(drop) == 0) return std::size_t{0};
  const std::string_view blocker = unvisited_reference_extension(json, kind);
  if (!blocker.empty()) return removal_unsupported(blocker, kind, option);
  return remove_objects(json, kind, drop);
}

// ---- animations ----

// Whether an animation pattern selects animation `index`: the glob matches its name, or the pattern
// is a plain decimal number equal to `index` and no animation has that name (as node_matches).
bool animation_matches(const Json& json, std::size_t index, const std::string& pattern) {
  if (glob_match(pattern, string_member(json["animations"][index], "name"))) return true;
  const auto number = parse_node_index(pattern);
  if (!number || static_cast<std::size_t>(*number) != index) return false;
  for (const Json& a : json["animations"])
    if (string_member(a, "name") == pattern) return false;
  return true;
}

// Which animations keep_anim and drop_anim leave; kUsage naming a pattern that matches none.
Result<std::vector<bool>> select_kept(const Document& doc, const PruneOptions& options) {
  const std::size_t n = count_of(doc.json, "animations");
  std::vector<bool> kept(n, options.keep_anim.empty());
  auto apply = [&](const std::vector<std::string>& patterns, const char* option, bool keep) -> Result<void> {
    for (const std::string& pattern : patterns) {
      bool any = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!animation_matches(doc.json, i, pattern)) continue;
        any = true;
        if (keep || kept[i]) kept[i] = keep;
      }
      if (!any) {
        // A plain name that missed (not a glob) gets the suggestion every animation option gets.
        const bool glob = pattern.find_first_of("*?[\\") != std::string::npos;
        return usage_error(std::string("`") + option + "`: no animation matches '" + pattern + "'" +
                               (glob ? std::string() : animation_suggestion(doc, pattern)) + animations_available(doc),
                           "/animations");
      }
    }
    return {};
  };
  ANIM_TRY(apply(options.keep_anim, "keep_anim", true));
  ANIM_TRY(apply(options.drop_anim, "drop_anim", false));
  return kept;
}

Result<void> rename_animations(const Document& doc, const PruneOptions& options, const std::vector<bool>& kept,
                               Work& work, PruneReport& report) {
  std::map<int, std::string> new_names;
  for (const NameChange& change : options.rename_anim) {
    auto index = find_animation(doc, change.from);
    if (!index) return usage_error("`rename_anim`: " + index.error().message, "/animations");
    const std::string label = animation_label(doc, *index);
    if (change.to.empty()) return usage_error("`rename_anim`: the new name of " + label + " is empty", "/animations");
    if (!kept[*index])
      return usage_error("`rename_anim`: " + label + " is removed by `keep_anim` or `drop_anim`", "/animations");
    if (!new_names.emplace(*index, change.to).second)
      return usage_error("`rename_anim`: " + label + " is renamed twice", "/animations");
  }
  // NEW may not be the final name of another animation that stays.
  for (const auto& [index, name] : new_names)
    for (std::size_t i = 0; i < kept.size(); ++i) {
      if (!kept[i] || static_cast<int>(i) == index) continue;
      auto renamed = new_names.find(static_cast<int>(i));
      const std::string other =
          renamed != new_names.end() ? renamed->second : string_member(doc.json["animations"][i], "name");
      if (other == name)
        return usage_error("`rename_anim`: cannot rename " + animation_label(doc, index) + " to '" + name +
                               "': " + animation_label(doc, static_cast<int>(i)) + " is already named so",
                           pointer_to("animations", i));
    }
  for (const auto& [index, name] : new_names) {
    // The animations the selection removed are gone from work.json: find this one's place now.
    const auto at = std::find(work.input_animation.begin(), work.input_animation.end(), index);
    work.json["animations"][static_cast<std::size_t>(at - work.input_animation.begin())]["name"] = name;
    report.changes.push_back("renamed animation " + animation_label(doc, index) + " -> '" + name + "'");
  }
  return {};
}

Result<void> rename_nodes(const Document& doc, const PruneOptions& options, Work& work, PruneReport& report) {
  std::map<int, std::string> new_names;
  for (const NameChange& change : options.rename_node) {
    ANIM_TRY_ASSIGN(const int node, find_node(doc, change.from, "`rename_node`"));
    if (change.to.empty())
      return usage_error("`rename_node`: the new name of " + node_label(doc, node) + " is empty", "/nodes");
    if (!new_names.emplace(node, change.to).second)
      return usage_error("`rename_node`: " + node_label(doc, node) + " is renamed twice", "/nodes");
  }
  for (const auto& [node, name] : new_names) {
    work.json["nodes"][node]["name"] = name;
    report.changes.push_back("renamed node " + node_label(doc, node) + " -> '" + name + "'");
  }
  // Node names may repeat in glTF, but options that name nodes then pick the first.
  for (const auto& [node, name] : new_names) {
    std::size_t same = 0;
    for (const Json& n : work.json["nodes"]) same += string_member(n, "name") == name;
    if (same > 1)
      report.warnings.push_back({"node " + node_label(doc, node) + " renamed to '" + name + "', which " +
                                     std::to_string(same - 1) + " other node(s) also have",
                                 pointer_to("nodes", node),
                                 {}});
  }
  return {};
}

Result<void> remove_animations(const Document& doc, const std::vector<bool>& kept, Work& work, PruneReport& report) {
  std::vector<bool> drop(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) drop[i] = !kept[i];
  ANIM_TRY_ASSIGN(report.animations, remove_checked(work.json, ObjectKind::kAnimation, drop, "drop_anim"));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (kept[i])
      work.input_animation.push_back(static_cast<int>(i));
    else
      report.changes.push_back("removed animation " + animation_label(doc, static_cast<int>(i)));
  }
  return {};
}

// ---- skins ----

// Whether a node holds something of its own: a mesh, a camera or an extension's object (a light).
bool has_content(const Json& node) {
  return node.contains("mesh") || node.contains("camera") || node.contains("extensions");
}

// Parent of each node (-1 for roots); the document was validated as a forest at load.
std::vector<long long> parents_of(const Json& json) {
  const std::size_t n = count_of(json, "nodes");
  std::vector<long long> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (const Json& c : json["nodes"][i].value("children", Json::array()))
      if (c.is_number_integer() && c.get<long long>() >= 0 && c.get<std::size_t>() < n)
        parent[c.get<std::size_t>()] = static_cast<long long>(i);
  return parent;
}

// Which nodes have content at or under them; each node is marked once (linear in the node count).
std::vector<bool> shows_something(const Json& json) {
  const std::size_t n = count_of(json, "nodes");
  const std::vector<long long> parent = parents_of(json);
  std::vector<bool> shows(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (!has_content(json["nodes"][i])) continue;
    for (long long at = static_cast<long long>(i); at >= 0 && !shows[at]; at = parent[at]) shows[at] = true;
  }
  return shows;
}

bool is_skin_attribute(const std::string& name) {
  return name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0;
}

// Erases the skinning attributes of an attribute map; returns how many.
std::size_t erase_skin_attributes(Json& attributes) {
  if (!attributes.is_object()) return 0;
  std::vector<std::string> names;
  for (const auto& [name, value] : attributes.items())
    if (is_skin_attribute(name)) names.push_back(name);
  for (const std::string& name : names) attributes.erase(name);
  return names.size();
}

// Removes the channels targeting nodes flagged in `drop`, the samplers left unused and the
// animations left with no channel (glTF requires one; a warning names each).
Result<void> remove_channels(const Document& doc, const std::vector<bool>& drop, Work& work, PruneReport& report) {
  if (!work.json.contains("animations")) return {};
  Json& animations = work.json["animations"];
  std::vector<bool> empty(animations.size(), false);
  for (std::size_t a = 0; a < animations.size(); ++a) {
    Json& animation = animations[a];
    Json channels = Json::array();
    for (Json& c : animation["channels"]) {
      const Json target = c.value("target", Json::object());
      const bool gone = target.contains("node") && target["node"].is_number_integer() &&
                        target["node"].get<long long>() >= 0 && target["node"].get<std::size_t>() < drop.size() &&
                        drop[target["node"].get<std::size_t>()];
      if (gone)
        ++report.channels;
      else
        channels.push_back(std::move(c));
    }
    const bool unchanged = channels.size() == animation["channels"].size();
    animation["channels"] = std::move(channels);
    if (unchanged) continue;
    // Samplers no channel uses go, the rest renumbered in order.
    const std::size_t sampler_count = animation["samplers"].size();
    std::vector<long long> new_sampler(sampler_count, -1);
    for (const Json& c : animation["channels"]) new_sampler[c["sampler"].get<std::size_t>()] = 0;
    Json samplers = Json::array();
    for (std::size_t s = 0; s < sampler_count; ++s)
      if (new_sampler[s] == 0) {
        new_sampler[s] = static_cast<long long>(samplers.size());
        samplers.push_back(std::move(animation["samplers"][s]));
      }
    for (Json& c : animation["channels"]) c["sampler"] = new_sampler[c["sampler"].get<std::size_t>()];
    animation["samplers"] = std::move(samplers);
    empty[a] = animation["channels"].empty();
  }
  for (std::size_t a = 0; a < empty.size(); ++a)
    if (empty[a]) {
      const std::string label = animation_label(doc, work.input_animation[a]);
      report.warnings.push_back({"animation " + label +
                                     " animated only nodes with nothing visible at or under them (former joints); "
                                     "it is removed",
                                 pointer_to("animations", static_cast<std::size_t>(work.input_animation[a])),
                                 {}});
      report.changes.push_back("removed animation " + label);
      ++report.animations;
    }
  ANIM_TRY(remove_checked(work.json, ObjectKind::kAnimation, empty, "drop_skins"));
  std::vector<int> kept;
  for (std::size_t a = 0; a < empty.size(); ++a)
    if (!empty[a]) kept.push_back(work.input_animation[a]);
  work.input_animation = std::move(kept);
  return {};
}

Result<void> drop_skins(const Document& doc, Work& work, PruneReport& report) {
  Json& json = work.json;
  if (count_of(json, "skins") != 0) {
    const std::string_view blocker = unvisited_reference_extension(json, ObjectKind::kSkin);
    if (!blocker.empty()) return removal_unsupported(blocker, ObjectKind::kSkin, "drop_skins");
    report.skins = count_of(json, "skins");
    for (Json& node : json["nodes"]) node.erase("skin");
    json.erase("skins");
  }
  if (json.contains("meshes"))
    for (Json& mesh : json["meshes"]) {
      if (!mesh.contains("primitives")) continue;
      for (Json& primitive : mesh["primitives"]) {
        if (primitive.contains("attributes")) report.attributes += erase_skin_attributes(primitive["attributes"]);
        auto ext = primitive.find("extensions");
        if (ext != primitive.end() && ext->contains("KHR_draco_mesh_compression") &&
            (*ext)["KHR_draco_mesh_compression"].contains("attributes"))
          erase_skin_attributes((*ext)["KHR_draco_mesh_compression"]["attributes"]);
      }
    }
  const std::vector<bool> shows = shows_something(json);
  std::vector<bool> idle(shows.size());
  for (std::size_t i = 0; i < shows.size(); ++i) idle[i] = !shows[i];
  return remove_channels(doc, idle, work, report);
}

// ---- what nothing uses ----

// Erases the flagged nodes from scenes' root lists and children lists (empty lists go, glTF
// requires at least one item).
void unlink_nodes(Json& json, const std::vector<bool>& drop) {
  auto prune_list = [&](Json& object, const char* key) {
    auto it = object.find(key);
    if (it == object.end() || !it->is_array()) return;
    Json kept = Json::array();
    for (Json& v : *it)
      if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<std::size_t>() >= drop.size() ||
          !drop[v.get<std::size_t>()])
        kept.push_back(std::move(v));
    if (kept.empty())
      object.erase(key);
    else
      *it = std::move(kept);
  };
  if (json.contains("scenes"))
    for (Json& scene : json["scenes"]) prune_list(scene, "nodes");
  if (json.contains("nodes"))
    for (Json& node : json["nodes"]) prune_list(node, "children");
}

// Nodes to remove: a node stays when something other than a scene or a parent references it (a
// channel, a skin, a pointer), when a scene reaches it and it holds something, or when a child
// stays; so no kept node loses its parent.
std::vector<bool> unused_nodes(Json& json) {
  const std::size_t n = count_of(json, "nodes");
  std::vector<int> structural(n, 0), all(n, 0);
  auto count_into = [n](std::vector<int>& counts) {
    return [&counts, n](Json& ref) {
      const auto i = ref.get<long long>();
      if (i >= 0 && static_cast<std::size_t>(i) < n) ++counts[i];
    };
  };
  for_each_object_ref(json, ObjectKind::kNode, count_into(all));
  std::vector<long long> roots;
  if (count_of(json, "scenes") != 0) {
    for (Json& scene : json["scenes"])
      for (Json& r : scene.value("nodes", Json::array())) roots.push_back(r.get<long long>());
    for (Json& scene : json["scenes"])
      if (scene.contains("nodes"))
        for (Json& r : scene["nodes"]) count_into(structural)(r);
  }
  const std::vector<long long> parent = parents_of(json);
  if (count_of(json, "scenes") == 0)  // a file without scenes: its root nodes count as shown
    for (std::size_t i = 0; i < n; ++i)
      if (parent[i] < 0) roots.push_back(static_cast<long long>(i));
  for (std::size_t i = 0; i < n; ++i)
    if (parent[i] >= 0) ++structural[i];
  // Reachable from a root: walk down with an explicit stack (hierarchies may be deep).
  std::vector<bool> reached(n, false);
  std::vector<long long> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const long long at = stack.back();
    stack.pop_back();
    if (at < 0 || static_cast<std::size_t>(at) >= n || reached[at]) continue;
    reached[at] = true;
    for (const Json& c : json["nodes"][at].value("children", Json::array())) stack.push_back(c.get<long long>());
  }
  std::vector<bool> keep(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const bool referenced = all[i] > structural[i];
    const bool shown = reached[i] && (has_content(json["nodes"][i]) || json["nodes"][i].contains("skin"));
    if (!referenced && !shown) continue;
    for (long long at = static_cast<long long>(i); at >= 0 && !keep[at]; at = parent[at]) keep[at] = true;
  }
  std::vector<bool> drop(n);
  for (std::size_t i = 0; i < n; ++i) drop[i] = !keep[i];
  return drop;
}

std::vector<bool> not_referenced(Json& json, ObjectKind kind) {
  std::vector<bool> drop = referenced_objects(json, kind);
  drop.flip();
  return drop;
}

Result<void> drop_unused(Work& work, PruneReport& report) {
  Json& json = work.json;
  // Nodes, then the skins no node uses; a removed skin can free its joints, so nodes once more.
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<bool> nodes = unused_nodes(json);
    if (count_true(nodes) != 0) {
      const std::string_view blocker = unvisited_reference_extension(json, ObjectKind::kNode);
      if (!blocker.empty()) return removal_unsupported(blocker, ObjectKind::kNode, "drop_unused");
      unlink_nodes(json, nodes);
      ANIM_TRY_ASSIGN(const std::size_t removed, remove_objects(json, ObjectKind::kNode, nodes));
      report.nodes += removed;
    }
    ANIM_TRY_ASSIGN(const std::size_t skins,
                    remove_checked(json, ObjectKind::kSkin, not_referenced(json, ObjectKind::kSkin), "drop_unused"));
    report.skins += skins;
    if (skins == 0) break;
  }
  // Each kind is referenced only by the kinds before it.
  ANIM_TRY_ASSIGN(report.meshes,
                  remove_checked(json, ObjectKind::kMesh, not_referenced(json, ObjectKind::kMesh), "drop_unused"));
  ANIM_TRY_ASSIGN(report.materials, remove_checked(json, ObjectKind::kMaterial,
                                                   not_referenced(json, ObjectKind::kMaterial), "drop_unused"));
  ANIM_TRY_ASSIGN(report.textures, remove_checked(json, ObjectKind::kTexture,
                                                  not_referenced(json, ObjectKind::kTexture), "drop_unused"));
  ANIM_TRY_ASSIGN(report.samplers, remove_checked(json, ObjectKind::kSampler,
                                                  not_referenced(json, ObjectKind::kSampler), "drop_unused"));
  work.removed_images = not_referenced(json, ObjectKind::kImage);
  ANIM_TRY_ASSIGN(report.images, remove_checked(json, ObjectKind::kImage, work.removed_images, "drop_unused"));
  return {};
}

// Accessors, then bufferViews, that nothing references now: all of them with drop_unused, else only
// those referenced at load (as the writer drops them), so that the report can count them.
Result<void> drop_data(Document& doc, bool all_unused, Work& work, PruneReport& report) {
  struct Step {
    ObjectKind kind;
    std::vector<bool>* used_at_load;
    std::size_t* removed;
  };
  const Step steps[] = {{ObjectKind::kAccessor, &doc.accessor_used_at_load, &report.accessors},
                        {ObjectKind::kBufferView, &doc.buffer_view_used_at_load, &report.buffer_views}};
  for (const Step& step : steps) {
    std::vector<bool> drop = not_referenced(work.json, step.kind);
    const std::size_t n = drop.size();
    if (!all_unused)
      for (std::size_t i = 0; i < n && i < step.used_at_load->size(); ++i) drop[i] = drop[i] && (*step.used_at_load)[i];
    if (count_true(drop) == 0) continue;
    if (!references_fully_known(work.json)) {
      if (!all_unused) return {};  // as the writer: nothing is dropped when a reference may be unknown
      return unsupported_error(std::string("`drop_unused` would remove ") + collection_of(step.kind) +
                                   ", and the file uses an extension whose accessor and bufferView references "
                                   "libanim does not know",
                               "/extensionsUsed");
    }
    ANIM_TRY_ASSIGN(*step.removed, remove_objects(work.json, step.kind, drop));
    std::vector<bool> kept_flags;
    for (std::size_t i = 0; i < n; ++i)
      if (!drop[i]) kept_flags.push_back(i < step.used_at_load->size() ? (*step.used_at_load)[i] : true);
    *step.used_at_load = std::move(kept_flags);
  }
  return {};
}

}  // namespace

Result<PruneReport> prune(Document& doc, const PruneOptions& options) {
  PruneReport report;
  Work work{doc.json, {}, {}};
  ANIM_TRY_ASSIGN(const std::vector<bool> kept, select_kept(doc, options));
  // In the order the changes apply (and are reported): the selection removes animations, then the
  // renames (resolved in the input) name what stays. Work is a copy: an error leaves doc as it was.
  ANIM_TRY(remove_animations(doc, kept, work, report));
  ANIM_TRY(rename_animations(doc, options, kept, work, report));
  ANIM_TRY(rename_nodes(doc, options, work, report));
  if (options.drop_skins) ANIM_TRY(drop_skins(doc, work, report));
  if (options.drop_unused) ANIM_TRY(drop_unused(work, report));
  // The document's own bookkeeping changes last, once nothing can fail any more, except drop_data's
  // used-at-load flags, which it sets only after its removal succeeded.
  std::vector<bool> accessor_flags = doc.accessor_used_at_load, view_flags = doc.buffer_view_used_at_load;
  auto data = drop_data(doc, options.drop_unused, work, report);
  if (!data) {
    doc.accessor_used_at_load = std::move(accessor_flags);
    doc.buffer_view_used_at_load = std::move(view_flags);
    return data.error();
  }
  if (!work.removed_images.empty() && !doc.image_bytes.empty()) {
    std::vector<Bytes> kept_images;
    for (std::size_t i = 0; i < doc.image_bytes.size(); ++i)
      if (i >= work.removed_images.size() || !work.removed_images[i])
        kept_images.push_back(std::move(doc.image_bytes[i]));
    doc.image_bytes = std::move(kept_images);
  }
  doc.json = std::move(work.json);
  return report;
}

}  // namespace anim
