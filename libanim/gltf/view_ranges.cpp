// The referenced bytes of each bufferView (see view_ranges.h).
#include "libanim/gltf/view_ranges.h"

#include <algorithm>
#include <functional>

#include "libanim/gltf/accessor.h"
#include "libanim/gltf/object_refs.h"
#include "libanim/gltf/references.h"

namespace anim {
namespace {

constexpr std::size_t kAlign = 4;

// A JSON value that is a non-negative integer (an op writes indices as signed numbers, the parser
// as unsigned ones).
bool is_index(const Json& j) { return j.is_number_integer() && j.get<long long>() >= 0; }

std::size_t align_down(std::size_t x) { return x & ~(kAlign - 1); }
std::size_t align_up(std::size_t x) { return (x + kAlign - 1) & ~(kAlign - 1); }

// Where a part of an accessor (its main data, or a sparse part) names a view.
struct ViewRef {
  std::size_t view = 0;
  std::size_t offset = 0;
  std::size_t length = 0;
};

// The view references of accessor `index`: its main data, then sparse indices and values. Empty
// when its layout cannot be read (validation at load refuses such files; a guard for edits).
std::vector<ViewRef> accessor_view_refs(const Json& json, std::size_t index) {
  const Json& acc = json["accessors"][index];
  std::vector<ViewRef> refs;
  if (!acc.is_object()) return refs;
  const auto layout = accessor_layout(json, index);
  if (!layout) return refs;
  const auto view_of = [](const Json& part) { return part.contains("bufferView") && is_index(part["bufferView"]); };
  if (view_of(acc) && layout->count > 0)
    refs.push_back({acc["bufferView"].get<std::size_t>(), acc.value("byteOffset", std::size_t{0}),
                    (layout->count - 1) * layout->stride + layout->element_size});
  const auto sparse = acc.find("sparse");
  if (sparse == acc.end() || !sparse->is_object()) return refs;
  const std::size_t n = sparse->value("count", std::size_t{0});
  const auto indices = sparse->find("indices");
  const auto values = sparse->find("values");
  if (indices != sparse->end() && indices->is_object() && view_of(*indices))
    refs.push_back({(*indices)["bufferView"].get<std::size_t>(), indices->value("byteOffset", std::size_t{0}),
                    n * static_cast<std::size_t>(component_size(indices->value("componentType", 0)))});
  if (values != sparse->end() && values->is_object() && view_of(*values))
    refs.push_back({(*values)["bufferView"].get<std::size_t>(), values->value("byteOffset", std::size_t{0}),
                    n * layout->element_size});
  return refs;
}

// The sorted union of `ranges`, starts aligned down and ends up (within `length`), touching ranges
// joined.
std::vector<ViewRange> merged(std::vector<ViewRange> ranges, std::size_t length) {
  for (ViewRange& r : ranges) {
    r.begin = align_down(r.begin);
    r.end = std::min(length, align_up(r.end));
  }
  std::sort(ranges.begin(), ranges.end(), [](const ViewRange& a, const ViewRange& b) { return a.begin < b.begin; });
  std::vector<ViewRange> out;
  for (const ViewRange& r : ranges) {
    if (!out.empty() && r.begin <= out.back().end)
      out.back().end = std::max(out.back().end, r.end);
    else
      out.push_back(r);
  }
  return out;
}

// How many references each of n objects has, as `for_each_ref` (for_each_accessor_ref or
// for_each_buffer_view_ref) visits them.
std::vector<std::size_t> reference_counts(Json& json, std::size_t n,
                                          void (*for_each_ref)(Json&, const std::function<void(Json&)>&)) {
  std::vector<std::size_t> counts(n, 0);
  for_each_ref(json, [&](Json& ref) {
    if (is_index(ref) && ref.get<std::size_t>() < n) ++counts[ref.get<std::size_t>()];
  });
  return counts;
}

// The views that only the accessors `readers` flags read: no other accessor, image, Draco primitive
// or extension names them, and some such accessor does.
std::vector<bool> read_only_by(Json& json, std::size_t n, const std::vector<bool>& readers) {
  const std::vector<std::size_t> all_refs = reference_counts(json, n, for_each_buffer_view_ref);
  std::vector<std::size_t> reader_refs(n, 0);
  for (std::size_t a = 0; a < readers.size(); ++a)
    if (readers[a])
      for (const ViewRef& ref : accessor_view_refs(json, a))
        if (ref.view < n) ++reader_refs[ref.view];
  std::vector<bool> only(n, false);
  for (std::size_t v = 0; v < n; ++v) only[v] = reader_refs[v] > 0 && reader_refs[v] == all_refs[v];
  return only;
}

// Calls visit(part) for each part of every accessor that names a view: its main data and its sparse
// indices and values.
void for_each_accessor_part(Json& json, const std::function<void(Json& part)>& visit) {
  const auto accessors = json.find("accessors");
  if (accessors == json.end() || !accessors->is_array()) return;
  for (Json& acc : *accessors) {
    if (!acc.is_object()) continue;
    visit(acc);
    if (acc.contains("sparse") && acc["sparse"].is_object()) {
      Json& sparse = acc["sparse"];
      if (sparse.contains("indices")) visit(sparse["indices"]);
      if (sparse.contains("values")) visit(sparse["values"]);
    }
  }
}

}  // namespace

std::vector<std::vector<ViewRange>> used_view_ranges(Json& json) {
  const auto views = json.find("bufferViews");
  if (views == json.end() || !views->is_array()) return {};
  const std::size_t n = views->size();
  std::vector<std::vector<ViewRange>> ranges(n);
  std::vector<std::size_t> length(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    const Json& view = (*views)[v];
    if (view.is_object()) length[v] = view.value("byteLength", std::size_t{0});
  }
  // The bytes each view's accessors read, and the views only accessors name.
  const std::size_t accessors = count_of(json, "accessors");
  std::vector<std::vector<ViewRange>> read(n);
  for (std::size_t a = 0; a < accessors; ++a)
    for (const ViewRef& ref : accessor_view_refs(json, a))
      if (ref.view < n) read[ref.view].push_back({ref.offset, ref.offset + ref.length, 0});
  const std::vector<bool> only_accessors = read_only_by(json, n, std::vector<bool>(accessors, true));
  const bool readable = references_fully_known(json);
  for (std::size_t v = 0; v < n; ++v) {
    const Json& view = (*views)[v];
    const bool whole = !readable || !only_accessors[v] || (view.is_object() && view.contains("byteStride"));
    ranges[v] = whole ? std::vector<ViewRange>{{0, length[v], 0}} : merged(std::move(read[v]), length[v]);
  }
  return ranges;
}

namespace {

// A view of only buffer, byteOffset and byteLength.
bool plain_view(const Json& view) {
  if (!view.is_object() || !view.contains("buffer") || !view.contains("byteLength")) return false;
  for (const auto& [key, value] : view.items())
    if (key != "buffer" && key != "byteOffset" && key != "byteLength") return false;
  return is_index(view["buffer"]) && is_index(view["byteLength"]);
}

// The accessors only animation samplers use (keys: a vertex attribute's must keep a view of its own
// or a byteStride, glTF's rule for attribute views).
std::vector<bool> key_accessors(Json& json) {
  const std::size_t n = count_of(json, "accessors");
  const std::vector<std::size_t> all_refs = reference_counts(json, n, for_each_accessor_ref);
  std::vector<std::size_t> key_refs(n, 0);
  if (const auto animations = json.find("animations"); animations != json.end() && animations->is_array())
    for (const Json& animation : *animations)
      if (animation.is_object() && animation.contains("samplers") && animation["samplers"].is_array())
        for (const Json& sampler : animation["samplers"])
          for (const char* key : {"input", "output"})
            if (sampler.is_object() && sampler.contains(key) && is_index(sampler[key]) &&
                sampler[key].get<std::size_t>() < n)
              ++key_refs[sampler[key].get<std::size_t>()];
  std::vector<bool> keys(n, false);
  for (std::size_t a = 0; a < n; ++a) keys[a] = key_refs[a] > 0 && key_refs[a] == all_refs[a];
  return keys;
}

}  // namespace

Result<void> join_new_views(Json& json, std::size_t loaded_views) {
  const auto views = json.find("bufferViews");
  if (views == json.end() || !views->is_array() || views->size() < loaded_views + 2) return {};
  if (!references_fully_known(json)) return {};
  const std::size_t n = views->size();
  // Views that hold other than animation keys are not joined.
  std::vector<bool> others = read_only_by(json, n, key_accessors(json));
  others.flip();
  std::vector<std::size_t> into(n);  // the view each view's bytes join (itself when none)
  std::vector<std::size_t> shift(n, 0);
  std::vector<bool> drop(n, false);
  const auto offset_of = [&](std::size_t v) { return (*views)[v].value("byteOffset", std::size_t{0}); };
  const auto end_of = [&](std::size_t v) { return offset_of(v) + (*views)[v]["byteLength"].get<std::size_t>(); };
  for (std::size_t v = 0; v < n; ++v) {
    into[v] = v;
    if (v <= loaded_views || others[v] || others[v - 1] || !plain_view((*views)[v]) || !plain_view((*views)[v - 1]))
      continue;
    const std::size_t head = into[v - 1];
    const std::size_t gap_from = end_of(v - 1);
    if ((*views)[v]["buffer"] != (*views)[head]["buffer"] || offset_of(v) < gap_from ||
        offset_of(v) - gap_from >= kAlign || offset_of(v) % kAlign != offset_of(head) % kAlign)
      continue;
    into[v] = head;
    shift[v] = offset_of(v) - offset_of(head);
    drop[v] = true;
  }
  bool any = false;
  for (std::size_t v = 0; v < n; ++v) {
    if (!drop[v]) continue;
    any = true;
    (*views)[into[v]]["byteLength"] = end_of(v) - offset_of(into[v]);
  }
  if (!any) return {};
  // Each accessor part of a joined view now names the run's first view, at its offset there.
  const auto repoint = [&](Json& part) {
    if (!part.is_object() || !part.contains("bufferView") || !is_index(part["bufferView"])) return;
    const std::size_t v = part["bufferView"].get<std::size_t>();
    if (v >= n || !drop[v]) return;
    part["bufferView"] = into[v];
    part["byteOffset"] = part.value("byteOffset", std::size_t{0}) + shift[v];
  };
  for_each_accessor_part(json, repoint);
  ANIM_TRY(remove_objects(json, ObjectKind::kBufferView, drop));
  return {};
}

void move_accessors(Json& json, const std::vector<std::vector<ViewRange>>& ranges) {
  const auto moved = [&](std::size_t view, std::size_t offset) {
    if (view >= ranges.size()) return offset;
    for (const ViewRange& r : ranges[view])
      if (offset >= r.begin && offset < r.end) return r.new_begin + (offset - r.begin);
    return offset;
  };
  const auto move_part = [&](Json& part) {
    if (!part.is_object() || !part.contains("bufferView") || !is_index(part["bufferView"])) return;
    const std::size_t offset = part.value("byteOffset", std::size_t{0});
    const std::size_t to = moved(part["bufferView"].get<std::size_t>(), offset);
    if (to != offset) part["byteOffset"] = to;
  };
  for_each_accessor_part(json, move_part);
}

}  // namespace anim
