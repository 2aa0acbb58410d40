// Small glTF files built in code for the command-line tests: a valid animated node and its broken
// variants, each broken in exactly one way.
#pragma once

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libanim/gltf/uri.h"

namespace anim::test {

struct FixtureKeys {
  std::vector<float> times{0.0f, 0.5f, 1.0f};
  // x, y, z, w per key: a quarter turn about Y over one second.
  std::vector<float> rotations{0, 0, 0, 1, 0, 0.38268343f, 0, 0.92387953f, 0, 0.70710678f, 0, 0.70710678f};
};

// A glTF with two named nodes ("Root" with child "Arm"), and one animation "Turn" rotating Arm
// and translating Root, buffer embedded as a data URI. `extra_json` is merged into the root.
inline nlohmann::ordered_json fixture_json(const FixtureKeys& keys = {}) {
  std::vector<std::uint8_t> bin;
  auto put = [&bin](const std::vector<float>& v) {
    const std::size_t offset = bin.size();
    bin.resize(offset + v.size() * 4);
    std::memcpy(bin.data() + offset, v.data(), v.size() * 4);
    return offset;
  };
  const std::vector<float> translations{0, 0, 0, 0, 1, 0, 0, 2, 0};
  const std::size_t t_off = put(keys.times);
  const std::size_t r_off = put(keys.rotations);
  const std::size_t p_off = put(translations);
  const float tmin = keys.times.front(), tmax = keys.times.back();
  nlohmann::ordered_json j = {
      {"asset", {{"version", "2.0"}, {"copyright", "anim-tools tests (CC0)"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes",
       {{{"name", "Root"}, {"children", {1}}, {"extras", {{"keep", "me"}}}},
        {{"name", "Arm"}, {"translation", {0, 1, 0}}}}},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", make_data_uri("application/octet-stream", bin)}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", t_off}, {"byteLength", keys.times.size() * 4}},
        {{"buffer", 0}, {"byteOffset", r_off}, {"byteLength", keys.rotations.size() * 4}},
        {{"buffer", 0}, {"byteOffset", p_off}, {"byteLength", translations.size() * 4}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", keys.times.size()},
         {"type", "SCALAR"},
         {"min", {tmin}},
         {"max", {tmax}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", keys.rotations.size() / 4}, {"type", "VEC4"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}},
      {"animations",
       {{{"name", "Turn"},
         {"channels",
          {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}},
           {{"sampler", 1}, {"target", {{"node", 0}, {"path", "translation"}}}}}},
         {"samplers", {{{"input", 0}, {"output", 1}}, {{"input", 0}, {"output", 2}}}},
         {"extras", {{"note", "kept"}}}}}}};
  return j;
}

inline std::string fixture_text(const FixtureKeys& keys = {}) { return fixture_json(keys).dump(); }

}  // namespace anim::test
