// Accessor reading and writing: strides, normalised integers, sparse substitution.
#include "libanim/gltf/accessor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>

#include "libanim/compress/key_reduction.h"

namespace anim {
namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// Offset of component c inside an element: matrix columns of 1- and 2-byte components start on
// 4-byte boundaries (glTF's data alignment rule).
std::size_t component_offset(int components, int csize, int c) {
  const int rows = components == 4 ? 2 : components == 9 ? 3 : components == 16 ? 4 : 0;
  if (rows == 0 || csize == 4) return static_cast<std::size_t>(c) * csize;
  const std::size_t column_bytes = (static_cast<std::size_t>(rows) * csize + 3) / 4 * 4;
  return (c / rows) * column_bytes + (c % rows) * csize;
}

bool is_matrix(std::string_view type) { return type.substr(0, 3) == "MAT"; }

// Floats stored as bytes at any alignment, read as a forward range: a vector assigned from it is
// written once, where a sized vector would be zero-filled first (a first touch of every page).
struct StoredFloats {
  using iterator_category = std::forward_iterator_tag;
  using value_type = float;
  using difference_type = std::ptrdiff_t;
  using pointer = const float*;
  using reference = float;
  const std::uint8_t* at = nullptr;
  float operator*() const { return load<float>(at); }
  StoredFloats& operator++() {
    at += sizeof(float);
    return *this;
  }
  StoredFloats operator++(int) {
    StoredFloats before = *this;
    ++*this;
    return before;
  }
  bool operator==(const StoredFloats&) const = default;
};

template <typename T, typename Convert>
Result<std::vector<T>> read_accessor(const Document& doc, int index, Convert convert) {
  auto layout = accessor_layout(doc.json, static_cast<std::size_t>(index));
  if (!layout) return layout.error();
  const AccessorLayout& l = *layout;
  const Json& acc = doc.json["accessors"][index];
  const std::size_t size = l.count * l.components;
  const int csize = component_size(l.component_type);
  const bool matrix = is_matrix(acc.value("type", ""));
  const std::uint8_t* base = nullptr;
  if (acc.contains("bufferView"))
    base = buffer_view_bytes(doc, acc["bufferView"].get<int>()).data() + acc.value("byteOffset", std::size_t{0});
  std::vector<T> out;
  if (base != nullptr && !matrix && l.component_type == kComponentFloat && l.stride == l.element_size &&
      std::is_same_v<T, float>) {
    // Tightly packed floats: built from the bytes in one pass (not zero-filled, then overwritten).
    out.assign(StoredFloats{base}, StoredFloats{base + size * sizeof(float)});
  } else {
    out.assign(size, T{});
    if (base != nullptr)
      for (std::size_t e = 0; e < l.count; ++e)
        for (int c = 0; c < l.components; ++c)
          out[e * l.components + c] =
              convert(base + e * l.stride + (matrix ? component_offset(l.components, csize, c) : c * csize),
                      l.component_type, l.normalized);
  }
  if (acc.contains("sparse")) {
    const Json& sparse = acc["sparse"];
    const std::size_t n = sparse.value("count", std::size_t{0});
    const Json& ji = sparse["indices"];
    const Json& jv = sparse["values"];
    // validate_gltf_json has checked the componentType and that both parts lie inside their
    // bufferViews; validate_buffer_data that the indices increase and stay below count.
    const int ict = ji["componentType"].get<int>();
    const auto iview = buffer_view_bytes(doc, ji["bufferView"].get<int>());
    const auto vview = buffer_view_bytes(doc, jv["bufferView"].get<int>());
    const std::size_t ioff = ji.value("byteOffset", std::size_t{0});
    const std::size_t voff = jv.value("byteOffset", std::size_t{0});
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t target = read_component_uint(iview.data() + ioff + k * component_size(ict), ict);
      if (target >= l.count) continue;  // refused at load; a guard for documents edited since
      for (int c = 0; c < l.components; ++c)
        out[std::size_t{target} * l.components + c] = convert(
            vview.data() + voff + k * l.element_size + (matrix ? component_offset(l.components, csize, c) : c * csize),
            l.component_type, l.normalized);
    }
  }
  return out;
}

}  // namespace

