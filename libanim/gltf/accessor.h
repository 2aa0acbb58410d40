// Reading and writing glTF accessors as float arrays: byte strides, normalised integers and sparse
// substitution handled here, once.
// Invariant: every function takes an accessor index that parse_document has validated (or that
// add_accessor returned).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/constants.h"
#include "libanim/gltf/document.h"

namespace anim {

// Bytes of one component (5120..5126), 0 for an unknown type.
int component_size(int component_type);
// Components of an accessor type ("SCALAR" 1 ... "MAT4" 16), 0 for an unknown type.
int type_components(std::string_view type);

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

// Appends a FLOAT accessor of `type` ("SCALAR", "VEC3", ...) over `values` (a multiple of its
// component count) in a new bufferView; with_min_max adds the min/max that glTF requires for
// animation inputs and POSITION. Returns the new accessor's index.
int add_float_accessor(Document& doc, std::span<const float> values, const char* type, bool with_min_max);

}  // namespace anim
