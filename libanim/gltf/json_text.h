// A fast path for JSON text to and from the nlohmann DOM, giving exactly what nlohmann gives.
// Invariants: read_json_fast either returns the DOM nlohmann::ordered_json::parse builds from the
// same text (same value types, key order and values) or nothing, and it returns nothing for every
// text nlohmann refuses; json_text(j, indent) is byte for byte j.dump(indent) and throws where
// dump throws (invalid UTF-8 in a string). tests/gltf/json_text_test.cpp and fuzz/fuzz_json_text.cpp
// check both against nlohmann.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "libanim/gltf/document.h"

namespace anim {

// Parses the common case fast: ASCII and well-formed UTF-8, nesting within kMaxJsonDepth, numbers
// that convert exactly, no duplicate keys. Returns nothing for anything else (including every error):
// the caller then parses with nlohmann, which gives the same DOM or the error message.
std::optional<Json> read_json_fast(std::span<const std::uint8_t> text);

// j.dump(indent): compact for indent < 0, else pretty with `indent` spaces per level.
std::string json_text(const Json& j, int indent = -1);

// Strict equality: the same value types (nlohmann's == calls 1, 1u and 1.0 equal), the same key
// order, floats bit for bit.
bool identical_json(const Json& a, const Json& b);

}  // namespace anim
