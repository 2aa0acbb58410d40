// Reading and writing glTF accessors as float arrays: byte strides, normalised integers and sparse
// substitution handled here, once.
// Invariant: every function takes an accessor index that parse_document has validated (or that
// add_accessor returned).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "libanim/compress/key_reduction.h"
#include "libanim/core/result.h"
#include "libanim/gltf/constants.h"
#include "libanim/gltf/document.h"

namespace anim {

// What with_component_type passes for a componentType glTF does not define.
struct UnknownComponent {};

// The one switch over componentType: visit(T{}) with T the component's C++ type (std::int8_t,
// std::uint8_t, std::int16_t, std::uint16_t, std::uint32_t or float), visit(UnknownComponent{})
// for any other value; every component reader and size below goes through it.
template <typename Visit>
decltype(auto) with_component_type(int component_type, Visit&& visit) {
  switch (component_type) {
    case kComponentByte:
      return visit(std::int8_t{});
    case kComponentUnsignedByte:
      return visit(std::uint8_t{});
    case kComponentShort:
      return visit(std::int16_t{});
    case kComponentUnsignedShort:
      return visit(std::uint16_t{});
    case kComponentUnsignedInt:
      return visit(std::uint32_t{});
    case kComponentFloat:
      return visit(float{});
    default:
      return visit(UnknownComponent{});
  }
}

// Bytes of one component (5120..5126), 0 for an unknown type.
int component_size(int component_type);
// Components of an accessor type ("SCALAR" 1 ... "MAT4" 16), 0 for an unknown type.
int type_components(std::string_view type);

// glTF's normalized integer -> number rule (accessor spec): unsigned c / max, signed
// max(c / max, -1). In double, so that any integer type (Draco's 32- and 64-bit too) converts
// without rounding first; for 8- and 16-bit components the float of this double is the float
// quotient itself (double rounding is exact for one division at 53 >= 2 * 24 + 2 bits).
template <typename Int>
double normalized_to_double(Int c) {
  const double v = static_cast<double>(c) / static_cast<double>(std::numeric_limits<Int>::max());
  if constexpr (std::is_signed_v<Int>) return std::max(v, -1.0);
  return v;
}

// The one component decoder of the glTF layer: the component of `component_type` at `p`
// (little-endian) as a number, normalized integers by the rule above (UNSIGNED_INT has no
// normalized form in glTF and reads as its value); 0 for an unknown type.
double read_component(const std::uint8_t* p, int component_type, bool normalized);

// The same component as an integer, for JOINTS and indices: signed types as their value converted
// to uint32, a float truncated when it lies in [0, 2^32 - 1), else 0xFFFFFFFF (which names no
// joint or vertex, so range checks refuse it); 0 for an unknown type.
std::uint32_t read_component_uint(const std::uint8_t* p, int component_type);

// Tightly packed components (Draco-decoded attribute bytes) as floats, or as integers.
std::vector<float> decode_components(std::span<const std::uint8_t> bytes, int component_type, bool normalized);
std::vector<std::uint32_t> decode_uint_components(std::span<const std::uint8_t> bytes, int component_type);

// The inverse for unsigned integers (indices): each value's low bytes in an UNSIGNED_BYTE, _SHORT or
// _INT component (little-endian, as glTF stores them; the caller picks a type that holds them).
Bytes encode_uint_components(std::span<const std::uint32_t> values, int component_type);

// Where an accessor's elements sit in its bufferView.
struct AccessorLayout {
  int component_type = 0;
  int components = 0;
  bool normalized = false;
  std::size_t count = 0;
  std::size_t element_size = 0;  // bytes of one element, matrix column padding included
  std::size_t stride = 0;        // bytes from one element to the next
};

// Layout of accessor `index`, checked against its bufferView (the error names the accessor).
Result<AccessorLayout> accessor_layout(const Json& json, std::size_t index);

// count * components floats; normalised integers mapped to [-1, 1] or [0, 1] as glTF defines;
// an accessor without a bufferView reads as zeros; sparse values are applied.
Result<std::vector<float>> read_accessor_floats(const Document& doc, int index);

// Same, but integers as they are (for JOINTS and indices).
Result<std::vector<std::uint32_t>> read_accessor_uints(const Document& doc, int index);

// The accessor index `value` holds, when it names an accessor of one of `types` ("VEC3", ...).
// Checked again although the reader validates references at load: callers trust the index and the
// element size, so a dangling index or a wrong type must never reach their reads. kBadInput at `at`,
// naming the reference as `what`.
Result<int> accessor_reference(const Document& doc, const Json& value, std::initializer_list<const char*> types,
                               const std::string& what, const std::string& at);

// Per-component extremes of `values` (elements of `components` floats): lo and hi hold one entry per
// component, both empty when `values` is.
void component_bounds(std::span<const float> values, int components, std::vector<float>& lo, std::vector<float>& hi);

// A new accessor, as add_accessor writes it (glTF's key order: bufferView, componentType,
// normalized, count, type, max, min).
struct NewAccessor {
  int buffer_view = -1;  // -1: none (data a Draco extension decodes, or zeros)
  int component_type = kComponentFloat;
  bool normalized = false;  // written only when true
  std::size_t count = 0;
  const char* type = "SCALAR";
  std::vector<float> min, max;  // written when not empty
};

// Appends the accessor and returns its index: the one place accessor JSON is made.
int add_accessor(Document& doc, const NewAccessor& accessor);

// Appends a FLOAT accessor of `type` over floats already in a buffer (append_to_buffer), in a new
// bufferView over `range`, with `min`/`max` when they are not empty. Returns its index.
int add_float_accessor(Document& doc, const BufferRange& range, const char* type, std::span<const float> min,
                       std::span<const float> max);

// Appends a FLOAT accessor of `type` ("SCALAR", "VEC3", ...) over `values` (a multiple of its
// component count) in a new bufferView; with_min_max adds the min/max that glTF requires for
// animation inputs and POSITION. Returns the new accessor's index.
int add_float_accessor(Document& doc, std::span<const float> values, const char* type, bool with_min_max);

// Appends a normalised integer accessor of `type` over quantized_code(values) (libanim/compress's
// one quantiser): SHORT for kSigned16, UNSIGNED_SHORT for kUnsigned16, UNSIGNED_BYTE for kUnsigned8,
// BYTE for kSigned8,
// what glTF allows for rotation and morph-weight outputs. Precondition: quantization is not kNone.
// Returns the new accessor's index.
int add_normalized_accessor(Document& doc, std::span<const float> values, const char* type, Quantization quantization);

}  // namespace anim
