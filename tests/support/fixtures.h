// Small glTF files built in code for the command-line tests: a valid animated node and its broken
// variants, each broken in exactly one way.
#pragma once

#include <string>
#include <vector>

#include "libanim/gltf/uri.h"
#include "support/gltf_builder.h"

namespace anim::test {

struct FixtureKeys {
  std::vector<float> times{0.0f, 0.5f, 1.0f};
  // x, y, z, w per key: a quarter turn about Y over one second.
  std::vector<float> rotations{0, 0, 0, 1, 0, 0.38268343f, 0, 0.92387953f, 0, 0.70710678f, 0, 0.70710678f};
};

// A glTF with two named nodes ("Root" with child "Arm"), and one animation "Turn" rotating Arm
// and translating Root, buffer embedded as a data URI; accessors 0 (times), 1 (rotations) and 2
// (translations), one bufferView each. Built with the one test builder (support/gltf_builder.h).
inline Json fixture_json(const FixtureKeys& keys = {}) {
  GltfBuilder b(Json{{"asset", {{"version", "2.0"}, {"copyright", "anim-tools tests (CC0)"}}}});
  const std::vector<float> translations{0, 0, 0, 0, 1, 0, 0, 2, 0};
  const int times = b.add_floats(keys.times, "SCALAR", 1);
  const int rotations = b.add_floats(keys.rotations, "VEC4", 4);
  const int moves = b.add_floats(translations, "VEC3", 3);
  // The times' bounds as written, first and last key (a broken fixture keeps its declared range).
  b.json["accessors"][times]["min"] = {keys.times.front()};
  b.json["accessors"][times]["max"] = {keys.times.back()};
  b.json["scene"] = 0;
  b.json["scenes"] = {{{"nodes", {0}}}};
  b.json["nodes"] = {{{"name", "Root"}, {"children", {1}}, {"extras", {{"keep", "me"}}}},
                     {{"name", "Arm"}, {"translation", {0, 1, 0}}}};
  b.json["animations"] = {
      {{"name", "Turn"},
       {"channels",
        {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}},
         {{"sampler", 1}, {"target", {{"node", 0}, {"path", "translation"}}}}}},
       {"samplers", {{{"input", times}, {"output", rotations}}, {{"input", times}, {"output", moves}}}},
       {"extras", {{"note", "kept"}}}}};
  return b.with_buffer(make_data_uri("application/octet-stream", b.bin));
}

inline std::string fixture_text(const FixtureKeys& keys = {}) { return fixture_json(keys).dump(); }

}  // namespace anim::test