double read_component(const std::uint8_t* p, int component_type, bool normalized) {
  return with_component_type(component_type, [&](auto tag) -> double {
    using T = decltype(tag);
    if constexpr (std::is_same_v<T, UnknownComponent>) {
      return 0.0;
    } else {
      const T v = load<T>(p);
      // UNSIGNED_INT has no normalized form in glTF; a float is a float.
      if constexpr (std::is_integral_v<T> && !std::is_same_v<T, std::uint32_t>)
        if (normalized) return normalized_to_double(v);
      return static_cast<double>(v);
    }
  });
}

std::uint32_t read_component_uint(const std::uint8_t* p, int component_type) {
  return with_component_type(component_type, [&](auto tag) -> std::uint32_t {
    using T = decltype(tag);
    if constexpr (std::is_same_v<T, UnknownComponent>) {
      return 0;
    } else if constexpr (std::is_same_v<T, float>) {
      // Refused at load for JOINTS and indices; converted without undefined behaviour anyway.
      const float f = load<float>(p);
      return f >= 0.0f && f < 4294967295.0f ? static_cast<std::uint32_t>(f) : 0xFFFFFFFFu;
    } else {
      return static_cast<std::uint32_t>(load<T>(p));
    }
  });
}

std::vector<float> decode_components(std::span<const std::uint8_t> bytes, int component_type, bool normalized) {
  const int size = component_size(component_type);
  std::vector<float> out(size == 0 ? 0 : bytes.size() / size);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<float>(read_component(bytes.data() + i * size, component_type, normalized));
  return out;
}

std::vector<std::uint32_t> decode_uint_components(std::span<const std::uint8_t> bytes, int component_type) {
  const int size = component_size(component_type);
  std::vector<std::uint32_t> out(size == 0 ? 0 : bytes.size() / size);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = read_component_uint(bytes.data() + i * size, component_type);
  return out;
}

Bytes encode_uint_components(std::span<const std::uint32_t> values, int component_type) {
  const auto size = static_cast<std::size_t>(component_size(component_type));
  Bytes bytes(values.size() * size);
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t b = 0; b < size; ++b) bytes[i * size + b] = static_cast<std::uint8_t>(values[i] >> (8 * b));
  return bytes;
}

int component_size(int component_type) {
  return with_component_type(component_type, [](auto tag) -> int {
    if constexpr (std::is_same_v<decltype(tag), UnknownComponent>)
      return 0;
    else
      return static_cast<int>(sizeof(tag));
  });
}

