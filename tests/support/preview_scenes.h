// Scenes built in code for anim-preview's tests (the op's and the tool's): a triangle inside a sky box.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "libanim/gltf/uri.h"

namespace anim::test {

// Node 0 'Triangle' (a unit triangle moved to x = 5, as the preview tests' static triangle) and node 1
// 'Sky', a cube 100 units wide around the origin that encloses it; no skin, no animation.
inline nlohmann::ordered_json sky_box_scene() {
  std::vector<float> floats{0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (int corner = 0; corner < 8; ++corner)
    for (int axis = 0; axis < 3; ++axis) floats.push_back((corner >> axis) & 1 ? 50.0f : -50.0f);
  // Two triangles per face of the cube, corners numbered by their bits (x = 1, y = 2, z = 4).
  const std::vector<std::uint16_t> indices{0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                           2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  std::vector<std::uint8_t> bytes(floats.size() * 4 + indices.size() * 2);
  std::memcpy(bytes.data(), floats.data(), floats.size() * 4);
  std::memcpy(bytes.data() + floats.size() * 4, indices.data(), indices.size() * 2);
  auto positions = [](int view, int count, float lo0, float lo1, float lo2, float hi0, float hi1, float hi2) {
    return nlohmann::ordered_json{{"bufferView", view}, {"componentType", 5126},  {"count", count},
                                  {"type", "VEC3"},     {"min", {lo0, lo1, lo2}}, {"max", {hi0, hi1, hi2}}};
  };
  return {{"asset", {{"version", "2.0"}}},
          {"scene", 0},
          {"scenes", {{{"nodes", {0, 1}}}}},
          {"nodes", {{{"name", "Triangle"}, {"mesh", 0}, {"translation", {5, 0, 0}}}, {{"name", "Sky"}, {"mesh", 1}}}},
          {"meshes",
           {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}},
            {{"primitives", {{{"attributes", {{"POSITION", 1}}}, {"indices", 2}}}}}}},
          {"buffers", {{{"byteLength", bytes.size()}, {"uri", make_data_uri("application/octet-stream", bytes)}}}},
          {"bufferViews",
           {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
            {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 96}},
            {{"buffer", 0}, {"byteOffset", 132}, {"byteLength", 72}}}},
          {"accessors",
           {positions(0, 3, 0, 0, 0, 1, 1, 0),
            positions(1, 8, -50, -50, -50, 50, 50, 50),
            {{"bufferView", 2}, {"componentType", 5123}, {"count", 36}, {"type", "SCALAR"}}}}};
}

}  // namespace anim::test
