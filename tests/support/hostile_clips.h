// glTF files built in code whose animations ask for absurd work: key times spanning 0..3e38 s,
// periods of 1e-30 s, clips of many keys; for the tests of the stated work limits.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "libanim/gltf/document.h"
#include "support/fixtures.h"

namespace anim::test {

// The fixture (nodes Root and Arm, animation "Turn") with three keys at `times` on both samplers,
// interpolated by `interpolation` ("LINEAR", "STEP").
inline nlohmann::ordered_json clip_with_times(const std::vector<float>& times,
                                              const std::string& interpolation = "LINEAR") {
  FixtureKeys keys;
  keys.times = times;
  nlohmann::ordered_json j = fixture_json(keys);
  for (auto& sampler : j["animations"][0]["samplers"]) sampler["interpolation"] = interpolation;
  return j;
}

// Key times 0, 1.5e38 and 3e38 s: valid floats, strictly increasing.
inline nlohmann::ordered_json huge_span_clip() { return clip_with_times({0.0f, 1.5e38f, 3e38f}); }

// A STEP clip of period 2e-30 s: a cycle of it loops 5e29 times a second.
inline nlohmann::ordered_json tiny_period_clip() { return clip_with_times({0.0f, 1e-30f, 2e-30f}, "STEP"); }

// The fixture's rotation channel alone, with `count` LINEAR keys over [0, 1] s.
inline nlohmann::ordered_json many_key_clip(std::size_t count) {
  FixtureKeys keys;
  keys.times.resize(count);
  keys.rotations.assign(4 * count, 0.0f);
  for (std::size_t k = 0; k < count; ++k) {
    keys.times[k] = static_cast<float>(static_cast<double>(k) / static_cast<double>(count - 1));
    keys.rotations[4 * k + 3] = 1.0f;
  }
  nlohmann::ordered_json j = fixture_json(keys);
  j["animations"][0]["channels"].erase(1);
  j["animations"][0]["samplers"].erase(1);
  return j;
}

// The document of a JSON glTF built in code (no external files).
inline Document document_of(const nlohmann::ordered_json& j) {
  const std::string text = j.dump();
  auto doc = parse_document(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                            [](const std::string&) -> Result<Bytes> { return make_error(ErrorCode::kIo, "none"); });
  EXPECT_TRUE(doc.has_value()) << (doc ? "" : doc.error().message);
  return doc ? std::move(*doc) : Document{};
}

}  // namespace anim::test