int type_components(std::string_view type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

Result<AccessorLayout> accessor_layout(const Json& json, std::size_t index) {
  const std::string where = pointer_to("accessors", index);
  const Json& acc = json["accessors"][index];
  AccessorLayout l;
  l.component_type = acc.value("componentType", 0);
  const std::string type = acc.value("type", "");
  l.components = type_components(type);
  l.normalized = acc.value("normalized", false);
  l.count = acc.value("count", std::size_t{0});
  const int csize = component_size(l.component_type);
  if (csize == 0) return bad_input_error("unknown componentType", where + "/componentType");
  if (l.components == 0) return bad_input_error("unknown type '" + type + "'", where + "/type");
  l.element_size = is_matrix(type) ? component_offset(l.components, csize, l.components - 1) + csize
                                   : static_cast<std::size_t>(l.components) * csize;
  if (is_matrix(type) && csize < 4) l.element_size = (l.element_size + 3) / 4 * 4;
  l.stride = l.element_size;
  if (acc.contains("bufferView")) {
    const Json& view = json["bufferViews"][acc["bufferView"].get<std::size_t>()];
    l.stride = view.value("byteStride", l.element_size);
  }
  return l;
}

Result<std::vector<float>> read_accessor_floats(const Document& doc, int index) {
  return read_accessor<float>(doc, index, [](const std::uint8_t* p, int ct, bool normalized) {
    return static_cast<float>(read_component(p, ct, normalized));
  });
}

Result<std::vector<std::uint32_t>> read_accessor_uints(const Document& doc, int index) {
  return read_accessor<std::uint32_t>(doc, index,
                                      [](const std::uint8_t* p, int ct, bool) { return read_component_uint(p, ct); });
}

Result<int> accessor_reference(const Document& doc, const Json& value, std::initializer_list<const char*> types,
                               const std::string& what, const std::string& at) {
  if (!value.is_number_integer()) return bad_input_error(what + " must be an accessor index", at);
  const std::size_t count = count_of(doc.json, "accessors");
  const bool in_range = value.is_number_unsigned() ? value.get<std::uint64_t>() < count
                                                   : value.get<std::int64_t>() >= 0 &&
                                                         static_cast<std::uint64_t>(value.get<std::int64_t>()) < count;
  if (!in_range)
    return bad_input_error(
        what + " names accessor " + value.dump() + ", but the file has " + std::to_string(count) + " accessors", at);
  const auto index = static_cast<std::size_t>(value.get<std::uint64_t>());
  const Json& acc = doc.json["accessors"][index];
  const std::string type =
      acc.is_object() && acc.contains("type") && acc["type"].is_string() ? acc["type"].get<std::string>() : "";
  std::string allowed;
  for (const char* t : types) {
    if (type == t) return static_cast<int>(index);
    allowed += (allowed.empty() ? "" : " or ") + std::string(t);
  }
  return bad_input_error(what + " must be a " + allowed + " accessor, not " +
                             (type.empty() ? "an accessor without a type" : "'" + type + "'") + " (" +
                             pointer_to("accessors", index) + ")",
                         at);
}

void component_bounds(std::span<const float> values, int components, std::vector<float>& lo, std::vector<float>& hi) {
  lo.clear();
  hi.clear();
  if (values.empty() || components <= 0) return;
  lo.assign(values.begin(), values.begin() + components);
  hi = lo;
  for (std::size_t i = 0; i < values.size(); ++i) {
    lo[i % components] = std::min(lo[i % components], values[i]);
    hi[i % components] = std::max(hi[i % components], values[i]);
  }
}

int add_accessor(Document& doc, const NewAccessor& a) {
  Json acc = Json::object();
  if (a.buffer_view >= 0) acc["bufferView"] = a.buffer_view;
  acc["componentType"] = a.component_type;
  if (a.normalized) acc["normalized"] = true;
  acc["count"] = a.count;
  acc["type"] = a.type;
  if (!a.max.empty()) acc["max"] = a.max;
  if (!a.min.empty()) acc["min"] = a.min;
  Json& accessors = doc.json["accessors"];
  if (!accessors.is_array()) accessors = Json::array();
  accessors.push_back(std::move(acc));
  return static_cast<int>(accessors.size() - 1);
}

int add_float_accessor(Document& doc, const BufferRange& range, const char* type, std::span<const float> min,
                       std::span<const float> max) {
  NewAccessor a;
  a.buffer_view = add_buffer_view(doc, range);
  a.count = range.length / (sizeof(float) * static_cast<std::size_t>(type_components(type)));
  a.type = type;
  a.min.assign(min.begin(), min.end());
  a.max.assign(max.begin(), max.end());
  return add_accessor(doc, a);
}

int add_float_accessor(Document& doc, std::span<const float> values, const char* type, bool with_min_max) {
  NewAccessor a;
  a.buffer_view = add_buffer_view(
      doc, std::span(reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(float)));
  a.count = values.size() / type_components(type);
  a.type = type;
  if (with_min_max) component_bounds(values, type_components(type), a.min, a.max);
  return add_accessor(doc, a);
}

int add_normalized_accessor(Document& doc, std::span<const float> values, const char* type, Quantization quantization) {
  const int components = type_components(type);
  const std::size_t size = quantization_bytes(quantization);
  std::vector<std::uint8_t> bytes(values.size() * size);
  for (std::size_t i = 0; i < values.size(); ++i) {
    // Two's complement for SHORT: the low bits of the signed code; glTF buffers are little-endian.
    const auto c = static_cast<std::uint32_t>(quantized_code(values[i], quantization));
    for (std::size_t b = 0; b < size; ++b) bytes[size * i + b] = static_cast<std::uint8_t>((c >> (8 * b)) & 0xff);
  }
  NewAccessor a;
  a.buffer_view = add_buffer_view(doc, bytes);
  a.component_type = quantization == Quantization::kSigned16     ? kComponentShort
                     : quantization == Quantization::kUnsigned16 ? kComponentUnsignedShort
                     : quantization == Quantization::kSigned8    ? kComponentByte
                                                                 : kComponentUnsignedByte;
  a.normalized = true;
  a.count = values.size() / components;
  a.type = type;
  return add_accessor(doc, a);
}

}  // namespace anim
