// The load-time glTF checks that need the buffers' bytes: animation key times, accessor data finite
// and within its declared min/max, sparse indices in order (validate.h; the JSON checks are in
// validate_structure.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "libanim/core/format.h"
#include "libanim/gltf/accessor.h"
#include "libanim/gltf/constants.h"
#include "libanim/gltf/validate.h"

namespace anim {
namespace {

// The key times of every sampler input: finite, not negative, strictly increasing (what a glTF
// validator checks of animation inputs; an unchanged input passes through as it is). Their min/max
// are checked with every accessor's, by check_bounds.
Result<void> check_animation_inputs(const Document& doc) {
  std::set<std::size_t> inputs;
  for (std::size_t a = 0; a < count_of(doc.json, "animations"); ++a)
    for (const Json& sampler : doc.json["animations"][a]["samplers"])
      inputs.insert(sampler["input"].get<std::size_t>());
  for (const std::size_t input : inputs) {
    const std::string where = pointer_to("accessors", input);
    auto times = read_accessor_floats(doc, static_cast<int>(input));
    if (!times) return times.error();
    const std::vector<float>& t = *times;
    // The message is built only for a failing key: formatting every key cost more than the check.
    auto key = [&](std::size_t k) {
      return "animation input key " + std::to_string(k) + ": time " + format_seconds(t[k]);
    };
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!std::isfinite(t[k])) return bad_input_error(key(k) + " is not finite", where);
      if (t[k] < 0) return bad_input_error(key(k) + " is negative", where);
      if (k > 0 && !(t[k] > t[k - 1]))
        return bad_input_error(key(k) + " is not greater than the previous " + format_seconds(t[k - 1]), where);
    }
  }
  return {};
}

// Per-component extremes of `count` elements of N components of type T, `stride` bytes apart, as
// floats (what read_accessor_floats gives for them), into lo and hi (which hold +inf and -inf);
// false at the first float that is not finite.
template <typename T, std::size_t N>
bool extremes(const std::uint8_t* base, std::size_t count, std::size_t stride, float* lo_out, float* hi_out) {
  float lo[N], hi[N];
  std::copy_n(lo_out, N, lo);
  std::copy_n(hi_out, N, hi);
  for (std::size_t e = 0; e < count; ++e) {
    T v[N];
    std::memcpy(v, base + e * stride, sizeof v);
    for (std::size_t c = 0; c < N; ++c) {
      const auto f = static_cast<float>(v[c]);
      if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(f)) return false;  // the general path words what is wrong with it
      lo[c] = std::min(lo[c], f);
      hi[c] = std::max(hi[c], f);
    }
  }
  std::copy_n(lo, N, lo_out);
  std::copy_n(hi, N, hi_out);
  return true;
}

// The same for n components of T packed without padding; the common widths keep their extremes in
// registers.
template <typename T>
bool packed_extremes(const std::uint8_t* base, std::size_t n, std::size_t count, std::size_t stride, float* lo,
                     float* hi) {
  switch (n) {
    case 1:
      return extremes<T, 1>(base, count, stride, lo, hi);
    case 2:
      return extremes<T, 2>(base, count, stride, lo, hi);
    case 3:
      return extremes<T, 3>(base, count, stride, lo, hi);
    case 4:
      return extremes<T, 4>(base, count, stride, lo, hi);
    default:
      for (std::size_t c = 0; c < n; ++c)
        if (!extremes<T, 1>(base + c * sizeof(T), count, stride, lo + c, hi + c)) return false;
      return true;
  }
}

// The per-component extremes of an accessor read where its data lies (no copy): the common case,
// which keeps this check near the cost of a memory scan. False when the accessor needs the general
// reader: sparse, no bufferView, normalised integers, matrix columns padded (1- and 2-byte
// components), a float that is not finite.
bool extremes_in_place(const Document& doc, std::size_t index, std::vector<float>& lo, std::vector<float>& hi) {
  const Json& acc = doc.json["accessors"][index];
  if (acc.contains("sparse") || !acc.contains("bufferView")) return false;
  auto layout = accessor_layout(doc.json, index);
  if (!layout || (layout->normalized && layout->component_type != kComponentFloat)) return false;
  const auto n = static_cast<std::size_t>(layout->components);
  if (layout->element_size != n * static_cast<std::size_t>(component_size(layout->component_type))) return false;
  const auto view = buffer_view_bytes(doc, acc["bufferView"].get<int>());
  const std::uint8_t* base = view.data() + acc.value("byteOffset", std::size_t{0});
  lo.assign(n, std::numeric_limits<float>::infinity());
  hi.assign(n, -std::numeric_limits<float>::infinity());
  const std::size_t count = layout->count, stride = layout->stride;
  return with_component_type(layout->component_type, [&](auto tag) {
    using T = decltype(tag);
    if constexpr (std::is_same_v<T, UnknownComponent>)
      return false;
    else
      return packed_extremes<T>(base, n, count, stride, lo.data(), hi.data());
  });
}

// Every FLOAT accessor's data is finite (a validator's ACCESSOR_INVALID_FLOAT: NaN or infinity would
// also poison every pose, skin and bake computed from it), and declared min/max equal the data's
// per-component extremes (ACCESSOR_MIN/MAX_MISMATCH), compared as float32. Unchanged accessors pass
// through as they are, so wrong data or bounds would make the output invalid. Normalized accessors'
// bounds are in the stored integers: not compared.
Result<void> check_float_data(const Document& doc) {
  for (std::size_t i = 0; i < count_of(doc.json, "accessors"); ++i) {
    const Json& acc = doc.json["accessors"][i];
    // Without a bufferView the data is zeros or, for Draco primitives, only known after decoding.
    if (!acc.contains("bufferView") && !acc.contains("sparse")) continue;
    const bool is_float = acc["componentType"].get<int>() == kComponentFloat;
    const bool has_bounds = acc.contains("min") && acc.contains("max") && !acc.value("normalized", false);
    if (!is_float && !has_bounds) continue;
    const std::string where = pointer_to("accessors", i);
    std::vector<float> lo, hi;
    if (!extremes_in_place(doc, i, lo, hi)) {
      auto values = read_accessor_floats(doc, static_cast<int>(i));
      if (!values) return values.error();
      const auto n = static_cast<std::size_t>(type_components(acc["type"].get<std::string>()));
      lo.assign(n, std::numeric_limits<float>::infinity());
      hi.assign(n, -std::numeric_limits<float>::infinity());
      for (std::size_t k = 0; k < values->size(); ++k) {
        const float v = (*values)[k];
        if (!std::isfinite(v))
          return bad_input_error("element " + std::to_string(k / n) + " component " + std::to_string(k % n) + " is " +
                                     (std::isnan(v) ? "NaN" : "infinite") + ": accessor data must be finite",
                                 where);
        lo[k % n] = std::min(lo[k % n], v);
        hi[k % n] = std::max(hi[k % n], v);
      }
    }
    if (!has_bounds) continue;
    for (std::size_t c = 0; c < acc["min"].size(); ++c) {
      for (const auto& [key, actual] : {std::pair{"min", lo[c]}, std::pair{"max", hi[c]}})
        if (acc[key][c].get<float>() != actual)
          return bad_input_error(std::string("declared ") + key + " " + acc[key][c].dump() + " is not the data's " +
                                     key + " " + Json(actual).dump(),
                                 where + "/" + key + "/" + std::to_string(c));
    }
  }
  return {};
}

// Sparse indices in range and strictly increasing. Runs before anything reads an accessor: the
// readers apply sparse substitutions at these indices.
Result<void> check_sparse_indices(const Document& doc) {
  for (std::size_t i = 0; i < count_of(doc.json, "accessors"); ++i) {
    const Json& acc = doc.json["accessors"][i];
    auto sparse = acc.find("sparse");
    if (sparse == acc.end()) continue;
    const std::string where = pointer_to("accessors", i) + "/sparse/indices";
    const Json& indices = (*sparse)["indices"];
    const int ct = indices["componentType"].get<int>();
    const auto size = static_cast<std::size_t>(component_size(ct));
    const auto view = buffer_view_bytes(doc, indices["bufferView"].get<int>());
    const std::uint8_t* p = view.data() + indices.value("byteOffset", std::size_t{0});
    const std::size_t n = (*sparse)["count"].get<std::size_t>(), count = acc["count"].get<std::size_t>();
    std::uint64_t previous = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint64_t index = read_component_uint(p + k * size, ct);  // an unsigned type, checked at load
      if (index >= count)
        return bad_input_error("sparse index " + std::to_string(k) + " is " + std::to_string(index) +
                                   ", past the accessor's count " + std::to_string(count),
                               where);
      if (k > 0 && index <= previous)
        return bad_input_error("sparse indices must be strictly increasing: index " + std::to_string(k) + " is " +
                                   std::to_string(index) + " after " + std::to_string(previous),
                               where);
      previous = index;
    }
  }
  return {};
}

}  // namespace

Result<void> validate_buffer_data(const Document& doc) {
  ANIM_TRY(check_sparse_indices(doc));
  ANIM_TRY(check_animation_inputs(doc));
  ANIM_TRY(check_float_data(doc));
  return {};
}

}  // namespace anim
